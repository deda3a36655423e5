#include "pmfbc_motion/path/s_curve.hpp"

#include <algorithm>
#include <cmath>

#include "pmfbc_motion/design/design_error.hpp"

namespace pmfbc_motion {
namespace {

void checkLimits(const MotionLimits& l) {
  for (double x : {l.acceleration, l.jerk})
    if (!(x > 0.0) || !std::isfinite(x))
      throw DesignError("S-curve: acceleration and jerk limits must be finite and > 0");
  if (!(l.velocity >= 0.0) || !std::isfinite(l.velocity))
    throw DesignError("S-curve: the target velocity must be finite and >= 0");
}

}  // namespace

void SCurve::add(double duration, double jerk) {
  if (duration > 0.0) phases_[static_cast<std::size_t>(n_++)] = Phase{duration, jerk};
}

// From (v0, a0) to (v1, 0) in the least time: bring the acceleration to a peak (at most a_max),
// hold it, and back to zero. Mirrored (sigma = -1) when the speed must come down.
void SCurve::addSpeedChange(double v0, double a0, double v1, double a_max) {
  const double flat = v0 + a0 * std::abs(a0) / (2.0 * j_);  // speed when a0 is brought to 0 at once
  if (std::abs(v1 - flat) <= 1e-15 * std::max({1.0, std::abs(v0), std::abs(v1)})) {
    add(std::abs(a0) / j_, a0 > 0.0 ? -j_ : j_);
    return;
  }
  const double sigma = v1 > flat ? 1.0 : -1.0;
  const double w = sigma * (v1 - v0);  // the speed to gain, mirrored
  const double b0 = sigma * a0;
  double peak = std::sqrt((2.0 * j_ * w + b0 * b0) / 2.0);
  double hold = 0.0;
  if (peak > a_max) {
    peak = a_max;
    hold = (w - (2.0 * a_max * a_max - b0 * b0) / (2.0 * j_)) / a_max;
  }
  add((peak - b0) / j_, sigma * j_);
  add(std::max(0.0, hold), 0.0);
  add(peak / j_, -sigma * j_);
}

SCurve::State SCurve::integrate(double t) const {
  t = std::clamp(t, 0.0, duration_);
  State x{0.0, v0_, a0_};
  for (int i = 0; i < n_ && t > 0.0; ++i) {
    const Phase& p = phases_[static_cast<std::size_t>(i)];
    const double dt = std::min(t, p.duration);
    x.s += x.v * dt + x.a * dt * dt / 2.0 + p.jerk * dt * dt * dt / 6.0;
    x.v += x.a * dt + p.jerk * dt * dt / 2.0;
    x.a += p.jerk * dt;
    t -= dt;
  }
  return x;
}

void SCurve::finish(double distance) {
  duration_ = 0.0;
  for (int i = 0; i < n_; ++i) duration_ += phases_[static_cast<std::size_t>(i)].duration;
  distance_ = distance;
  end_s_ = integrate(duration_).s;
  // The speed peaks where the acceleration crosses zero, at a phase boundary; the acceleration
  // peaks at one too.
  State x{0.0, v0_, a0_};
  peak_v_ = v0_;
  peak_a_ = std::abs(a0_);
  double t = 0.0;
  for (int i = 0; i < n_; ++i) {
    t += phases_[static_cast<std::size_t>(i)].duration;
    x = integrate(t);
    peak_v_ = std::max(peak_v_, x.v);
    peak_a_ = std::max(peak_a_, std::abs(x.a));
  }
}

std::optional<SCurve> SCurve::fromState(double distance, double v0, double a0,
                                        const MotionLimits& l, double end_speed) {
  checkLimits(l);
  if (!(distance >= 0.0) || !std::isfinite(distance))
    throw DesignError("S-curve: distance must be finite and >= 0");
  if (!std::isfinite(v0) || !std::isfinite(a0) || v0 < -1e-12 ||
      std::abs(a0) > l.acceleration * (1.0 + 1e-9))
    throw DesignError("S-curve: the initial speed must be >= 0 and |a0| <= a_max");
  if (!(end_speed >= 0.0) || !std::isfinite(end_speed))
    throw DesignError("S-curve: the end speed must be finite and >= 0");
  v0 = std::max(0.0, v0);  // rounding at the end of a stop
  a0 = std::clamp(a0, -l.acceleration, l.acceleration);
  // Through `cruise_speed` to `v_end` (without `stop`: only the change to cruise_speed).
  const auto plan = [&](double cruise_speed, double v_end, bool stop) {
    SCurve c;
    c.v0_ = v0;
    c.a0_ = a0;
    c.j_ = l.jerk;
    c.addSpeedChange(v0, a0, cruise_speed, l.acceleration);
    const int change_phases = c.n_;
    if (stop) c.addSpeedChange(cruise_speed, 0.0, v_end, l.acceleration);
    c.finish(distance);
    c.end_v_ = stop ? v_end : cruise_speed;
    return std::make_pair(c, change_phases);
  };
  const auto fits = [&](double cruise, double v_end) {
    return plan(cruise, v_end, true).first.end_s_ <= distance;
  };
  // Bisection for the largest value in [lo, hi] that still fits (the distance grows with it).
  const auto largest = [](double lo, double hi, const auto& fits_at) {
    for (int i = 0; i < 200 && hi - lo > 0.0; ++i) {
      const double mid = 0.5 * (lo + hi);
      if (mid <= lo || mid >= hi) break;
      (fits_at(mid) ? lo : hi) = mid;
    }
    return lo;
  };
  if (l.velocity == 0.0) {  // feed hold
    SCurve hold = plan(0.0, 0.0, false).first;
    if (hold.end_s_ > distance) return std::nullopt;
    hold.reaches_end_ = false;
    return hold;
  }
  double v_end = std::min(end_speed, l.velocity);
  // Speeding up to the end speed: as far as the distance allows (a lower end speed is always safe
  // for what follows).
  if (v_end > v0 && !fits(v_end, v_end)) {
    if (!fits(v0, v0)) return std::nullopt;
    v_end = largest(v0, v_end, [&](double v) { return fits(v, v); });
  }
  double speed = l.velocity;
  if (!fits(speed, v_end)) {
    if (!fits(v_end, v_end)) return std::nullopt;  // already in the final change: keep that one
    // Too short for the target: the largest cruise speed whose changes fit.
    speed = largest(v_end, speed, [&](double v) { return fits(v, v_end); });
  }
  auto [c, change_phases] = plan(speed, v_end, true);
  // Cruise over what is left, so that the phases end on the distance itself. A cruise speed that
  // is nearly zero leaves only rounding to cover: the end snap takes it.
  if (speed > 1e-9 * std::max(l.velocity, v0)) {
    const double cruise = (distance - c.end_s_) / speed;
    if (cruise > 0.0) {
      for (int i = c.n_; i > change_phases; --i)
        c.phases_[static_cast<std::size_t>(i)] = c.phases_[static_cast<std::size_t>(i - 1)];
      c.phases_[static_cast<std::size_t>(change_phases)] = Phase{cruise, 0.0};
      ++c.n_;
    }
  }
  c.finish(distance);
  c.end_s_ = distance;
  c.end_v_ = v_end;
  return c;
}

SCurve::SCurve(double distance, const MotionLimits& limits) {
  if (!(limits.velocity > 0.0) || !std::isfinite(limits.velocity))
    throw DesignError("S-curve: velocity, acceleration and jerk limits must be finite and > 0");
  *this = *fromState(distance, 0.0, 0.0, limits);
}

SCurve::State SCurve::at(double t) const {
  if (t >= duration_) return {end_s_, end_v_, 0.0};
  State x = integrate(t);
  x.s = std::min(x.s, end_s_);
  return x;
}

double SCurve::position(double t) const {
  return at(t).s;
}
double SCurve::velocity(double t) const {
  return at(t).v;
}
double SCurve::acceleration(double t) const {
  return at(t).a;
}

}  // namespace pmfbc_motion
