// Jerk-limited (S-curve) motion along a path of a given distance: piecewise-constant jerk
// (+-j_max), acceleration within +-a_max, speed up to a target (the feed). From rest it is the
// classic seven phases, rest to rest; from a moving state (v0, a0) it first changes the speed to
// the target (the feed override does this), cruises, and stops exactly at the end, or reaches a
// given end speed there (a joint the look-ahead runs through). When the
// distance is too short for the target (or for a_max), the cruise speed (and the peak acceleration)
// is lowered so that every limit still holds. A target of 0 is a feed hold: the motion stops as
// soon as the limits allow, before the end. Units are SI (m, m/s, m/s^2, m/s^3) along the path.
#pragma once

#include <array>
#include <optional>

namespace pmfbc_motion {

struct MotionLimits {
  double velocity = 5.0 / 60.0;  // [m/s], the feed
  double acceleration = 1.0;     // [m/s^2]
  double jerk = 20.0;            // [m/s^3]
};

class SCurve {
 public:
  // Rest to rest. Throws DesignError for a distance < 0 or limits that are not finite and > 0.
  SCurve(double distance, const MotionLimits& limits);

  // From speed v0 >= 0 and acceleration a0 (|a0| <= limits.acceleration) with `distance` to go, at
  // the target speed limits.velocity (>= 0; 0 = feed hold), ending at `end_speed` (at most the
  // target; lowered to what the distance allows when it is a speed-up). Empty when slowing to the
  // end speed within `distance` is no longer possible (the motion is already in its final ramp:
  // keep that one). A feed hold ignores the end speed. Throws DesignError for invalid arguments.
  static std::optional<SCurve> fromState(double distance, double v0, double a0,
                                         const MotionLimits& limits, double end_speed = 0.0);

  double duration() const { return duration_; }
  double distance() const { return distance_; }
  double endSpeed() const { return end_v_; }  // at duration(), with zero acceleration
  // False for a feed hold that stops before the end.
  bool reachesEnd() const { return reaches_end_; }
  double peakVelocity() const { return peak_v_; }
  double peakAcceleration() const { return peak_a_; }
  // At time t from the start (clamped to [0, duration()]); exactly distance() at the end.
  double position(double t) const;
  double velocity(double t) const;
  double acceleration(double t) const;

  struct State {
    double s, v, a;
  };
  State at(double t) const;

 private:
  struct Phase {
    double duration, jerk;
  };
  static constexpr int kMaxPhases = 8;  // speed change (3), cruise, stop (3)

  SCurve() = default;
  void add(double duration, double jerk);
  void addSpeedChange(double v0, double a0, double v1, double a_max);
  State integrate(double t) const;  // without the end snap
  void finish(double distance);

  double v0_ = 0.0;
  double a0_ = 0.0;
  double j_ = 0.0;
  std::array<Phase, kMaxPhases> phases_{};
  int n_ = 0;
  double duration_ = 0.0;
  double distance_ = 0.0;
  double end_s_ = 0.0;  // where the phases end: distance_ or, for a feed hold, before it
  double end_v_ = 0.0;
  bool reaches_end_ = true;
  double peak_v_ = 0.0;
  double peak_a_ = 0.0;
};

}  // namespace pmfbc_motion
