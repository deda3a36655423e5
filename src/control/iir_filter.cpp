#include "pmfbc_motion/control/iir_filter.hpp"

#include <algorithm>

#include "pmfbc_motion/design/design_error.hpp"

namespace pmfbc_motion {

IirFilter::IirFilter() : b_{1.0}, a_{1.0} {}

IirFilter::IirFilter(const TransferFunction& tf) : IirFilter(tf.num(), tf.den()) {}

IirFilter::IirFilter(const Polynomial& num, const Polynomial& den) {
  if (num.empty() || den.empty() || !num.allFinite() || !den.allFinite() || den[0] == 0.0)
    throw DesignError("IIR filter: empty or non-finite coefficients, or den[0] == 0");
  const std::size_t n = std::max(num.trimmed().degree(), den.trimmed().degree());
  b_.assign(n + 1, 0.0);
  a_.assign(n + 1, 0.0);
  for (std::size_t i = 0; i <= n; ++i) {
    b_[i] = num[i] / den[0];
    a_[i] = den[i] / den[0];
  }
  s_.assign(n, 0.0);
}

void IirFilter::reserveOrder(std::size_t order) {
  if (order < s_.size()) return;
  b_.resize(order + 1, 0.0);
  a_.resize(order + 1, 0.0);
  s_.resize(order, 0.0);
}

void IirFilter::reset() noexcept {
  std::fill(s_.begin(), s_.end(), 0.0);
  last_x_ = 0.0;
  last_y_ = 0.0;
}

void IirFilter::initialize(double x, double y) noexcept {
  const std::size_t n = s_.size();
  double acc = 0.0;
  for (std::size_t i = n; i > 0; --i) {
    acc += b_[i] * x - a_[i] * y;
    s_[i - 1] = acc;
  }
  if (n > 0) s_[0] = y - b_[0] * x;
  last_x_ = x;
  last_y_ = y;
}

bool IirFilter::adoptBumpless(IirFilter& next) noexcept {
  if (next.s_.size() != s_.size()) return false;
  b_.swap(next.b_);
  a_.swap(next.a_);
  s_.swap(next.s_);
  initialize(last_x_, last_y_);
  return true;
}

}  // namespace pmfbc_motion
