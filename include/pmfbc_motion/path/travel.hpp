// The soft travel limits of a path: every point of it within [lo, hi] per machine axis (X, Y, Z),
// where an axis that starts outside its travel (the cell recovered there) may move back in but not
// further out: its bound widens to where it starts. Exact for arcs (Segment::bounds).
#pragma once

#include <Eigen/Dense>
#include <optional>
#include <string>
#include <vector>

#include "pmfbc_motion/path/segment.hpp"

namespace pmfbc_motion {

struct TravelViolation {
  std::size_t segment = 0;  // the first segment that leaves it
  std::string why;          // e.g. "reaches X 1e+09 m, outside the travel [-0.5, 0.5] m"
};

std::optional<TravelViolation> leavesTravel(const std::vector<Segment>& path,
                                            const Eigen::Vector3d& start, const Eigen::Vector3d& lo,
                                            const Eigen::Vector3d& hi);

}  // namespace pmfbc_motion
