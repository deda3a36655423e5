// The paper's baselines: per-axis proportional position gains (case i) and the matched-DC-gain
// design (case ii), where every axis gets the low-frequency loop gain K_ref · V_ref(1) of a
// reference axis, i.e. the same velocity constant K_v = K_i V_i(1) / T.
#pragma once

#include <vector>

#include "pmfbc_motion/design/transfer_function.hpp"

namespace pmfbc_motion {

// K_i = gains[i] as constant transfer functions. Throws for a count mismatch or a gain that is
// not finite and > 0.
std::vector<TransferFunction> proportionalControllers(const std::vector<double>& gains,
                                                      double sample_time);

// K_i = reference_gain · V_ref(1) / V_i(1). Throws for a V_i(1) that is not finite and > 0.
std::vector<double> matchedDcGains(const std::vector<TransferFunction>& velocity_loops,
                                   std::size_t reference_axis, double reference_gain);

// The characteristic polynomial of the position loop K·P, P = V / (1 - z^-1), nothing cancelled:
// Kd·Vd·(1 - z^-1) + Kn·Vn (the loop is stable when every root lies inside the unit circle).
Polynomial positionLoopCharacteristic(const TransferFunction& controller,
                                      const TransferFunction& velocity_loop);

// T_i = K_i P_i / (1 + K_i P_i) with P_i = V_i / (1 - z^-1); throws if unstable.
TransferFunction closedPositionLoop(const TransferFunction& controller,
                                    const TransferFunction& velocity_loop);

}  // namespace pmfbc_motion
