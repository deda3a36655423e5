// A path of segments with a bounding-box tree over them, for the exact shortest distance from a
// point to the whole path in about O(log n) instead of O(n). The contour monitor asks it once per
// cycle: on a program of thousands of segments a linear scan takes longer than a lockstep cycle,
// and the monitor then falls behind and loses samples.
//
// distance() and closest() return exactly what distanceToPath() and closestOnPath() return (the
// same segments' figures; among equally near segments the first): a subtree is skipped only when
// its box is farther than the best segment so far by more than kSlack, far above the rounding of
// the box and segment distances.
#pragma once

#include <Eigen/Dense>
#include <cstdint>
#include <vector>

#include "pmfbc_motion/path/segment.hpp"

namespace pmfbc_motion {

class PathIndex {
 public:
  static constexpr double kSlack = 1e-12;  // [m]

  // Throws DesignError for an empty path.
  explicit PathIndex(std::vector<Segment> path);

  // `visited`, when given, counts the segments whose distance was computed.
  double distance(const Eigen::Vector3d& p, std::size_t* visited = nullptr) const;
  Eigen::Vector3d closest(const Eigen::Vector3d& p) const;
  // How far p lies beyond the band of width tolerance[i] about every segment i: the least of
  // max(0, distance to segment i - tolerance[i]) (0 inside the band). `widest` is the largest
  // tolerance. Throws DesignError for a tolerance per segment that does not match the path.
  double beyond(const Eigen::Vector3d& p, const std::vector<double>& tolerance,
                double widest) const;
  const std::vector<Segment>& segments() const { return path_; }

 private:
  struct Node {
    Eigen::Vector3d lo, hi;
    std::uint32_t left = 0, right = 0;  // children (internal nodes)
    std::uint32_t begin = 0, end = 0;   // order_[begin, end) (leaves: left == right == 0)
  };
  std::uint32_t build(std::uint32_t begin, std::uint32_t end);
  // Visits the segments of every subtree whose box may hold a point nearer than `best` (which
  // `visit(segment index, best)` lowers); `best` is the nearest distance found so far.
  template <typename Visit>
  void search(const Eigen::Vector3d& p, double& best, Visit visit) const;

  std::vector<Segment> path_;
  std::vector<Eigen::Vector3d> lo_, hi_;  // each segment's box
  std::vector<std::uint32_t> order_;      // segment indices, grouped by leaf
  std::vector<Node> nodes_;               // nodes_[0] is the root
};

}  // namespace pmfbc_motion
