// A node's parameter read into `value`: `fallback` where it is not set, and an error naming it
// where it is set to a value of another type. ros::NodeHandle::param() takes the fallback then too,
// silently: a string where a number is meant ("nan", "0.5 ms", a quoted YAML value) ran with the
// default. As with roscpp, an integer is taken for a double, and a double is rounded for an int.
#pragma once

#include <ros/node_handle.h>

#include <sstream>
#include <stdexcept>
#include <string>
#include <type_traits>

namespace pmfbc_motion {

namespace detail {
template <typename T>
struct Identity {
  using type = T;
};
template <typename T>
const char* expected() {
  static_assert(std::is_same_v<T, bool> || std::is_same_v<T, int> || std::is_same_v<T, double> ||
                    std::is_same_v<T, std::string>,
                "typedParam: bool, int, double or std::string");
  if constexpr (std::is_same_v<T, bool>) return "true or false";
  if constexpr (std::is_same_v<T, int>) return "an integer";
  if constexpr (std::is_same_v<T, double>) return "a number";
  return "a string";
}
}  // namespace detail

// Throws std::invalid_argument "<resolved name>: must be <a number, ...>, got <value>".
template <typename T>
void typedParam(const ros::NodeHandle& nh, const std::string& name, T& value,
                const typename detail::Identity<T>::type& fallback) {
  if (nh.getParam(name, value)) return;  // set, of the type (one call to the master)
  XmlRpc::XmlRpcValue given;
  if (!nh.getParam(name, given)) {  // not set
    value = fallback;
    return;
  }
  std::ostringstream text;
  given.write(text);
  throw std::invalid_argument(nh.resolveName(name) + ": must be " + detail::expected<T>() +
                              ", got '" + text.str() + "'");
}

}  // namespace pmfbc_motion
