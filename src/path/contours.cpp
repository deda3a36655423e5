#include "pmfbc_motion/path/contours.hpp"

#include <cmath>

#include "pmfbc_motion/design/design_error.hpp"

namespace pmfbc_motion {

Segment circleFrom(const Eigen::Vector3d& here, double radius, double start_angle, bool ccw) {
  if (!(radius > 0.0) || !std::isfinite(radius))
    throw DesignError("circle: radius must be finite and > 0");
  if (!std::isfinite(start_angle)) throw DesignError("circle: start_angle must be finite");
  const Eigen::Vector3d center =
      here - radius * Eigen::Vector3d(std::cos(start_angle), std::sin(start_angle), 0.0);
  return Segment::arc(here, center, 2.0 * M_PI, ccw, Plane::kXY, here);
}

Segment lineFrom(const Eigen::Vector3d& here, double length, double angle) {
  if (!(length > 0.0) || !std::isfinite(length))
    throw DesignError("line: length must be finite and > 0");
  if (!std::isfinite(angle)) throw DesignError("line: angle must be finite");
  return Segment::line(here,
                       here + length * Eigen::Vector3d(std::cos(angle), std::sin(angle), 0.0));
}

}  // namespace pmfbc_motion
