// The position feedback block u = K(z^-1)·(r_f - a) (Fig. 1): PMFBC's K_pi for cases (iii)-(vi), a
// constant gain for the proportional baselines of cases (i)-(ii); for the pid_ff baseline
// (design/pid_ff.hpp) LinuxCNC's PID as K plus its feedforward F·r_f. Signals are per sample: r_f
// and a in m, u a position increment per sample [m] (DESIGN.md, Conventions). F starts (and, after
// reset(), starts again) as if r_f had rested at its first value for ever: no feedforward kick from
// a reference that did not move. With a friction feedforward (design/friction_ff.hpp) u also
// carries T·f((r_f(k) - r_f(k-1)) / T).
#pragma once

#include <optional>

#include "pmfbc_motion/control/iir_filter.hpp"
#include "pmfbc_motion/design/friction_ff.hpp"

namespace pmfbc_motion {

class FeedbackBlock {
 public:
  FeedbackBlock() = default;
  explicit FeedbackBlock(const TransferFunction& k) : k_(k) {}
  FeedbackBlock(const TransferFunction& k, const TransferFunction& f,
                const std::optional<FrictionFeedforward>& friction = std::nullopt)
      : k_(k), f_(f), f_dc_(f.dcGain()), friction_(friction), ts_(k.sampleTime()) {}
  static FeedbackBlock proportional(double gain, double sample_time) {
    return FeedbackBlock(TransferFunction({gain}, {1.0}, sample_time));
  }

  // Realtime.
  double step(double reference_filtered, double position) noexcept {
    error_ = reference_filtered - position;
    if (!f_started_) {
      f_.initialize(reference_filtered, f_dc_ * reference_filtered);
      last_reference_ = reference_filtered;
      f_started_ = true;
    }
    friction_part_ =
        friction_ ? ts_ * frictionForce(*friction_, (reference_filtered - last_reference_) / ts_)
                  : 0.0;
    last_reference_ = reference_filtered;
    return k_.step(error_) + f_.step(reference_filtered) + friction_part_;
  }
  double error() const noexcept { return error_; }
  // The friction feedforward in the last output [m per sample] (the DDOB leaves it out of its
  // estimate).
  double frictionPart() const noexcept { return friction_part_; }
  void reset() noexcept {
    k_.reset();
    f_.reset();
    f_started_ = false;
    error_ = 0.0;
  }
  // Takes over from the block in force (see Crossfade): K's state from the error history.
  void initializeFrom(const FeedbackBlock& old) noexcept {
    k_.initializeFrom(old.k_);
    f_.initializeFrom(old.f_);
    f_started_ = old.f_started_;
    last_reference_ = old.last_reference_;
    error_ = old.error_;
  }
  void applied(double /*output*/) noexcept {}

 private:
  IirFilter k_;
  IirFilter f_{Polynomial({0.0}), Polynomial({1.0})};
  double f_dc_ = 0.0;
  bool f_started_ = false;
  std::optional<FrictionFeedforward> friction_;
  double ts_ = 1.0;
  double last_reference_ = 0.0;
  double friction_part_ = 0.0;
  double error_ = 0.0;
};

}  // namespace pmfbc_motion
