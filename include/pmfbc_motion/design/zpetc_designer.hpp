// ZPETC feedforward (Tomizuka 1987) and the optimal ZPETC of eq. (14) for a closed loop
// T = z^-d B^a B^u / A (eq. 13; zero split at the unacceptable radius):
//   F = S(z) · B^u(z) / B^u(1)^2 · z^d A(z^-1) / B^a(z^-1),
//   S(z) = c_0 + sum_{k=1}^{M} c_k (z^k + z^-k)        (the symmetric terms of eq. 14)
// so F·T = S · |B^u|^2 / B^u(1)^2 is real (zero phase) at every frequency. The plain ZPETC is
// M = 0, c_0 = 1. The optimal ZPETC fits c_1..c_M by least squares to F·T = 1 over [0, band] with
// the DC gain constrained to exactly 1 (c_0 = 1 - 2 sum c_k): a 0.3 % DC error is already 0.1 mm
// of radius on a 30 mm circle.
//
// Realisation (what the runtime block implements):
//   F(z) = z^preview · fir(z^-1) · causal(z^-1), preview = d + deg B^u + M,
//   r_f(k) = causal applied to sum_j fir[j] · r(k + preview - j).
#pragma once

#include <vector>

#include "pmfbc_motion/design/transfer_function.hpp"
#include "pmfbc_motion/design/zero_split.hpp"

namespace pmfbc_motion {

struct ZpetcOptions {
  std::size_t terms = 0;   // M, number of symmetric terms beyond c_0; 0 = plain ZPETC
  double band = 0.0;       // [rad/s], fit band of the optimal ZPETC (required when terms > 0)
  std::size_t grid = 400;  // frequency samples of the fit
  double unacceptable_zero_radius = 0.8;
};

struct ZpetcDesign {
  std::size_t preview = 0;
  Polynomial fir;                              // applied to r(k + preview - j)
  TransferFunction causal{{1.0}, {1.0}, 1.0};  // A / B^a, den[0] = 1
  std::vector<double> symmetric;               // c_0 .. c_M
  ZeroSplit split;                             // of T's numerator

  Complex at(double w) const;  // F(e^{j w T})
};

// Throws DesignError for an unstable closed loop, a band outside (0, Nyquist) when terms > 0, or
// a fit that fails.
ZpetcDesign designZpetc(const TransferFunction& closed_loop, const ZpetcOptions& options);

}  // namespace pmfbc_motion
