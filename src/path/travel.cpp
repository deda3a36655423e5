#include "pmfbc_motion/path/travel.hpp"

#include <algorithm>
#include <sstream>

namespace pmfbc_motion {

std::optional<TravelViolation> leavesTravel(const std::vector<Segment>& path,
                                            const Eigen::Vector3d& start, const Eigen::Vector3d& lo,
                                            const Eigen::Vector3d& hi) {
  const Eigen::Vector3d low = lo.cwiseMin(start);
  const Eigen::Vector3d high = hi.cwiseMax(start);
  for (std::size_t i = 0; i < path.size(); ++i) {
    Eigen::Vector3d a, b;
    path[i].bounds(&a, &b);
    for (int j = 0; j < 3; ++j) {
      // A margin of 1 nm: a path ending exactly on a limit stays within it.
      const bool below = a[j] < low[j] - 1e-9;
      if (!below && !(b[j] > high[j] + 1e-9)) continue;
      std::ostringstream why;
      why << "reaches "
          << "XYZ"[j] << " " << (below ? a[j] : b[j]) << " m, outside the travel [" << lo[j] << ", "
          << hi[j] << "] m";
      return TravelViolation{i, why.str()};
    }
  }
  return std::nullopt;
}

}  // namespace pmfbc_motion
