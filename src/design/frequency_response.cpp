#include "pmfbc_motion/design/frequency_response.hpp"

#include <cmath>

#include "pmfbc_motion/design/design_error.hpp"

namespace pmfbc_motion {

std::vector<double> logSpace(double w_min, double w_max, std::size_t n) {
  if (n < 2 || !(w_min > 0.0) || !(w_max > w_min)) throw DesignError("logSpace: bad range");
  std::vector<double> w(n);
  const double a = std::log10(w_min);
  const double b = std::log10(w_max);
  for (std::size_t i = 0; i < n; ++i)
    w[i] = std::pow(10.0, a + (b - a) * static_cast<double>(i) / static_cast<double>(n - 1));
  return w;
}

double unityGainBand(const FrequencyResponse& h, double tolerance_db, double w_max, double step) {
  double last = 0.0;
  for (double w = 0.0; w <= w_max; w += step) {
    if (std::abs(20.0 * std::log10(std::abs(h(w)))) > tolerance_db) return last;
    last = w;
  }
  return last;
}

double maxRelativeDifference(const FrequencyResponse& a, const FrequencyResponse& b,
                             const std::vector<double>& frequencies) {
  double worst = 0.0;
  for (double w : frequencies) worst = std::max(worst, std::abs(a(w) - b(w)) / std::abs(b(w)));
  return worst;
}

}  // namespace pmfbc_motion
