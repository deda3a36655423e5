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
}

void DdobBlock::initializeFrom(const DdobBlock& old) noexcept {
  v_history_ = old.v_history_;
  e_history_ = old.e_history_;
  if (enabled_ && old.enabled_) {
    q_.initializeFrom(old.q_);
  } else {
    q_.reset();
  }
  estimate_ = old.estimate_;
}

}  // namespace pmfbc_motion
