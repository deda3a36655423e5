// Per-cycle IIR filter in transposed direct form II, the runtime form of every transfer function
// the designer produces (K_pi, Q, the ZPETC causal part A/B^a).
//
// Non-realtime: the constructor (allocates, validates, throws DesignError). Realtime: step(),
// initialize(), initializeFrom() and reset() are noexcept and never allocate. The filter keeps its
// last kMaxOrder inputs and outputs, so a new design can take over from the one in force with the
// state it would have had on the same signals (initializeFrom): for an FIR (K_pi, A/B^a when B^a is
// a constant) that is exactly the new filter's response.
#pragma once

#include <vector>

#include "pmfbc_motion/control/history.hpp"
#include "pmfbc_motion/design/transfer_function.hpp"

namespace pmfbc_motion {

class IirFilter {
 public:
  static constexpr std::size_t kMaxOrder = 31;

  IirFilter();  // the identity filter y = x
  // Throws DesignError for empty or non-finite coefficients, den[0] == 0 or an order > kMaxOrder.
  explicit IirFilter(const TransferFunction& tf);
  IirFilter(const Polynomial& num, const Polynomial& den);

  // Realtime.
  double step(double x) noexcept {
    const std::size_t n = s_.size();
    const double y = b_[0] * x + (n > 0 ? s_[0] : 0.0);
    for (std::size_t i = 0; i + 1 < n; ++i) s_[i] = b_[i + 1] * x - a_[i + 1] * y + s_[i + 1];
    if (n > 0) s_[n - 1] = b_[n] * x - a_[n] * y;
    x_.push(x);
    y_.push(y);
    return y;
  }
  // Zero state and history.
  void reset() noexcept;
  // As if the input had been x and the output y for ever, except that the next output for input x
  // is exactly y (continuity where the DC gain is not y / x).
  void initialize(double x, double y) noexcept;
  // Takes over from `old`: its input and output history become this filter's, and the state is the
  // one this filter's difference equation gives on that history.
  void initializeFrom(const IirFilter& old) noexcept;

  std::size_t order() const { return s_.size(); }
  double lastInput() const { return x_[0]; }
  double lastOutput() const { return y_[0]; }

 private:
  std::vector<double> b_;  // size order + 1, normalised by a0
  std::vector<double> a_;  // size order + 1, a_[0] = 1
  std::vector<double> s_;  // size order
  History<kMaxOrder + 1> x_;
  History<kMaxOrder + 1> y_;
};

}  // namespace pmfbc_motion
