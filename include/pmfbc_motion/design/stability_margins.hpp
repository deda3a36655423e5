// Stability margins of one axis's position loop, broken at the plant input (the velocity command
// as the drive applies it), on a given velocity loop V with P = V / (1 - z^-1):
//   feedback alone   L = K·P
//   with the DDOB    L = (K·P + Q·D_n·V) / (1 - Q·N_n)
// (Fig. 7 with u = K·(r_f - a) and e = u - Q·(D_n·v - N_n·e), see ddob_block.hpp). On the model a
// design was made on these are its predicted margins; on a measured or true plant, the actual
// ones. The ZPETC is feedforward and does not enter the loop.
#pragma once

#include <cstddef>
#include <limits>

#include "pmfbc_motion/design/cell_designer.hpp"
#include "pmfbc_motion/design/frequency_response.hpp"

namespace pmfbc_motion {

struct StabilityMargins {
  // -20 log10 |L| at the -180 deg crossing with |L| < 1 closest to 1 (how much the loop gain may
  // grow); +inf when the phase never crosses -180 deg there.
  double gain_margin_db = std::numeric_limits<double>::infinity();
  double phase_crossover = std::numeric_limits<double>::quiet_NaN();  // [rad/s]
  // 180 + arg L at the |L| = 1 crossing with the least margin, in (-180, 180]; +inf when |L| never
  // crosses 1.
  double phase_margin_deg = std::numeric_limits<double>::infinity();
  double gain_crossover = std::numeric_limits<double>::quiet_NaN();  // [rad/s]
  // min |1 + L| over frequency: the distance of the Nyquist curve to -1 (1 / the peak of |S|).
  double modulus_margin = std::numeric_limits<double>::infinity();
  double modulus_frequency = std::numeric_limits<double>::quiet_NaN();  // [rad/s]
};

// Margins of a loop gain from `w_min` [rad/s] up to the Nyquist frequency pi / sample_time, on
// `points` log-spaced frequencies with every crossing refined by bisection. Throws DesignError for
// a sample time that is not > 0, w_min outside (0, Nyquist) or fewer than 2 points.
StabilityMargins loopMargins(const FrequencyResponse& loop, double sample_time, double w_min = 0.01,
                             std::size_t points = 4000);

// The loop L of an axis design (above) on the velocity loop `plant`.
FrequencyResponse axisLoop(const AxisDesign& axis, const TransferFunction& plant);
StabilityMargins axisMargins(const AxisDesign& axis, const TransferFunction& plant);

}  // namespace pmfbc_motion
