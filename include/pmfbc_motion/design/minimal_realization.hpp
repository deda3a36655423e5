// Cancelling near pole-zero pairs of a model (a "minimal realisation" with a tolerance). A fitted
// model of too high an order often carries a zero almost on one of its poles; harmless in a
// simulation, but PMFBC keeps every zero outside the unacceptable radius in *every* axis's loop
// (B_j^u of eq. 2), so one such spurious pair changes the whole cell's design (and can make it
// unstable). The identified models go through this before they are designed on.
#pragma once

#include <cstddef>

#include "pmfbc_motion/design/transfer_function.hpp"

namespace pmfbc_motion {

struct MinimalRealization {
  TransferFunction model;
  std::size_t cancelled = 0;  // pole-zero pairs removed
};

// Removes every pole-zero pair closer than `tolerance` in the z-plane (closest pairs first; real
// with real, complex conjugate pairs with complex conjugate pairs) and rescales the numerator so
// the DC gain stays exactly what it was. The delay is kept. Throws DesignError for a tolerance
// that is not >= 0.
MinimalRealization cancelNearPoleZeroPairs(const TransferFunction& tf, double tolerance);

}  // namespace pmfbc_motion
