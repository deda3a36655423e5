// Whether this node's ROS graph is reachable from other machines. ROS 1 has no authentication:
// whoever reaches the master or a node can call /cell/excite or /cell/recover (docs/network.md).
// The drive bridge logs the answer at start and reports it in /diagnostics.
#pragma once

#include <string>

namespace pmfbc_motion {

// True for "localhost", 127.0.0.0/8 and ::1.
inline bool isLoopbackHost(const std::string& host) {
  return host == "localhost" || host.rfind("127.", 0) == 0 || host == "::1" || host == "[::1]";
}

// The host of an http://HOST:PORT/ URI ("" when it has none).
inline std::string uriHost(const std::string& uri) {
  const std::size_t scheme = uri.find("://");
  std::string rest = scheme == std::string::npos ? uri : uri.substr(scheme + 3);
  if (!rest.empty() && rest[0] == '[') return rest.substr(0, rest.find(']') + 1);  // IPv6
  return rest.substr(0, rest.find_first_of(":/"));
}

// "" when the node advertises itself on loopback (`host`, roscpp's ROS_IP / ROS_HOSTNAME or the
// machine's name) and its master is on loopback too; otherwise what is exposed, for a warning.
inline std::string networkExposure(const std::string& host, const std::string& master_uri) {
  std::string exposed;
  if (!isLoopbackHost(host)) exposed = "this node advertises itself as '" + host + "'";
  const std::string master = uriHost(master_uri);
  if (!isLoopbackHost(master))
    exposed += (exposed.empty() ? "" : " and ") + std::string("the master is at '") + master + "'";
  return exposed;
}

}  // namespace pmfbc_motion
