// The named test contours of the paper (DESIGN.md), from where the axes are: a full circle in the
// XY plane through the present position, and a straight line from it.
#pragma once

#include "pmfbc_motion/path/segment.hpp"

namespace pmfbc_motion {

// One revolution through `here`, which lies at `start_angle` [rad] seen from the centre. Throws
// DesignError for a radius that is not finite and > 0.
Segment circleFrom(const Eigen::Vector3d& here, double radius, double start_angle, bool ccw);
// From `here`, `length` [m] at `angle` [rad] from +x in the XY plane. Throws DesignError for a
// length that is not finite and > 0.
Segment lineFrom(const Eigen::Vector3d& here, double length, double angle);

}  // namespace pmfbc_motion
