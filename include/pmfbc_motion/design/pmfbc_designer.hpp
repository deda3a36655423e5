// Perfectly matched feedback control (paper Sec. 2, eq. 1-4).
//
// For velocity loops V_i = z^-d_i B_i^a B_i^u / A_i (zero split at the unacceptable radius, see
// zero_split.hpp), every axis gets
//   K_pi = alpha · A_i / B_i^a · prod_{j != i} B_j^u · z^-(d_max - d_i),
// so every loop gain is the same L = z^-d_max · alpha · prod_j B_j^u / (1 - z^-1) and every closed
// loop the same T = L / (1 + L). The product runs over the complementary *unacceptable* zeros
// B_j^u: eq. (2) as printed says B_j^va, but only B_j^vu gives eq. (3) and the paper's numbers
// (DESIGN.md, "Facts checked"). The extra delay equalises axes with different dead times (1 for
// every axis of the paper, where it vanishes).
#pragma once

#include <vector>

#include "pmfbc_motion/design/transfer_function.hpp"
#include "pmfbc_motion/design/zero_split.hpp"

namespace pmfbc_motion {

struct PmfbcOptions {
  Polynomial alpha{2.2e-5};               // design freedom alpha(z^-1)
  double unacceptable_zero_radius = 0.8;  // in (0, 1]
};

struct PmfbcDesign {
  std::vector<TransferFunction> feedback;  // K_pi, den = B_i^a as the paper prints it
  std::vector<ZeroSplit> splits;           // of each V_i
  TransferFunction loop_gain;              // L, common to all axes
  TransferFunction closed_loop;            // T = L / (1 + L), common to all axes
};

// The position plant P = V / (1 - z^-1) of a velocity loop (DESIGN.md, Conventions).
TransferFunction positionPlant(const TransferFunction& velocity_loop);

// Throws DesignError (naming the axis index) for no axes, an unstable velocity loop, a radius
// outside (0, 1], a zero or non-finite alpha, or an unstable closed loop.
PmfbcDesign designPmfbc(const std::vector<TransferFunction>& velocity_loops,
                        const PmfbcOptions& options);

}  // namespace pmfbc_motion
