// Split of a numerator into acceptable and unacceptable zeros, used by PMFBC (eq. 2-3), the DDOB
// Q filter (eq. 11) and ZPETC (eq. 13-14).
//
// B(z^-1) = z^-d · B^a(z^-1) · B^u(z^-1), where the zeros of B^u are those with |z| >= radius
// (unstable and nearly unstable, DESIGN.md default radius 0.8). B^u is monic in the z^-1 sense
// (constant coefficient 1, B^u = prod (1 - z_i z^-1)) and B^a carries the gain, so that when every
// zero is unacceptable B^a is the constant b_0 and B^u = B / b_0 exactly.
#pragma once

#include <vector>

#include "pmfbc_motion/design/polynomial.hpp"

namespace pmfbc_motion {

struct ZeroSplit {
  std::size_t delay = 0;
  Polynomial acceptable;    // B^a, carries the gain
  Polynomial unacceptable;  // B^u, constant term 1
  std::vector<Complex> acceptable_zeros;
  std::vector<Complex> unacceptable_zeros;
};

// Throws DesignError for a zero or non-finite numerator.
ZeroSplit splitZeros(const Polynomial& numerator, double unacceptable_radius);

}  // namespace pmfbc_motion
