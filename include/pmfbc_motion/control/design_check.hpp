// What a design must pass before it runs: the cell designer checks every design it makes, and every
// block checks the design it is sent (anyone on the cell's network can publish one) on the config's
// models, before it adopts it. Non-realtime.
//
// For one axis, on its velocity loop V as the controllers see it (loopPlant: with the transport
// delay), P = V / (1 - z^-1):
//   - every coefficient finite, every filter of the blocks stable (makeAxisBlocks' checks);
//   - the position loop closed through the DDOB internally stable: every root of
//       Kd·Vd·(1 - z^-1)·(Qd - Qn·Nn) + Kd·(1 - z^-1)·Qn·Dn·Vn + Kn·Vn·Qd
//     inside the unit circle (1 + K·P + Q·(Dn·V - Nn) = 0 with the denominators multiplied out,
//     nothing cancelled; Kd·Vd·(1 - z^-1) + Kn·Vn without the DDOB);
//   - the modulus margin min |1 + L| at least DesignLimits::min_modulus_margin
//     (design/stability_margins.hpp, the loop broken at the plant input);
//   - a ZPETC whose DC gain is 1 (the closed loop's is: a reference scaled by the feedforward
//     would be a contour scaled with it).
#pragma once

#include <cstddef>
#include <string>

#include "pmfbc_motion/control/axis_controller.hpp"
#include "pmfbc_motion/design/transfer_function.hpp"

namespace pmfbc_motion {

struct DesignLimits {
  // |1 + L| >= this: the peak sensitivity Ms <= 1 / this. The paper's cases reach 0.365 on the
  // DYNA 1007's true plants (case v and vi, y); a shop's standard is 0.5 (Ms <= 2, DESIGN.md).
  double min_modulus_margin = 0.3;
};

// "" when `design` may run on `plant` (sampled as the design) within `limits` with at most
// `max_preview` samples of ZPETC preview; otherwise why not, in words naming the part.
std::string checkAxisDesign(const AxisRuntimeDesign& design, const TransferFunction& plant,
                            std::size_t max_preview, const DesignLimits& limits);

}  // namespace pmfbc_motion
