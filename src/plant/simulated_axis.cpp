#include "pmfbc_motion/plant/simulated_axis.hpp"

#include <cmath>

namespace pmfbc_motion {

SimulatedAxis::SimulatedAxis(const SimulatedAxisParams& params)
    : p_(params),
      axis_(params.velocity_loop, params.initial_position),
      ts_(params.velocity_loop.sampleTime()),
      rng_(params.seed) {
  measure();
  measured_increment_ = 0.0;
  stuck_ = p_.friction.enabled;
}

double SimulatedAxis::friction(double w, double u) const noexcept {
  const FrictionParams& f = p_.friction;
  const double fc = f.coulomb * ts_;
  const double fs = f.stiction * ts_;
  const double ws = f.stribeck * ts_;
  if (w == 0.0) return (u > 0.0 ? 1.0 : -1.0) * fs;  // breaking away
  const double s = w > 0.0 ? 1.0 : -1.0;
  return s * (fc + (fs - fc) * std::exp(-(w / ws) * (w / ws))) + f.viscous * w;
}

void SimulatedAxis::apply(double command) noexcept {
  double u = command;
  for (const LoadStep& l : p_.load_steps)
    if (cycle_ >= l.cycle) u += l.value * ts_;
  if (p_.drive_fault_at >= 0 && cycle_ >= static_cast<std::uint64_t>(p_.drive_fault_at))
    fault_ = true;
  if (fault_) u = 0.0;  // a faulted drive is disabled: no torque

  double u_eff = u;
  last_friction_ = 0.0;
  if (p_.friction.enabled) {
    const double fs = p_.friction.stiction * ts_;
    const double w = axis_.velocityPerSample();
    // At rest: nearly zero speed, or the speed changed sign since the last sample (it passed
    // through zero between samples, as at a quadrant change).
    const double threshold = 1e-2 * p_.friction.stribeck * ts_;
    const bool at_rest = std::abs(w) < threshold || w * last_w_ < 0.0;
    last_w_ = w;
    if (at_rest && std::abs(u) <= fs) {
      stuck_ = true;
    } else if (stuck_ && std::abs(u) > fs) {
      stuck_ = false;
    }
    if (stuck_) {
      u_eff = 0.0;
      axis_.hold();
    } else {
      last_friction_ = friction(std::abs(w) < threshold ? 0.0 : w, u);
      u_eff = u - last_friction_;
    }
  }
  if (!(p_.friction.enabled && stuck_)) axis_.apply(u_eff);
  ++cycle_;
  measure();
}

void SimulatedAxis::measure() noexcept {
  if (p_.freeze_encoder_at >= 0 && cycle_ >= static_cast<std::uint64_t>(p_.freeze_encoder_at))
    frozen_ = true;
  if (frozen_) {
    measured_increment_ = 0.0;
    return;
  }
  double x = axis_.position();
  if (p_.noise > 0.0) x += p_.noise * noise_(rng_);
  if (p_.encoder_resolution > 0.0)
    x = std::round(x / p_.encoder_resolution) * p_.encoder_resolution;
  measured_increment_ = x - measured_;
  measured_ = x;
}

}  // namespace pmfbc_motion
