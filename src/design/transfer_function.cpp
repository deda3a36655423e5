#include "pmfbc_motion/design/transfer_function.hpp"

#include <cmath>
#include <limits>
#include <sstream>

#include "pmfbc_motion/design/design_error.hpp"

namespace pmfbc_motion {

TransferFunction::TransferFunction(Polynomial num, Polynomial den, double sample_time)
    : num_(std::move(num)), den_(std::move(den)), sample_time_(sample_time) {
  if (num_.empty() || den_.empty()) throw DesignError("transfer function: empty num or den");
  if (!num_.allFinite() || !den_.allFinite())
    throw DesignError("transfer function: non-finite coefficient");
  if (den_[0] == 0.0)
    throw DesignError("transfer function: den[0] is 0 (the denominator must have a constant term)");
  if (!(sample_time_ > 0.0) || !std::isfinite(sample_time_)) {
    std::ostringstream msg;
    msg << "transfer function: sample_time must be > 0, got " << sample_time_;
    throw DesignError(msg.str());
  }
}

TransferFunction TransferFunction::normalized() const {
  const double s = 1.0 / den_[0];
  return TransferFunction(num_ * s, den_ * s, sample_time_);
}

Complex TransferFunction::at(double w) const {
  return num_.onUnitCircle(w, sample_time_) / den_.onUnitCircle(w, sample_time_);
}

double TransferFunction::dcGain() const {
  const double d = den_.sum();
  if (d == 0.0)
    return num_.sum() >= 0.0 ? std::numeric_limits<double>::infinity()
                             : -std::numeric_limits<double>::infinity();
  return num_.sum() / d;
}

double TransferFunction::maxPoleRadius() const {
  double r = 0.0;
  for (const Complex& p : poles()) r = std::max(r, std::abs(p));
  return r;
}

void TransferFunction::checkSameSampleTime(const TransferFunction& o) const {
  if (std::abs(o.sample_time_ - sample_time_) > 1e-12 * sample_time_)
    throw DesignError("transfer function: combining systems with different sample times");
}

TransferFunction TransferFunction::series(const TransferFunction& o) const {
  checkSameSampleTime(o);
  return TransferFunction(num_ * o.num_, den_ * o.den_, sample_time_);
}

TransferFunction TransferFunction::parallel(const TransferFunction& o) const {
  checkSameSampleTime(o);
  return TransferFunction(num_ * o.den_ + o.num_ * den_, den_ * o.den_, sample_time_);
}

TransferFunction TransferFunction::feedback() const {
  return TransferFunction(num_, den_ + num_, sample_time_);
}

std::vector<double> TransferFunction::simulate(const std::vector<double>& input) const {
  std::vector<double> y(input.size(), 0.0);
  for (std::size_t k = 0; k < input.size(); ++k) {
    double acc = 0.0;
    for (std::size_t i = 0; i < num_.size() && i <= k; ++i) acc += num_[i] * input[k - i];
    for (std::size_t i = 1; i < den_.size() && i <= k; ++i) acc -= den_[i] * y[k - i];
    y[k] = acc / den_[0];
  }
  return y;
}

double magnitudeDb(Complex h) {
  return 20.0 * std::log10(std::abs(h));
}

double phaseDeg(Complex h) {
  return std::arg(h) * 180.0 / M_PI;
}

}  // namespace pmfbc_motion
