// A linear simulated axis: the velocity loop V (strictly proper: V(z^-1) = z^-1 ...) followed by
// the integrator, P = V / (1 - z^-1) (DESIGN.md, Conventions). Commands and the measured velocity
// are position increments per sample [m]. The simulated DYNA 1007 axis adds friction, the encoder
// and disturbances around this; with those off it is exactly this. Realtime: apply() is noexcept.
#pragma once

#include "pmfbc_motion/control/iir_filter.hpp"

namespace pmfbc_motion {

class LinearAxis {
 public:
  // Throws DesignError for a velocity loop with a direct feedthrough (num[0] != 0).
  explicit LinearAxis(const TransferFunction& velocity_loop, double initial_position = 0.0);

  // Applies command e(k) and advances to cycle k + 1.
  void apply(double command) noexcept {
    increment_ = advance_.step(command);
    position_ += increment_;
  }
  // Stuck by static friction: the axis stays where it is and the velocity loop at rest.
  void hold() noexcept {
    advance_.reset();
    increment_ = 0.0;
  }
  double position() const noexcept { return position_; }            // a(k) [m]
  double velocityPerSample() const noexcept { return increment_; }  // a(k) - a(k-1) [m]

 private:
  IirFilter advance_;  // z·V: the increment of the next sample from this sample's command
  double position_;
  double increment_ = 0.0;
};

}  // namespace pmfbc_motion
