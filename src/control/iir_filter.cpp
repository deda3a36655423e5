#include "pmfbc_motion/control/iir_filter.hpp"

#include <algorithm>
#include <sstream>

#include "pmfbc_motion/design/design_error.hpp"

namespace pmfbc_motion {

IirFilter::IirFilter() : b_{1.0}, a_{1.0} {}

IirFilter::IirFilter(const TransferFunction& tf) : IirFilter(tf.num(), tf.den()) {}

IirFilter::IirFilter(const Polynomial& num, const Polynomial& den) {
  if (num.empty() || den.empty() || !num.allFinite() || !den.allFinite() || den[0] == 0.0)
    throw DesignError("IIR filter: empty or non-finite coefficients, or den[0] == 0");
  const std::size_t n = std::max(num.trimmed().degree(), den.trimmed().degree());
  if (n > kMaxOrder) {
    std::ostringstream msg;
    msg << "IIR filter: order " << n << " above " << kMaxOrder;
    throw DesignError(msg.str());
  }
  b_.assign(n + 1, 0.0);
  a_.assign(n + 1, 0.0);
  for (std::size_t i = 0; i <= n; ++i) {
    b_[i] = num[i] / den[0];
    a_[i] = den[i] / den[0];
  }
  s_.assign(n, 0.0);
}

void IirFilter::reset() noexcept {
  std::fill(s_.begin(), s_.end(), 0.0);
  x_.fill(0.0);
  y_.fill(0.0);
}

void IirFilter::initialize(double x, double y) noexcept {
  const std::size_t n = s_.size();
  double acc = 0.0;
  for (std::size_t i = n; i > 0; --i) {
    acc += b_[i] * x - a_[i] * y;
    s_[i - 1] = acc;
  }
  if (n > 0) s_[0] = y - b_[0] * x;
  x_.fill(x);
  y_.fill(y);
}

void IirFilter::initializeFrom(const IirFilter& old) noexcept {
  x_ = old.x_;
  y_ = old.y_;
  // s_i(k) = sum_{j=i+1}^{n} b_j x(k+i-j) - a_j y(k+i-j), with x(k-m) = x_[m-1].
  const std::size_t n = s_.size();
  for (std::size_t i = 0; i < n; ++i) {
    double acc = 0.0;
    for (std::size_t j = i + 1; j <= n; ++j) acc += b_[j] * x_[j - i - 1] - a_[j] * y_[j - i - 1];
    s_[i] = acc;
  }
}

}  // namespace pmfbc_motion
