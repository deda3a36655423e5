#include "pmfbc_motion/control/zpetc_block.hpp"

#include <sstream>

#include "pmfbc_motion/design/design_error.hpp"

namespace pmfbc_motion {

ZpetcBlock::ZpetcBlock(std::size_t max_preview) : max_preview_(max_preview) {
  if (max_preview_ >= kCapacity) throw DesignError("ZPETC block: max_preview too large");
}

ZpetcBlock::ZpetcBlock(std::size_t max_preview, std::size_t preview, const Polynomial& fir_poly,
                       const TransferFunction& causal)
    : ZpetcBlock(max_preview) {
  if (preview > max_preview_) {
    std::ostringstream msg;
    msg << "ZPETC block: the design needs a preview of " << preview
        << " samples, the trajectory generator runs " << max_preview_ << " ahead (max_preview)";
    throw DesignError(msg.str());
  }
  const std::vector<double>& fir = fir_poly.coefficients();
  if (fir.empty() || !fir_poly.allFinite() || max_preview_ - preview + fir.size() > kCapacity)
    throw DesignError("ZPETC block: the preview FIR is empty or too long");
  enabled_ = true;
  preview_ = preview;
  fir_size_ = fir.size();
  for (std::size_t i = 0; i < fir_size_; ++i) fir_[i] = fir[i];
  causal_ = IirFilter(causal);
}

void ZpetcBlock::prime(double reference) noexcept {
  history_.fill(reference);
  output_ = reference;
  if (enabled_) causal_.initialize(firOutput(), reference);
}

void ZpetcBlock::initializeFrom(const ZpetcBlock& old) noexcept {
  history_ = old.history_;
  output_ = old.output_;
  if (!enabled_) return;
  if (old.enabled_) {
    causal_.initializeFrom(old.causal_);
  } else {
    causal_.initialize(firOutput(), old.output_);  // from pass-through: start where the output is
  }
}

}  // namespace pmfbc_motion
