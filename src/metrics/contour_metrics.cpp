#include "pmfbc_motion/metrics/contour_metrics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "pmfbc_motion/design/design_error.hpp"

namespace pmfbc_motion {

namespace {

PathIndex indexOf(std::vector<Segment> path) {
  if (path.empty()) throw DesignError("contour metrics: empty path");
  return PathIndex(std::move(path));
}

// The widest of the tolerances (none, or one per segment, finite and >= 0: else DesignError).
double widestOf(const std::vector<double>& tolerance, std::size_t segments) {
  if (!tolerance.empty() && tolerance.size() != segments)
    throw DesignError("contour metrics: one path tolerance per segment");
  double widest = 0.0;
  for (double t : tolerance) {
    if (!(t >= 0.0) || !std::isfinite(t))
      throw DesignError("contour metrics: a path tolerance must be finite and >= 0 m");
    widest = std::max(widest, t);
  }
  return widest;
}

}  // namespace

ContourMetrics::ContourMetrics(std::vector<Segment> path, std::vector<double> tolerance)
    : index_(indexOf(std::move(path))), tolerance_(std::move(tolerance)) {
  const std::vector<Segment>& p = index_.segments();
  widest_ = widestOf(tolerance_, p.size());
  circle_ =
      p.size() == 1 && p[0].isArc() && p[0].sweep() >= 2.0 * M_PI - 1e-12 && p[0].rise() == 0.0;
  rmin_ = std::numeric_limits<double>::infinity();
  rmax_ = 0.0;
}

void ContourMetrics::extend(const std::vector<Segment>& more, const std::vector<double>& tolerance,
                            std::size_t keep) {
  if (more.empty()) return;
  widestOf(tolerance, more.size());
  std::vector<Segment> path = index_.segments();
  std::vector<double> tol = tolerance_;
  if (!tol.empty() || !tolerance.empty()) {  // a segment without one: 0
    tol.resize(path.size(), 0.0);
    tol.insert(tol.end(), tolerance.begin(), tolerance.end());
    tol.resize(path.size() + more.size(), 0.0);
  }
  path.insert(path.end(), more.begin(), more.end());
  if (path.size() > keep) {
    const auto drop = static_cast<std::ptrdiff_t>(path.size() - std::max<std::size_t>(keep, 1));
    path.erase(path.begin(), path.begin() + drop);
    if (!tol.empty()) tol.erase(tol.begin(), tol.begin() + drop);
  }
  index_ = PathIndex(std::move(path));
  tolerance_ = std::move(tol);
  widest_ = widestOf(tolerance_, index_.segments().size());
  circle_ = false;
  plane_points_.clear();
}

double ContourMetrics::distance(const Eigen::Vector3d& p) const {
  return index_.distance(p);
}

Eigen::Vector3d ContourMetrics::closest(const Eigen::Vector3d& p) const {
  return index_.closest(p);
}

double ContourMetrics::add(const Eigen::Vector3d& r, const Eigen::Vector3d& a) {
  const double e = distance(a);
  ++n_;
  contour_sq_ += e * e;
  contour_max_ = std::max(contour_max_, e);
  beyond_max_ = std::max(beyond_max_, widest_ > 0.0 ? index_.beyond(a, tolerance_, widest_) : e);
  const Eigen::Vector3d t = r - a;
  tracking_sq_ += t.squaredNorm();
  tracking_max_ = std::max(tracking_max_, t.norm());
  tracking_sq_axis_ += t.cwiseAbs2();
  if (circle_) {
    const Segment& c = index_.segments()[0];
    const Eigen::Vector3d q = a - c.center();
    const Eigen::Vector3d u = (c.start() - c.center()).normalized();
    const Eigen::Vector3d v = c.tangent(0.0);
    const Eigen::Vector2d p(q.dot(u), q.dot(v));
    rmin_ = std::min(rmin_, p.norm());
    rmax_ = std::max(rmax_, p.norm());
    plane_points_.push_back(p);
  }
  return e;
}

ContourFigures ContourMetrics::figures() const {
  ContourFigures f;
  f.samples = n_;
  if (n_ == 0) return f;
  const double n = static_cast<double>(n_);
  f.contour_rms = std::sqrt(contour_sq_ / n);
  f.contour_max = contour_max_;
  f.beyond_tolerance_max = beyond_max_;
  f.tracking_rms = std::sqrt(tracking_sq_ / n);
  f.tracking_max = tracking_max_;
  f.tracking_rms_axis = (tracking_sq_axis_ / n).cwiseSqrt();
  f.circle = circle_;
  if (!circle_ || plane_points_.size() < 3) return f;
  f.roundness = rmax_ - rmin_;
  // Kasa fit: x^2 + y^2 + D x + E y + F = 0 in the least-squares sense; centre (-D/2, -E/2).
  Eigen::MatrixXd lhs(plane_points_.size(), 3);
  Eigen::VectorXd rhs(plane_points_.size());
  for (std::size_t i = 0; i < plane_points_.size(); ++i) {
    const Eigen::Vector2d& p = plane_points_[i];
    lhs.row(static_cast<Eigen::Index>(i)) << p.x(), p.y(), 1.0;
    rhs[static_cast<Eigen::Index>(i)] = -p.squaredNorm();
  }
  const Eigen::Vector3d x = lhs.colPivHouseholderQr().solve(rhs);
  const Eigen::Vector2d centre(-x[0] / 2.0, -x[1] / 2.0);
  double lo = std::numeric_limits<double>::infinity();
  double hi = 0.0;
  for (const Eigen::Vector2d& p : plane_points_) {
    lo = std::min(lo, (p - centre).norm());
    hi = std::max(hi, (p - centre).norm());
  }
  f.circular_deviation = hi - lo;
  return f;
}

}  // namespace pmfbc_motion
