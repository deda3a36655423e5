// The position feedback block u = K(z^-1)·(r_f - a) (Fig. 1): PMFBC's K_pi for cases (iii)-(vi), a
// constant gain for the proportional baselines of cases (i)-(ii); for the pid_ff baseline
// (design/pid_ff.hpp) LinuxCNC's PID as K plus its feedforward F·r_f. Signals are per sample: r_f
// and a in m, u a position increment per sample [m] (DESIGN.md, Conventions). F starts (and, after
// reset(), starts again) as if r_f had rested at its first value for ever: no feedforward kick from
// a reference that did not move.
#pragma once

#include "pmfbc_motion/control/iir_filter.hpp"

namespace pmfbc_motion {

class FeedbackBlock {
 public:
  FeedbackBlock() = default;
  explicit FeedbackBlock(const TransferFunction& k) : k_(k) {}
  FeedbackBlock(const TransferFunction& k, const TransferFunction& f)
      : k_(k), f_(f), f_dc_(f.dcGain()) {}
  static FeedbackBlock proportional(double gain, double sample_time) {
    return FeedbackBlock(TransferFunction({gain}, {1.0}, sample_time));
  }

  // Realtime.
  double step(double reference_filtered, double position) noexcept {
    error_ = reference_filtered - position;
    if (!f_started_) {
      f_.initialize(reference_filtered, f_dc_ * reference_filtered);
      f_started_ = true;
    }
    return k_.step(error_) + f_.step(reference_filtered);
  }
  double error() const noexcept { return error_; }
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
    error_ = old.error_;
  }
  void applied(double /*output*/) noexcept {}

 private:
  IirFilter k_;
  IirFilter f_{Polynomial({0.0}), Polynomial({1.0})};
  double f_dc_ = 0.0;
  bool f_started_ = false;
  double error_ = 0.0;
};

}  // namespace pmfbc_motion
