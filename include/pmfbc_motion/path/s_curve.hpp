// Jerk-limited (S-curve) motion of a given distance from rest to rest: seven phases, jerk +-j_max,
// acceleration up to a_max, speed up to v_max (the feed). When the distance is too short to reach
// the feed (or a_max), the peak speed (and acceleration) is lowered so that every limit still
// holds. Units are SI (m, m/s, m/s^2, m/s^3) along the path.
#pragma once

namespace pmfbc_motion {

struct MotionLimits {
  double velocity = 5.0 / 60.0;  // [m/s], the feed
  double acceleration = 1.0;     // [m/s^2]
  double jerk = 20.0;            // [m/s^3]
};

class SCurve {
 public:
  // Throws DesignError for a distance < 0 or limits that are not finite and > 0.
  SCurve(double distance, const MotionLimits& limits);

  double duration() const { return 4.0 * tj_ + 2.0 * ta_ + tv_; }
  double distance() const { return distance_; }
  double peakVelocity() const { return v_; }
  double peakAcceleration() const { return a_; }
  // At time t from the start (clamped to [0, duration()]).
  double position(double t) const;
  double velocity(double t) const;
  double acceleration(double t) const;

 private:
  struct State {
    double s, v, a;
  };
  State at(double t) const;

  double distance_;
  double j_;
  double a_ = 0.0;   // peak acceleration
  double v_ = 0.0;   // peak velocity
  double tj_ = 0.0;  // each jerk phase
  double ta_ = 0.0;  // constant-acceleration phase
  double tv_ = 0.0;  // cruise phase
};

}  // namespace pmfbc_motion
