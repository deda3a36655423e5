// The conventional baseline: LinuxCNC's `pid` component (hal/components/pid.c) driving a velocity
// loop, in its units and at its timing. With the error e(k) = r(k) - a(k) [m] of the same cycle,
// each cycle
//   errorI += e·T,  errorD = (e(k) - e(k-1)) / T,
//   commandD = (r(k) - r(k-1)) / T,  commandDD = (commandD(k) - commandD(k-1)) / T,
//   output = Pgain·e + Igain·errorI + Dgain·errorD + FF0·r + FF1·commandD + FF2·commandDD
// [m/s] (no deadband, bias or output limit: the drive bridge limits the command). In the stack's
// per-sample units (u = T·output, DESIGN.md) that is u = K·(r - a) + F·r with
//   K(z^-1) = T·(P + I·T / (1 - z^-1) + D·(1 - z^-1) / T),
//   F(z^-1) = T·FF0 + FF1·(1 - z^-1) + FF2·(1 - z^-1)^2 / T:
// the feedback block's K and its reference feedforward F. The integral makes K's one pole z = 1.
#pragma once

#include "pmfbc_motion/design/transfer_function.hpp"

namespace pmfbc_motion {

struct PidFfGains {
  double p = 0.0;    // Pgain [1/s]
  double i = 0.0;    // Igain [1/s^2]
  double d = 0.0;    // Dgain [-]
  double ff0 = 0.0;  // FF0 [1/s]
  double ff1 = 0.0;  // FF1 [-] (1: the reference's velocity)
  double ff2 = 0.0;  // FF2 [s]
};

struct PidFfController {
  TransferFunction feedback;     // K
  TransferFunction feedforward;  // F
};

// Throws DesignError naming the gain for one that is not finite, a negative gain or Pgain <= 0,
// and for a sample time that is not > 0.
PidFfController pidFfController(const PidFfGains& gains, double sample_time);

}  // namespace pmfbc_motion
