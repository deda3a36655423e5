#include "pmfbc_motion/path/s_curve.hpp"

#include <algorithm>
#include <cmath>

#include "pmfbc_motion/design/design_error.hpp"

namespace pmfbc_motion {
namespace {

// Phases of the speed-up from rest to speed v under (a_max, j): jerk time, constant-acceleration
// time, the acceleration reached and the distance covered.
struct Ramp {
  double tj, ta, a, distance;
};

Ramp ramp(double v, double a_max, double j) {
  Ramp r{};
  if (v * j >= a_max * a_max) {
    r.a = a_max;
    r.tj = a_max / j;
    r.ta = v / a_max - r.tj;
  } else {
    r.a = std::sqrt(v * j);
    r.tj = r.a / j;
    r.ta = 0.0;
  }
  r.distance = v * (r.ta + 2.0 * r.tj) / 2.0;  // by symmetry of the speed curve
  return r;
}

}  // namespace

SCurve::SCurve(double distance, const MotionLimits& l) : distance_(distance), j_(l.jerk) {
  for (double x : {l.velocity, l.acceleration, l.jerk})
    if (!(x > 0.0) || !std::isfinite(x))
      throw DesignError("S-curve: velocity, acceleration and jerk limits must be finite and > 0");
  if (!(distance >= 0.0) || !std::isfinite(distance))
    throw DesignError("S-curve: distance must be finite and >= 0");
  if (distance == 0.0) return;
  double v = l.velocity;
  Ramp r = ramp(v, l.acceleration, l.jerk);
  if (2.0 * r.distance > distance) {
    // Too short for the feed: the largest peak speed whose two ramps fit (monotonic: bisection).
    double lo = 0.0;
    double hi = v;
    for (int i = 0; i < 200; ++i) {
      const double mid = 0.5 * (lo + hi);
      (2.0 * ramp(mid, l.acceleration, l.jerk).distance > distance ? hi : lo) = mid;
    }
    v = lo;
    r = ramp(v, l.acceleration, l.jerk);
  }
  v_ = v;
  a_ = r.a;
  tj_ = r.tj;
  ta_ = r.ta;
  tv_ = std::max(0.0, (distance - 2.0 * r.distance) / v);
}

SCurve::State SCurve::at(double t) const {
  if (distance_ == 0.0) return {0.0, 0.0, 0.0};
  t = std::clamp(t, 0.0, duration());
  // Integrate the piecewise-constant jerk exactly, phase by phase.
  const double jerks[7] = {j_, 0.0, -j_, 0.0, -j_, 0.0, j_};
  const double times[7] = {tj_, ta_, tj_, tv_, tj_, ta_, tj_};
  State x{0.0, 0.0, 0.0};
  for (int i = 0; i < 7 && t > 0.0; ++i) {
    const double dt = std::min(t, times[i]);
    const double jk = jerks[i];
    x.s += x.v * dt + x.a * dt * dt / 2.0 + jk * dt * dt * dt / 6.0;
    x.v += x.a * dt + jk * dt * dt / 2.0;
    x.a += jk * dt;
    t -= dt;
  }
  return x;
}

double SCurve::position(double t) const {
  if (t >= duration()) return distance_;  // exactly on the end point
  return std::min(at(t).s, distance_);
}

double SCurve::velocity(double t) const {
  return t >= duration() ? 0.0 : at(t).v;
}

double SCurve::acceleration(double t) const {
  return t >= duration() ? 0.0 : at(t).a;
}

}  // namespace pmfbc_motion
