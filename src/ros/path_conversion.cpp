#include "path_conversion.hpp"

#include <algorithm>
#include <cmath>

#include "pmfbc_motion/design/design_error.hpp"

namespace pmfbc_motion {
namespace {

Eigen::Vector3d vector(const geometry_msgs::Point& m) {
  return Eigen::Vector3d(m.x, m.y, m.z);
}

}  // namespace

geometry_msgs::Point toPoint(const Eigen::Vector3d& p) {
  geometry_msgs::Point m;
  m.x = p.x();
  m.y = p.y();
  m.z = p.z();
  return m;
}

PathSegment toMsg(const Segment& s, double feed, double tolerance) {
  PathSegment m;
  m.tolerance = tolerance;
  m.type = s.isArc() ? PathSegment::ARC : PathSegment::LINE;
  m.start = toPoint(s.start());
  m.end = toPoint(s.end());
  m.feed = feed;
  if (s.isArc()) {
    m.center = toPoint(s.center());
    m.plane = s.plane() == Plane::kXY   ? PathSegment::PLANE_XY
              : s.plane() == Plane::kZX ? PathSegment::PLANE_ZX
                                        : PathSegment::PLANE_YZ;
    m.ccw = s.ccw();
    m.sweep = s.sweep();
    m.rise = s.rise();
  }
  return m;
}

Segment fromMsg(const PathSegment& m) {
  if (m.type == PathSegment::LINE) return Segment::line(vector(m.start), vector(m.end));
  if (m.type != PathSegment::ARC)
    throw DesignError("path segment: unknown type " + std::to_string(m.type));
  if (m.plane > PathSegment::PLANE_YZ)
    throw DesignError("path segment: unknown plane " + std::to_string(m.plane));
  const Plane plane = m.plane == PathSegment::PLANE_XY   ? Plane::kXY
                      : m.plane == PathSegment::PLANE_ZX ? Plane::kZX
                                                         : Plane::kYZ;
  return Segment::arc(vector(m.start), vector(m.center), m.sweep, m.ccw, plane, vector(m.end),
                      m.rise);
}

nav_msgs::Path displayPath(const std::vector<Segment>& segments, const std::string& frame_id,
                           double step) {
  nav_msgs::Path path;
  path.header.frame_id = frame_id;
  const auto add = [&](const Eigen::Vector3d& p) {
    geometry_msgs::PoseStamped pose;
    pose.header.frame_id = frame_id;
    pose.pose.position = toPoint(p);
    pose.pose.orientation.w = 1.0;
    path.poses.push_back(pose);
  };
  for (const Segment& s : segments) {
    double ds = step;
    if (s.isArc()) ds = std::min(ds, s.radius() * 2.0 * M_PI / 180.0);
    const int n = std::max(1, static_cast<int>(std::ceil(s.length() / ds)));
    if (path.poses.empty()) add(s.start());
    for (int i = 1; i < n; ++i) add(s.point(s.length() * i / n));
    add(s.end());
  }
  return path;
}

}  // namespace pmfbc_motion
