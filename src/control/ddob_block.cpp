#include "pmfbc_motion/control/ddob_block.hpp"

#include <algorithm>
#include <sstream>

#include "pmfbc_motion/design/design_error.hpp"

namespace pmfbc_motion {

DdobBlock::DdobBlock(const TransferFunction& q, const TransferFunction& nominal_loop)
    : enabled_(true), q_(q) {
  const TransferFunction nominal = nominal_loop.normalized();
  const Polynomial nn = nominal.num().trimmed();
  const Polynomial dn = nominal.den().trimmed();
  if (nn[0] != 0.0) throw DesignError("DDOB block: the nominal numerator must start with z^-1");
  if (nn.size() > kMaxNominalOrder + 1 || dn.size() > kMaxNominalOrder + 1) {
    std::ostringstream msg;
    msg << "DDOB block: nominal model order above " << kMaxNominalOrder;
    throw DesignError(msg.str());
  }
  nn_size_ = nn.size();
  dn_size_ = dn.size();
  for (std::size_t i = 0; i < nn_size_; ++i) nn_[i] = nn[i];
  for (std::size_t i = 0; i < dn_size_; ++i) dn_[i] = dn[i];
}

void DdobBlock::reset() noexcept {
  q_.reset();
  v_history_.fill(0.0);
  e_history_.fill(0.0);
  estimate_ = 0.0;
  residual_ = 0.0;
}

void DdobBlock::prepareSwap(DdobBlock& next) {
  q_.reserveOrder(next.q_.order());
  next.q_.reserveOrder(q_.order());
}

bool DdobBlock::adoptBumpless(DdobBlock& next) noexcept {
  const bool was_enabled = enabled_;
  if (!q_.adoptBumpless(next.q_)) return false;
  std::swap(enabled_, next.enabled_);
  dn_.swap(next.dn_);
  nn_.swap(next.nn_);
  std::swap(dn_size_, next.dn_size_);
  std::swap(nn_size_, next.nn_size_);
  if (!was_enabled) q_.reset();  // a disabled block's Q has no history: start from rest
  return true;
}

}  // namespace pmfbc_motion
