#include "pmfbc_motion/path/path_index.hpp"

#include <algorithm>
#include <limits>
#include <numeric>

#include "pmfbc_motion/design/design_error.hpp"

namespace pmfbc_motion {
namespace {

constexpr std::uint32_t kLeafSize = 4;

double boxDistance(const Eigen::Vector3d& p, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  return (lo - p).cwiseMax(p - hi).cwiseMax(0.0).norm();
}

}  // namespace

PathIndex::PathIndex(std::vector<Segment> path) : path_(std::move(path)) {
  if (path_.empty()) throw DesignError("path index: empty path");
  if (path_.size() >= std::numeric_limits<std::uint32_t>::max() / 2)
    throw DesignError("path index: too many segments");
  lo_.resize(path_.size());
  hi_.resize(path_.size());
  for (std::size_t i = 0; i < path_.size(); ++i) path_[i].bounds(&lo_[i], &hi_[i]);
  order_.resize(path_.size());
  std::iota(order_.begin(), order_.end(), 0u);
  nodes_.reserve(2 * path_.size() / kLeafSize + 2);
  build(0, static_cast<std::uint32_t>(path_.size()));
}

std::uint32_t PathIndex::build(std::uint32_t begin, std::uint32_t end) {
  const auto id = static_cast<std::uint32_t>(nodes_.size());
  nodes_.emplace_back();
  Node node;
  node.lo = lo_[order_[begin]];
  node.hi = hi_[order_[begin]];
  for (std::uint32_t i = begin; i < end; ++i) {
    node.lo = node.lo.cwiseMin(lo_[order_[i]]);
    node.hi = node.hi.cwiseMax(hi_[order_[i]]);
  }
  node.begin = begin;
  node.end = end;
  if (end - begin > kLeafSize) {
    // Split at the median of the boxes' centres along the widest axis of the node's box.
    Eigen::Index axis = 0;
    (node.hi - node.lo).maxCoeff(&axis);
    const std::uint32_t mid = begin + (end - begin) / 2;
    std::nth_element(order_.begin() + begin, order_.begin() + mid, order_.begin() + end,
                     [&](std::uint32_t a, std::uint32_t b) {
                       return lo_[a][axis] + hi_[a][axis] < lo_[b][axis] + hi_[b][axis];
                     });
    node.left = build(begin, mid);
    node.right = build(mid, end);
  }
  nodes_[id] = node;
  return id;
}

template <typename Visit>
void PathIndex::search(const Eigen::Vector3d& p, double& best, Visit visit) const {
  std::uint32_t stack[64];  // depth ~log2(n / kLeafSize) + 1: far below 64 for 2^31 segments
  std::size_t depth = 0;
  stack[depth++] = 0;
  while (depth > 0) {
    const Node& n = nodes_[stack[--depth]];
    if (boxDistance(p, n.lo, n.hi) > best + kSlack) continue;
    if (n.left == 0 && n.right == 0) {
      for (std::uint32_t i = n.begin; i < n.end; ++i)
        if (boxDistance(p, lo_[order_[i]], hi_[order_[i]]) <= best + kSlack) visit(order_[i], best);
      continue;
    }
    // The nearer child on top of the stack: searched first, so the farther one is often skipped.
    const double dl = boxDistance(p, nodes_[n.left].lo, nodes_[n.left].hi);
    const double dr = boxDistance(p, nodes_[n.right].lo, nodes_[n.right].hi);
    stack[depth++] = dl <= dr ? n.right : n.left;
    stack[depth++] = dl <= dr ? n.left : n.right;
  }
}

double PathIndex::distance(const Eigen::Vector3d& p, std::size_t* visited) const {
  double best = std::numeric_limits<double>::infinity();
  std::size_t n = 0;
  search(p, best, [&](std::uint32_t i, double& b) {
    b = std::min(b, path_[i].distance(p));
    ++n;
  });
  if (visited != nullptr) *visited += n;
  return best;
}

double PathIndex::beyond(const Eigen::Vector3d& p, const std::vector<double>& tolerance,
                         double widest) const {
  if (tolerance.size() != path_.size()) throw DesignError("path index: one tolerance per segment");
  // search() skips a box farther than its best: with best = excess + widest, no segment in it can
  // lie less far beyond its band (its excess + widest >= its distance >= the box's).
  double best = std::numeric_limits<double>::infinity();
  search(p, best, [&](std::uint32_t i, double& b) {
    b = std::min(b, std::max(0.0, path_[i].distance(p) - tolerance[i]) + widest);
  });
  return std::max(0.0, best - widest);
}

Eigen::Vector3d PathIndex::closest(const Eigen::Vector3d& p) const {
  double best = std::numeric_limits<double>::infinity();
  std::uint32_t best_index = 0;
  Eigen::Vector3d best_point = path_.front().closest(p);
  search(p, best, [&](std::uint32_t i, double& b) {
    const Eigen::Vector3d c = path_[i].closest(p);
    const double d = (p - c).norm();
    if (d < b || (d == b && i < best_index)) {
      b = d;
      best_index = i;
      best_point = c;
    }
  });
  return best_point;
}

}  // namespace pmfbc_motion
