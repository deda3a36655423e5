#include "pmfbc_motion/design/butterworth.hpp"

#include <cmath>
#include <sstream>

#include "pmfbc_motion/design/design_error.hpp"

namespace pmfbc_motion {

TransferFunction butterworthLowPass(int order, double cutoff, double sample_time) {
  if (order < 1) {
    std::ostringstream msg;
    msg << "Butterworth low-pass: order must be >= 1, got " << order;
    throw DesignError(msg.str());
  }
  if (!(sample_time > 0.0)) throw DesignError("Butterworth low-pass: sample_time must be > 0");
  const double nyquist = M_PI / sample_time;
  if (!(cutoff > 0.0) || !(cutoff < nyquist)) {
    std::ostringstream msg;
    msg << "Butterworth low-pass: cutoff " << cutoff << " rad/s must be in (0, " << nyquist
        << ") (Nyquist for T = " << sample_time << " s)";
    throw DesignError(msg.str());
  }
  const double warped = 2.0 / sample_time * std::tan(cutoff * sample_time / 2.0);
  std::vector<Complex> poles;
  for (int k = 1; k <= order; ++k) {
    const Complex s = std::polar(warped, M_PI * (2.0 * k + order - 1.0) / (2.0 * order));
    const Complex z = (1.0 + s * sample_time / 2.0) / (1.0 - s * sample_time / 2.0);
    poles.push_back(z);
  }
  // Unit DC gain in the coefficients themselves: num(1) = den(1) to rounding, however close the
  // poles crowd at z = 1 (the product of (1 - z_k) would differ from den(1) by the expansion's
  // rounding, 7e-7 for order 8 at w_c T = 0.1).
  const Polynomial den = Polynomial::fromRoots(poles);
  Polynomial num({den.sum() / std::pow(2.0, order)});
  for (int k = 0; k < order; ++k) num *= Polynomial({1.0, 1.0});
  return TransferFunction(num, den, sample_time);
}

}  // namespace pmfbc_motion
