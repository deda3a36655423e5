#include "pmfbc_motion/path/corner_blend.hpp"

#include <algorithm>
#include <cmath>

#include "pmfbc_motion/design/design_error.hpp"
#include "pmfbc_motion/path/golden_section.hpp"
#include "pmfbc_motion/path/segment.hpp"

namespace pmfbc_motion {
namespace {

// 5-point Gauss-Legendre on [-1, 1].
constexpr double kNodes[5] = {-0.9061798459386640, -0.5384693101056831, 0.0, 0.5384693101056831,
                              0.9061798459386640};
constexpr double kWeights[5] = {0.2369268850561891, 0.4786286704993665, 0.5688888888888889,
                                0.4786286704993665, 0.2369268850561891};

}  // namespace

CornerBlend::CornerBlend(const Eigen::Vector3d& corner, const Eigen::Vector3d& in,
                         const Eigen::Vector3d& out, double reach) {
  if (!corner.allFinite() || !in.allFinite() || !out.allFinite() || !(reach > 0.0) ||
      !std::isfinite(reach))
    throw DesignError("corner blend: non-finite corner or directions, or a reach that is not > 0");
  const double turn = std::atan2(in.cross(out).norm(), in.dot(out));
  if (!(turn > 0.0) || !(turn < M_PI))
    throw DesignError("corner blend: the lines must turn by more than 0 and less than pi");
  p_ = {corner - reach * in,        corner - 0.6 * reach * in,  corner - 0.2 * reach * in,
        corner + 0.2 * reach * out, corner + 0.6 * reach * out, corner + reach * out};
  tabulate();
}

// A quintic Bezier curve B(u) with B'(0) = d t0 and B''(0) = d^2 k0 (d = 2 reach) has its
// curvature vector k0 at u = 0: P1 = P0 + d t0 / 5, P2 = P0 + 2 d t0 / 5 + d^2 k0 / 20; the same
// backwards from P5.
CornerBlend::CornerBlend(const BlendEnd& from, const BlendEnd& to, double reach) {
  for (const BlendEnd* e : {&from, &to})
    if (!e->point.allFinite() || !e->tangent.allFinite() || !e->curvature.allFinite())
      throw DesignError("corner blend: a non-finite end point, tangent or curvature");
  if (!(reach > 0.0) || !std::isfinite(reach))
    throw DesignError("corner blend: the reach must be finite and > 0");
  if (!(from.tangent.dot(to.tangent) > -1.0 + 1e-12))
    throw DesignError("corner blend: the path must not reverse");
  const double d = 2.0 * reach;
  p_ = {from.point,
        from.point + 0.2 * d * from.tangent,
        from.point + 0.4 * d * from.tangent + 0.05 * d * d * from.curvature,
        to.point - 0.4 * d * to.tangent + 0.05 * d * d * to.curvature,
        to.point - 0.2 * d * to.tangent,
        to.point};
  tabulate();
}

void CornerBlend::tabulate() {
  table_[0] = 0.0;
  for (int i = 0; i < kIntervals; ++i) {
    const double a = static_cast<double>(i) / kIntervals;
    const double b = static_cast<double>(i + 1) / kIntervals;
    double sum = 0.0;
    for (int k = 0; k < 5; ++k)
      sum += kWeights[k] * first(0.5 * (a + b) + 0.5 * (b - a) * kNodes[k]).norm();
    table_[static_cast<std::size_t>(i) + 1] =
        table_[static_cast<std::size_t>(i)] + 0.5 * (b - a) * sum;
  }
}

double CornerBlend::reachFor(double tolerance, double turn) {
  return tolerance / (0.375 * std::sin(0.5 * turn));
}

Eigen::Vector3d CornerBlend::at(double u) const {
  const double v = 1.0 - u;
  return v * v * v * v * v * p_[0] + 5.0 * u * v * v * v * v * p_[1] +
         10.0 * u * u * v * v * v * p_[2] + 10.0 * u * u * u * v * v * p_[3] +
         5.0 * u * u * u * u * v * p_[4] + u * u * u * u * u * p_[5];
}

Eigen::Vector3d CornerBlend::first(double u) const {
  const double v = 1.0 - u;
  return 5.0 * (v * v * v * v * (p_[1] - p_[0]) + 4.0 * u * v * v * v * (p_[2] - p_[1]) +
                6.0 * u * u * v * v * (p_[3] - p_[2]) + 4.0 * u * u * u * v * (p_[4] - p_[3]) +
                u * u * u * u * (p_[5] - p_[4]));
}

Eigen::Vector3d CornerBlend::second(double u) const {
  const double v = 1.0 - u;
  return 20.0 * (v * v * v * (p_[2] - 2.0 * p_[1] + p_[0]) +
                 3.0 * u * v * v * (p_[3] - 2.0 * p_[2] + p_[1]) +
                 3.0 * u * u * v * (p_[4] - 2.0 * p_[3] + p_[2]) +
                 u * u * u * (p_[5] - 2.0 * p_[4] + p_[3]));
}

double CornerBlend::lengthTo(double u) const {
  const int i = std::clamp(static_cast<int>(u * kIntervals), 0, kIntervals - 1);
  const double a = static_cast<double>(i) / kIntervals;
  double sum = 0.0;
  for (int k = 0; k < 5; ++k)
    sum += kWeights[k] * first(0.5 * (a + u) + 0.5 * (u - a) * kNodes[k]).norm();
  return table_[static_cast<std::size_t>(i)] + 0.5 * (u - a) * sum;
}

double CornerBlend::parameterAt(double s) const {
  if (s <= 0.0) return 0.0;
  if (s >= length()) return 1.0;
  const int i = std::clamp(
      static_cast<int>(std::upper_bound(table_.begin(), table_.end(), s) - table_.begin()) - 1, 0,
      kIntervals - 1);
  const double a = static_cast<double>(i) / kIntervals;
  const double b = static_cast<double>(i + 1) / kIntervals;
  const double la = table_[static_cast<std::size_t>(i)];
  const double lb = table_[static_cast<std::size_t>(i) + 1];
  double u = a + (b - a) * (s - la) / (lb - la);
  for (int it = 0; it < 6; ++it) {
    const double step = (lengthTo(u) - s) / first(u).norm();
    u = std::clamp(u - step, a, b);
    if (std::abs(step) < 1e-15) break;
  }
  return u;
}

Eigen::Vector3d CornerBlend::point(double s) const {
  if (s >= length()) return p_[5];
  return at(parameterAt(s));
}

Eigen::Vector3d CornerBlend::tangent(double s) const {
  return first(parameterAt(s)).normalized();
}

Eigen::Vector3d CornerBlend::curvature(double s) const {
  const double u = parameterAt(s);
  const Eigen::Vector3d d = first(u);
  const Eigen::Vector3d dd = second(u);
  const double n2 = d.squaredNorm();
  return d.cross(dd).cross(d) / (n2 * n2);
}

Eigen::Vector3d CornerBlend::closest(const Eigen::Vector3d& p) const {
  // The nearest of 64 samples, refined by golden-section search in its bracket.
  constexpr int kSamples = 64;
  int best = 0;
  double best_d = (at(0.0) - p).squaredNorm();
  for (int i = 1; i <= kSamples; ++i) {
    const double d = (at(static_cast<double>(i) / kSamples) - p).squaredNorm();
    if (d < best_d) best_d = d, best = i;
  }
  const auto f = [&](double u) { return (at(u) - p).squaredNorm(); };
  const auto [lo, hi] = goldenSection(f, std::max(0.0, (best - 1.0) / kSamples),
                                      std::min(1.0, (best + 1.0) / kSamples));
  Eigen::Vector3d out = at(static_cast<double>(best) / kSamples);
  for (double u : {lo, hi, 0.5 * (lo + hi)})
    if (f(u) < (out - p).squaredNorm()) out = at(u);
  return out;
}

double CornerBlend::deviation(const Segment& before, const Segment& after) const {
  const auto away = [&](double u) {
    const Eigen::Vector3d q = at(u);
    return std::min(before.distance(q), after.distance(q));
  };
  constexpr int kSamples = 64;
  int far = 0;
  double most = away(0.0);
  for (int i = 1; i <= kSamples; ++i) {
    const double d = away(static_cast<double>(i) / kSamples);
    if (d > most) most = d, far = i;
  }
  const auto [lo, hi] =
      goldenSection([&](double u) { return -away(u); }, std::max(0.0, (far - 1.0) / kSamples),
                    std::min(1.0, (far + 1.0) / kSamples));
  for (double u : {lo, hi, 0.5 * (lo + hi)}) most = std::max(most, away(u));
  return most;
}

void CornerBlend::bounds(Eigen::Vector3d* lo, Eigen::Vector3d* hi) const {
  *lo = p_[0];
  *hi = p_[0];
  for (const Eigen::Vector3d& q : p_) {
    *lo = lo->cwiseMin(q);
    *hi = hi->cwiseMax(q);
  }
}

}  // namespace pmfbc_motion
