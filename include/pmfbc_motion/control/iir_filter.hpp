// Per-cycle IIR filter in transposed direct form II, the runtime form of every transfer function
// the designer produces (K_pi, Q, the ZPETC causal part A/B^a).
//
// Non-realtime: the constructor (allocates, validates, throws DesignError). Realtime: step(),
// adoptBumpless(), reset() are noexcept and never allocate. A new design is built off-cycle as a
// new IirFilter and adopted at the switch cycle by moving its coefficients in, with the state
// re-initialised so that the output continues where it was (bumpless transfer).
#pragma once

#include <vector>

#include "pmfbc_motion/design/transfer_function.hpp"

namespace pmfbc_motion {

class IirFilter {
 public:
  IirFilter();  // the identity filter y = x
  explicit IirFilter(const TransferFunction& tf);
  IirFilter(const Polynomial& num, const Polynomial& den);

  // Realtime.
  double step(double x) noexcept {
    const std::size_t n = s_.size();
    const double y = b_[0] * x + (n > 0 ? s_[0] : 0.0);
    for (std::size_t i = 0; i + 1 < n; ++i) s_[i] = b_[i + 1] * x - a_[i + 1] * y + s_[i + 1];
    if (n > 0) s_[n - 1] = b_[n] * x - a_[n] * y;
    last_x_ = x;
    last_y_ = y;
    return y;
  }
  // Zero state; output 0 for zero input.
  void reset() noexcept;
  // The state of a filter that has seen the input x and produced the output y for ever, except that
  // the next output for input x is exactly y (continuity where the DC gains disagree).
  void initialize(double x, double y) noexcept;
  // Takes `next`'s coefficients (next gets this filter's) and re-initialises from the last input
  // and output, so the output is continuous at the swap. Both filters must have the same order, or
  // `next` must have been built with reserve() >= this order; otherwise returns false and changes
  // nothing.
  bool adoptBumpless(IirFilter& next) noexcept;

  // Non-realtime: pads the coefficient vectors to `order` so filters of different orders can be
  // swapped without allocation.
  void reserveOrder(std::size_t order);
  std::size_t order() const { return s_.size(); }
  double lastInput() const { return last_x_; }
  double lastOutput() const { return last_y_; }

 private:
  std::vector<double> b_;  // size order + 1, normalised by a0
  std::vector<double> a_;  // size order + 1, a_[0] = 1
  std::vector<double> s_;  // size order
  double last_x_ = 0.0;
  double last_y_ = 0.0;
};

}  // namespace pmfbc_motion
