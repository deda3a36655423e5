// The position feedback block u = K(z^-1)·(r_f - a) (Fig. 1): PMFBC's K_pi for cases (iii)-(vi), a
// constant gain for the proportional baselines of cases (i)-(ii). Signals are per sample: r_f and a
// in m, u a position increment per sample [m] (DESIGN.md, Conventions).
#pragma once

#include "pmfbc_motion/control/iir_filter.hpp"

namespace pmfbc_motion {

class FeedbackBlock {
 public:
  FeedbackBlock() = default;
  explicit FeedbackBlock(const TransferFunction& k) : k_(k) {}
  static FeedbackBlock proportional(double gain, double sample_time) {
    return FeedbackBlock(TransferFunction({gain}, {1.0}, sample_time));
  }

  // Realtime.
  double step(double reference_filtered, double position) noexcept {
    error_ = reference_filtered - position;
    return k_.step(error_);
  }
  double error() const noexcept { return error_; }
  void reset() noexcept {
    k_.reset();
    error_ = 0.0;
  }
  // Takes over from the block in force (see Crossfade): K's state from the error history.
  void initializeFrom(const FeedbackBlock& old) noexcept {
    k_.initializeFrom(old.k_);
    error_ = old.error_;
  }
  void applied(double /*output*/) noexcept {}

 private:
  IirFilter k_;
  double error_ = 0.0;
};

}  // namespace pmfbc_motion
