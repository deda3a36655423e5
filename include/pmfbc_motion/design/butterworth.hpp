// Digital Butterworth low-pass of order n at the cutoff w_c [rad/s]: the analog prototype at the
// prewarped cutoff (2/T) tan(w_c T / 2), mapped by the bilinear transform, so |H(e^{j w_c T})| is
// exactly -3.01 dB. Unit DC gain, den[0] = 1. This is the LPF of the DDOB Q filter (eq. 11).
#pragma once

#include "pmfbc_motion/design/transfer_function.hpp"

namespace pmfbc_motion {

// Throws DesignError for order < 1 or a cutoff outside (0, pi/T) (at or above Nyquist).
TransferFunction butterworthLowPass(int order, double cutoff, double sample_time);

}  // namespace pmfbc_motion
