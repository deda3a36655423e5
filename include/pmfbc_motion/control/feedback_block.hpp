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
  // Bumpless switch to `next`'s controller; see IirFilter::adoptBumpless. Non-realtime callers
  // should call prepareSwap(next) first so the orders agree.
  bool adoptBumpless(FeedbackBlock& next) noexcept { return k_.adoptBumpless(next.k_); }
  void prepareSwap(FeedbackBlock& next) {
    k_.reserveOrder(next.k_.order());
    next.k_.reserveOrder(k_.order());
  }

 private:
  IirFilter k_;
  double error_ = 0.0;
};

}  // namespace pmfbc_motion
