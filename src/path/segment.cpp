#include "pmfbc_motion/path/segment.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "pmfbc_motion/design/design_error.hpp"
#include "pmfbc_motion/path/corner_blend.hpp"
#include "pmfbc_motion/path/golden_section.hpp"

namespace pmfbc_motion {
namespace {

Eigen::Vector3d normalOf(Plane plane) {
  switch (plane) {
    case Plane::kXY:
      return Eigen::Vector3d::UnitZ();
    case Plane::kZX:
      return Eigen::Vector3d::UnitY();
    case Plane::kYZ:
      return Eigen::Vector3d::UnitX();
  }
  return Eigen::Vector3d::UnitZ();
}

}  // namespace

Segment Segment::line(const Eigen::Vector3d& start, const Eigen::Vector3d& end) {
  const Eigen::Vector3d d = end - start;
  if (!d.allFinite() || !start.allFinite()) throw DesignError("line: non-finite point");
  if (!(d.norm() > 0.0)) throw DesignError("line: start and end are the same point");
  Segment s;
  s.origin_ = start;
  s.u_ = d / d.norm();
  s.length_ = d.norm();
  s.end_ = end;
  return s;
}

Segment Segment::arc(const Eigen::Vector3d& start, const Eigen::Vector3d& center, double sweep,
                     bool ccw, Plane plane, const std::optional<Eigen::Vector3d>& end,
                     double rise) {
  if (!start.allFinite() || !center.allFinite() || !std::isfinite(sweep) || !std::isfinite(rise))
    throw DesignError("arc: non-finite start, center, sweep or rise");
  const Eigen::Vector3d n = normalOf(plane);
  const Eigen::Vector3d r = start - center;
  if (std::abs(r.dot(n)) > 1e-12 * std::max(1.0, r.norm()))
    throw DesignError("arc: start and center are not in the arc's plane");
  const double radius = r.norm();
  if (!(radius > 0.0)) throw DesignError("arc: radius must be > 0");
  if (!(sweep > 0.0) || sweep > 2.0 * M_PI + 1e-12)
    throw DesignError("arc: sweep must be in (0, 2 pi]");
  Segment s;
  s.arc_ = true;
  s.origin_ = center;
  s.center_ = center;
  s.start_ = start;
  s.radius_ = radius;
  s.sweep_ = sweep;
  s.ccw_ = ccw;
  s.plane_ = plane;
  s.u_ = r / radius;
  s.v_ = (ccw ? 1.0 : -1.0) * n.cross(s.u_);
  s.n_ = n;
  s.rise_ = rise;
  s.length_ = rise == 0.0 ? radius * sweep : std::hypot(radius * sweep, rise);
  s.end_ = center + radius * (std::cos(sweep) * s.u_ + std::sin(sweep) * s.v_) + rise * n;
  if (!s.end_.allFinite() || !std::isfinite(s.length_))
    throw DesignError("arc: the end point or the length is not finite");
  if (sweep >= 2.0 * M_PI) s.end_ = start + rise * n;  // a full turn closes exactly
  if (end) {
    if ((*end - s.end_).norm() > 1e-9)
      throw DesignError("arc: the end point does not lie at the sweep");
    s.end_ = *end;
  }
  return s;
}

Segment Segment::blend(const CornerBlend& blend) {
  Segment s;
  s.blend_ = std::make_shared<const CornerBlend>(blend);
  s.origin_ = blend.start();
  s.length_ = blend.length();
  s.end_ = blend.end();
  return s;
}

Segment Segment::part(double from, double to) const {
  if (blend_) throw DesignError("segment: a part of a blend");
  if (!(from >= 0.0) || !(to > from) || !(to <= length_))
    throw DesignError("segment: a part must lie within the segment and be longer than 0");
  if (!arc_) return line(point(from), point(to));
  const double a = angleAt(from);
  const double b = to >= length_ ? sweep_ : angleAt(to);
  const Eigen::Vector3d center =
      rise_ == 0.0 ? center_ : Eigen::Vector3d(center_ + (a / sweep_) * rise_ * n_);
  return arc(point(from), center, b - a, ccw_, plane_, point(to), rise_ * (b - a) / sweep_);
}

double Segment::angleAt(double s) const {
  return rise_ == 0.0 ? s / radius_ : s / length_ * sweep_;
}

Eigen::Vector3d Segment::point(double s) const {
  if (s >= length_) return end_;
  if (arc_ && s <= 0.0) return start_;
  if (blend_) return blend_->point(s);
  s = std::clamp(s, 0.0, length_);
  if (!arc_) return origin_ + s * u_;
  const double phi = angleAt(s);
  const Eigen::Vector3d p = center_ + radius_ * (std::cos(phi) * u_ + std::sin(phi) * v_);
  return rise_ == 0.0 ? p : Eigen::Vector3d(p + (phi / sweep_) * rise_ * n_);
}

void Segment::bounds(Eigen::Vector3d* lo, Eigen::Vector3d* hi) const {
  if (blend_) return blend_->bounds(lo, hi);
  *lo = start().cwiseMin(end_);
  *hi = start().cwiseMax(end_);
  if (!arc_) return;
  // Along each axis j the arc is c_j + r (u_j cos phi + v_j sin phi): extreme where
  // tan phi = v_j / u_j, at phi* = atan2(v_j, u_j) and phi* + pi, if within the sweep.
  constexpr double kPi = 3.14159265358979323846;
  for (int j = 0; j < 3; ++j) {
    if (u_[j] == 0.0 && v_[j] == 0.0) continue;
    const double first = std::atan2(v_[j], u_[j]);
    for (double phi : {first, first + kPi, first - kPi, first + 2.0 * kPi}) {
      if (phi < 0.0 || phi > sweep_) continue;
      const double x = center_[j] + radius_ * (u_[j] * std::cos(phi) + v_[j] * std::sin(phi));
      (*lo)[j] = std::min((*lo)[j], x);
      (*hi)[j] = std::max((*hi)[j], x);
    }
  }
}

Eigen::Vector3d Segment::tangent(double s) const {
  if (blend_) return blend_->tangent(s);
  if (!arc_) return u_;
  const double phi = angleAt(std::clamp(s, 0.0, length_));
  const Eigen::Vector3d t = -std::sin(phi) * u_ + std::cos(phi) * v_;
  if (rise_ == 0.0) return t;
  return (radius_ * sweep_ * t + rise_ * n_) / length_;
}

Eigen::Vector3d Segment::curvature(double s) const {
  if (blend_) return blend_->curvature(s);
  if (!arc_) return Eigen::Vector3d::Zero();
  const double phi = angleAt(std::clamp(s, 0.0, length_));
  const double h = rise_ / sweep_;
  return -(std::cos(phi) * u_ + std::sin(phi) * v_) * (radius_ / (radius_ * radius_ + h * h));
}

// On a helix, the squared distance from p at angle phi is
//   f(phi) = a^2 + b^2 + R^2 - 2 R (a cos phi + b sin phi) + (h - k phi)^2,
// (a, b, h: p - c along u, v, n; k = rise / sweep): sampled every 1/64 of a turn, every local
// minimum of the samples (and both ends) refined by golden-section search in its bracket.
double Segment::nearestAngle(const Eigen::Vector3d& p) const {
  const Eigen::Vector3d q = p - center_;
  const double a = q.dot(u_), b = q.dot(v_), h = q.dot(n_);
  const double k = rise_ / sweep_;
  const auto f = [&](double phi) {
    const double dh = h - k * phi;
    return -2.0 * radius_ * (a * std::cos(phi) + b * std::sin(phi)) + dh * dh;
  };
  const int n = std::max(8, static_cast<int>(std::ceil(sweep_ / (2.0 * M_PI) * 64.0)));
  const double step = sweep_ / n;
  std::vector<double> v(static_cast<std::size_t>(n) + 1);
  for (int i = 0; i <= n; ++i) v[static_cast<std::size_t>(i)] = f(i * step);
  double best_phi = 0.0, best = v[0];
  for (int i = 0; i <= n; ++i) {
    const double here = v[static_cast<std::size_t>(i)];
    const bool left = i == 0 || here <= v[static_cast<std::size_t>(i - 1)];
    const bool right = i == n || here <= v[static_cast<std::size_t>(i + 1)];
    if (!left || !right) continue;
    const auto [lo, hi] =
        goldenSection(f, std::max(0.0, (i - 1) * step), std::min(sweep_, (i + 1) * step));
    for (double x : {lo, hi, 0.5 * (lo + hi), i * step}) {
      const double fx = f(std::clamp(x, 0.0, sweep_));
      if (fx < best) best = fx, best_phi = std::clamp(x, 0.0, sweep_);
    }
  }
  return best_phi;
}

double Segment::distance(const Eigen::Vector3d& p) const {
  if (blend_) return (p - blend_->closest(p)).norm();
  if (!arc_) {
    const double t = std::clamp((p - origin_).dot(u_), 0.0, length_);
    return (p - (origin_ + t * u_)).norm();
  }
  if (rise_ != 0.0) return (p - closest(p)).norm();
  const Eigen::Vector3d q = p - center_;
  const double a = q.dot(u_);
  const double b = q.dot(v_);
  const Eigen::Vector3d n = u_.cross(v_);
  const double h = q.dot(n);
  double phi = std::atan2(b, a);  // angle in the direction of travel, (-pi, pi]
  if (phi < 0.0) phi += 2.0 * M_PI;
  if (phi <= sweep_ && std::hypot(a, b) > 0.0) return std::hypot(h, std::hypot(a, b) - radius_);
  if (std::hypot(a, b) == 0.0) return std::hypot(h, radius_);  // on the axis: every point is R away
  return std::min((p - point(0.0)).norm(), (p - point(length_)).norm());
}

Eigen::Vector3d Segment::closest(const Eigen::Vector3d& p) const {
  if (blend_) return blend_->closest(p);
  if (!arc_) return origin_ + std::clamp((p - origin_).dot(u_), 0.0, length_) * u_;
  if (rise_ != 0.0) return point(nearestAngle(p) / sweep_ * length_);
  const Eigen::Vector3d q = p - center_;
  const double a = q.dot(u_);
  const double b = q.dot(v_);
  const double r = std::hypot(a, b);
  if (r == 0.0) return point(0.0);
  double phi = std::atan2(b, a);
  if (phi < 0.0) phi += 2.0 * M_PI;
  if (phi <= sweep_) return center_ + radius_ * (a * u_ + b * v_) / r;
  const Eigen::Vector3d s = point(0.0);
  return (p - s).norm() <= (p - end_).norm() ? s : end_;
}

double distanceToPath(const std::vector<Segment>& path, const Eigen::Vector3d& p) {
  double d = std::numeric_limits<double>::infinity();
  for (const Segment& s : path) d = std::min(d, s.distance(p));
  return d;
}

Eigen::Vector3d closestOnPath(const std::vector<Segment>& path, const Eigen::Vector3d& p) {
  Eigen::Vector3d best = path.front().closest(p);
  for (std::size_t i = 1; i < path.size(); ++i) {
    const Eigen::Vector3d c = path[i].closest(p);
    if ((p - c).norm() < (p - best).norm()) best = c;
  }
  return best;
}

}  // namespace pmfbc_motion
