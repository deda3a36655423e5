#include "pmfbc_motion/design/minimal_realization.hpp"

#include <algorithm>
#include <cmath>
#include <tuple>
#include <vector>

#include "pmfbc_motion/design/design_error.hpp"

namespace pmfbc_motion {
namespace {

constexpr double kRealTolerance = 1e-9;

bool isReal(Complex c) {
  return std::abs(c.imag()) <= kRealTolerance * std::max(1.0, std::abs(c));
}

// The index of the conjugate of roots[i] among the unused ones (i itself for a real root).
std::size_t conjugateOf(const std::vector<Complex>& roots, const std::vector<bool>& used,
                        std::size_t i) {
  if (isReal(roots[i])) return i;
  std::size_t best = roots.size();
  double d = INFINITY;
  for (std::size_t j = 0; j < roots.size(); ++j) {
    if (j == i || used[j]) continue;
    const double dj = std::abs(roots[j] - std::conj(roots[i]));
    if (dj < d) {
      d = dj;
      best = j;
    }
  }
  return best;
}

}  // namespace

MinimalRealization cancelNearPoleZeroPairs(const TransferFunction& tf, double tolerance) {
  if (!(tolerance >= 0.0)) throw DesignError("cancelNearPoleZeroPairs: tolerance must be >= 0");
  std::vector<Complex> zeros = tf.zeros();
  std::vector<Complex> poles = tf.poles();
  std::vector<std::tuple<double, std::size_t, std::size_t>> candidates;
  for (std::size_t i = 0; i < zeros.size(); ++i)
    for (std::size_t j = 0; j < poles.size(); ++j) {
      const double d = std::abs(zeros[i] - poles[j]);
      if (d < tolerance && isReal(zeros[i]) == isReal(poles[j]) &&
          (isReal(zeros[i]) || (zeros[i].imag() > 0) == (poles[j].imag() > 0)))
        candidates.emplace_back(d, i, j);
    }
  std::sort(candidates.begin(), candidates.end());
  std::vector<bool> zero_used(zeros.size(), false), pole_used(poles.size(), false);
  MinimalRealization r{tf, 0};
  for (const auto& [d, i, j] : candidates) {
    if (zero_used[i] || pole_used[j]) continue;
    const std::size_t ci = conjugateOf(zeros, zero_used, i);
    const std::size_t cj = conjugateOf(poles, pole_used, j);
    if (ci == zeros.size() || cj == poles.size()) continue;  // conjugate already cancelled
    zero_used[i] = zero_used[ci] = true;
    pole_used[j] = pole_used[cj] = true;
    ++r.cancelled;
  }
  if (r.cancelled == 0) return r;
  std::vector<Complex> kept_zeros, kept_poles;
  for (std::size_t i = 0; i < zeros.size(); ++i)
    if (!zero_used[i]) kept_zeros.push_back(zeros[i]);
  for (std::size_t j = 0; j < poles.size(); ++j)
    if (!pole_used[j]) kept_poles.push_back(poles[j]);
  const Polynomial den = Polynomial::fromRoots(kept_poles);
  const std::size_t d = tf.num().delay();
  Polynomial num =
      Polynomial::delay(d) * Polynomial::fromRoots(kept_zeros) * (tf.num()[d] / tf.den()[0]);
  const double dc = tf.dcGain();
  if (std::isfinite(dc) && dc != 0.0 && num.sum() != 0.0 && den.sum() != 0.0)
    num = num * (dc * den.sum() / num.sum());
  r.model = TransferFunction(num, den, tf.sampleTime());
  return r;
}

}  // namespace pmfbc_motion
