// The figures of a contour run (DESIGN.md, Test contours and metrics; the paper's Tables 1-4),
// accumulated one cycle at a time from the programmed path, the reference r(k) and the actual
// position a(k):
//   contour error   e_c(k) = shortest distance from a(k) to the programmed path (exact);
//   beyond the tolerance: how far a(k) lies beyond the band of each segment's path tolerance
//                   (G64 P; a segment without one: its distance), the largest over the run;
//   tracking error  |r(k) - a(k)| (and per axis r_i(k) - a_i(k));
//   roundness       (circles) max - min of |a(k) - c| about the programmed centre c;
//   circular deviation (ISO 230-4 G) max - min of |a(k) - c_ls| about the least-squares centre
//                   c_ls of the actual points (Kasa fit in the circle's plane), i.e. the radial
//                   width of the band of concentric circles enclosing the actual path.
// RMS values are over every sample added. Lengths in m. Per-cycle add() takes about O(log
// segments) (path/path_index.hpp), and allocates only for a circle's points.
#pragma once

#include <Eigen/Dense>
#include <cstdint>
#include <vector>

#include "pmfbc_motion/path/path_index.hpp"
#include "pmfbc_motion/path/segment.hpp"

namespace pmfbc_motion {

struct ContourFigures {
  std::uint64_t samples = 0;
  double contour_rms = 0.0, contour_max = 0.0;
  double beyond_tolerance_max = 0.0;
  double tracking_rms = 0.0, tracking_max = 0.0;
  Eigen::Vector3d tracking_rms_axis = Eigen::Vector3d::Zero();
  bool circle = false;              // the path is a single full circle
  double roundness = 0.0;           // circles only
  double circular_deviation = 0.0;  // circles only
};

class ContourMetrics {
 public:
  // `tolerance`: empty (none) or one per segment [m], finite and >= 0. Throws DesignError for an
  // empty path or tolerances that do not fit it.
  explicit ContourMetrics(std::vector<Segment> path, std::vector<double> tolerance = {});

  // The next part of a path that comes in parts (a program planned as it runs): its segments and
  // their tolerances (as the constructor's) after the ones held, of which only the last `keep` are
  // kept: the contour error is then measured against them (the part of the path around the axes).
  // Throws DesignError for tolerances that do not fit.
  void extend(const std::vector<Segment>& more, const std::vector<double>& tolerance,
              std::size_t keep);
  // The contour error of a(k), and accumulates the sample.
  double add(const Eigen::Vector3d& reference, const Eigen::Vector3d& actual);
  // Shortest distance from p to the path; the nearest point of the path.
  double distance(const Eigen::Vector3d& p) const;
  Eigen::Vector3d closest(const Eigen::Vector3d& p) const;
  ContourFigures figures() const;
  const std::vector<Segment>& path() const { return index_.segments(); }

 private:
  PathIndex index_;
  std::vector<double> tolerance_;
  double widest_ = 0.0;
  bool circle_ = false;
  std::uint64_t n_ = 0;
  double contour_sq_ = 0.0, contour_max_ = 0.0, beyond_max_ = 0.0;
  double tracking_sq_ = 0.0, tracking_max_ = 0.0;
  Eigen::Vector3d tracking_sq_axis_ = Eigen::Vector3d::Zero();
  double rmin_ = 0.0, rmax_ = 0.0;
  // Circle: the actual points in the circle's plane (u, v about the programmed centre), kept for
  // the least-squares fit at the end.
  std::vector<Eigen::Vector2d> plane_points_;
};

}  // namespace pmfbc_motion
