#include "pmfbc_motion/design/zero_split.hpp"

#include <cmath>
#include <sstream>

#include "pmfbc_motion/design/design_error.hpp"

namespace pmfbc_motion {

ZeroSplit splitZeros(const Polynomial& numerator, double unacceptable_radius) {
  if (numerator.empty() || !numerator.allFinite() || numerator.isZero())
    throw DesignError("zero split: numerator is empty, zero or not finite");
  if (!(unacceptable_radius > 0.0) || !std::isfinite(unacceptable_radius)) {
    std::ostringstream msg;
    msg << "zero split: unacceptable_zero_radius must be in (0, inf), got " << unacceptable_radius;
    throw DesignError(msg.str());
  }
  ZeroSplit split;
  split.delay = numerator.delay();
  const Polynomial b = numerator.withoutDelay();
  for (const Complex& z : b.roots()) {
    (std::abs(z) >= unacceptable_radius ? split.unacceptable_zeros : split.acceptable_zeros)
        .push_back(z);
  }
  // B^a = b_0 · prod_acceptable (1 - z_i z^-1); B^u by exact division keeps B = B^a B^u to
  // rounding and gives B^u = B / b_0 digit for digit when no zero is acceptable.
  split.acceptable = Polynomial::fromRoots(split.acceptable_zeros) * b[0];
  double remainder = 0.0;
  split.unacceptable = b.dividedBy(split.acceptable, &remainder);
  if (remainder > 1e-8) {
    std::ostringstream msg;
    msg << "zero split: B / B^a left a relative remainder of " << remainder;
    throw DesignError(msg.str());
  }
  return split;
}

}  // namespace pmfbc_motion
