// The digital disturbance observer of Fig. 7 / eq. (9) for one axis:
//   e(k) = u(k) - d^(k),   d^ = Q·(D_n·v - N_n·e)
// with v the measured velocity and u, e the velocity commands, all as position increments per
// sample [m]. N_n starts with z^-1, so N_n·e uses e(k-1) and earlier: no algebraic loop. A part of
// u that cancels a modelled disturbance (`known`: the friction feedforward) is left out of N_n·e,
// so that d^ estimates what the model misses, not the whole friction again. Disabled,
// the block passes u through (e = u) but keeps its signal histories, so it can be enabled at any
// cycle. Realtime: step() and adoptBumpless() are noexcept and never allocate.
#pragma once

#include <array>

#include "pmfbc_motion/control/history.hpp"
#include "pmfbc_motion/control/iir_filter.hpp"
#include "pmfbc_motion/design/ddob_designer.hpp"

namespace pmfbc_motion {

class DdobBlock {
 public:
  static constexpr std::size_t kMaxNominalOrder = 31;

  DdobBlock() = default;  // disabled: e = u
  // Enabled with Q and the nominal velocity loop N_n / D_n. Throws DesignError for a nominal model
  // without delay or of order > kMaxNominalOrder.
  DdobBlock(const TransferFunction& q, const TransferFunction& nominal);
  explicit DdobBlock(const DdobDesign& design) : DdobBlock(design.q, design.nominal) {}

  // Realtime. u: the feedback block's output, v: the measured velocity, both per sample [m].
  double step(double u, double v, double known = 0.0) noexcept {
    v_history_.push(v);
    double w = 0.0;
    for (std::size_t i = 0; i < dn_size_; ++i) w += dn_[i] * v_history_[i];
    for (std::size_t i = 1; i < nn_size_; ++i) w -= nn_[i] * e_history_[i - 1];
    estimate_ = enabled_ ? q_.step(w) : 0.0;
    const double e = u - estimate_;
    e_history_.push(e - known);
    known_ = known;
    return e;
  }
  double estimate() const noexcept { return estimate_; }  // d^(k) [m per sample]
  bool enabled() const noexcept { return enabled_; }
  void reset() noexcept;

  // Takes over from the block in force (see Crossfade): the signal histories, and Q's state from
  // them (from rest when the old block was disabled: the estimate then starts at zero).
  void initializeFrom(const DdobBlock& old) noexcept;
  // The command actually applied this cycle (a blend while switching designs): N_n·e must see it.
  void applied(double e) noexcept { e_history_.overwriteNewest(e - known_); }

 private:
  bool enabled_ = false;
  IirFilter q_;
  std::array<double, kMaxNominalOrder + 1> dn_{};
  std::array<double, kMaxNominalOrder + 1> nn_{};
  std::size_t dn_size_ = 0;
  std::size_t nn_size_ = 0;
  History<kMaxNominalOrder + 1> v_history_;
  History<kMaxNominalOrder + 1> e_history_;
  double estimate_ = 0.0;
  double known_ = 0.0;  // of the last step
};

}  // namespace pmfbc_motion
