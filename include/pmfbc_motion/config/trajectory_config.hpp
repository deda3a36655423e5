// The trajectory generator's part of the machine config (section `trajectory`): the tangential
// acceleration and jerk of the feed, per-axis velocity and acceleration limits of the planner (a
// machine axis per config axis, in order: the first is X, then Y, Z), the rapid feed of G0, the
// largest feed override, and a program's path mode until it sets one (`path_mode`: exact_stop,
// exact_path or continuous; `path_tolerance` [m]: G64's P and Q when a program gives none); the
// travel of every axis from the `limits` section. Validated once, here;
// errors name the file, line, key and value.
#pragma once

#include <string>
#include <vector>

#include "pmfbc_motion/path/path_mode.hpp"
#include "pmfbc_motion/path/trajectory.hpp"

namespace pmfbc_motion {

struct TrajectoryConfig {
  std::vector<std::string> axis_names;  // at most 3: X, Y, Z
  double sample_time = 0.001;
  PathLimits limits;          // defaults: DESIGN.md's 1 m/s^2 and 20 m/s^3, no axis limits
  double rapid_feed = 0.1;    // [m/s]
  double max_override = 1.5;  // [1] 150 %
  SegmentMode path_mode;      // exact stop, no tolerance
  // Per axis, the soft travel limits of the bridge's `limits` [m] (no path may leave them).
  std::vector<double> min_position, max_position;
};

// Throws ConfigError.
// The soft travel limits as a box for leavesTravel (path/travel.hpp): the machine's axes bounded,
// the others unbounded.
void travelBox(const TrajectoryConfig& config, Eigen::Vector3d* lo, Eigen::Vector3d* hi);

TrajectoryConfig loadTrajectoryConfig(const std::string& path);
TrajectoryConfig parseTrajectoryConfig(const std::string& yaml_text, const std::string& source);

}  // namespace pmfbc_motion
