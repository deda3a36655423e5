// Model reduction by balanced truncation (paper Sec. 2.2, ref. [19]), square-root method: the
// Gramians' Cholesky factors Lc, Lo, the SVD Lo' Lc = U S V', and the balancing projections
// T = Lc V S^-1/2, T^-1 = S^-1/2 U' Lo'. The feedthrough D is kept. For a stable system the
// H-infinity error of the order-r model is bounded by 2 sum_{i>r} s_i.
//
// Truncation does not keep the DC gain. With `match_dc_gain` the reduced numerator is scaled so the
// model keeps the full system's DC gain (a velocity loop's DC gain is its velocity constant). This
// is how the paper's eq. (7)-(8) relate to eq. (5)-(6): their denominators are the truncation's
// (within 3e-4) and their numerators the DC-matched truncation's (within 0.03 % but for the small
// z^-1 term); plain truncation is 2.7 % off in DC gain on the Y axis.
#pragma once

#include <vector>

#include "pmfbc_motion/design/state_space.hpp"

namespace pmfbc_motion {

struct ReducedModel {
  TransferFunction model;
  std::vector<double> hankel_singular_values;  // of the full system, descending
  double error_bound = 0.0;                    // 2 sum of the discarded values (before DC matching)
};

std::vector<double> hankelSingularValues(const TransferFunction& tf);

// Throws DesignError for an unstable system or an order outside [1, full order].
ReducedModel balancedTruncation(const TransferFunction& tf, std::size_t order,
                                bool match_dc_gain = false);
// Smallest order whose error bound is <= max_error.
ReducedModel balancedTruncationToBound(const TransferFunction& tf, double max_error,
                                       bool match_dc_gain = false);

}  // namespace pmfbc_motion
