// Path builders in the XY plane for the planner's tests: headings, directions and arcs that turn
// off a path's end.
#pragma once

#include <cmath>

#include "pmfbc_motion/path/segment.hpp"

namespace pmfbc_motion::test {

// The unit direction of heading `h` [rad] from +x.
inline Eigen::Vector3d direction(double h) {
  return Eigen::Vector3d(std::cos(h), std::sin(h), 0.0);
}

// A segment's heading at its end [rad].
inline double headingAtEnd(const Segment& s) {
  const Eigen::Vector3d t = s.tangent(s.length());
  return std::atan2(t.y(), t.x());
}

// An arc from `start` along heading `h` [rad], of radius r, turning left (ccw) or right.
inline Segment arcAlong(const Eigen::Vector3d& start, double h, double r, double sweep, bool ccw) {
  const Eigen::Vector3d left(-std::sin(h), std::cos(h), 0.0);
  return Segment::arc(start, start + (ccw ? r : -r) * left, sweep, ccw, Plane::kXY);
}

}  // namespace pmfbc_motion::test
