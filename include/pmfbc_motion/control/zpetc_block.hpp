// ZPETC feedforward for one axis (eq. 13-14), on a preview buffer. The trajectory generator runs a
// fixed `max_preview` samples ahead: at cycle k this block receives r(k + max_preview) and returns
//   r_f(k) = C(z^-1) · sum_j fir[j] · r(k + P - j),   C = causal_num / causal_den,
// with the design's preview P <= max_preview. Disabled, it returns r(k), the reference delayed by
// max_preview, so switching ZPETC on or off never shifts the timing. Realtime: step(),
// adoptBumpless() and prime() are noexcept and never allocate.
#pragma once

#include <array>

#include "pmfbc_motion/control/history.hpp"
#include "pmfbc_motion/control/iir_filter.hpp"
#include "pmfbc_motion/design/zpetc_designer.hpp"

namespace pmfbc_motion {

class ZpetcBlock {
 public:
  static constexpr std::size_t kCapacity = 128;  // max_preview - P + fir length must fit

  // Disabled (pass-through). Throws DesignError for max_preview >= kCapacity.
  explicit ZpetcBlock(std::size_t max_preview);
  // Enabled with F(z) = z^preview · fir(z^-1) · causal(z^-1). Throws DesignError when preview
  // exceeds max_preview or the FIR is empty or too long.
  ZpetcBlock(std::size_t max_preview, std::size_t preview, const Polynomial& fir,
             const TransferFunction& causal);
  ZpetcBlock(std::size_t max_preview, const ZpetcDesign& design)
      : ZpetcBlock(max_preview, design.preview, design.fir, design.causal) {}

  // Realtime. `reference_ahead` is r(k + max_preview) [m]; returns r_f(k) [m].
  double step(double reference_ahead) noexcept {
    history_.push(reference_ahead);
    if (!enabled_) return output_ = history_[max_preview_];
    return output_ = causal_.step(firOutput());
  }
  // The machine at rest at `reference` for ever: fills the buffer and the filter state.
  void prime(double reference) noexcept;
  double output() const noexcept { return output_; }
  double delayedReference() const noexcept { return history_[max_preview_]; }  // r(k)
  bool enabled() const noexcept { return enabled_; }
  std::size_t maxPreview() const noexcept { return max_preview_; }
  std::size_t preview() const noexcept { return preview_; }

  // Takes over from the block in force (see Crossfade): the reference buffer, and the causal part's
  // state from its history. Both must have the same max_preview (checked where designs are made).
  void initializeFrom(const ZpetcBlock& old) noexcept;
  void applied(double /*output*/) noexcept {}

 private:
  // The FIR on the history as it stands.
  double firOutput() const noexcept {
    double x = 0.0;
    const std::size_t offset = max_preview_ - preview_;
    for (std::size_t i = 0; i < fir_size_; ++i) x += fir_[i] * history_[offset + i];
    return x;
  }

  std::size_t max_preview_;
  bool enabled_ = false;
  std::size_t preview_ = 0;
  std::array<double, kCapacity> fir_{};
  std::size_t fir_size_ = 0;
  IirFilter causal_;
  History<kCapacity> history_;
  double output_ = 0.0;
};

}  // namespace pmfbc_motion
