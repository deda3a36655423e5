// Tunes the pid_ff baseline (pid_ff.hpp) of one axis the way a controls engineer would, by one
// rule for every axis so that a comparison with it is fair: the least predicted tracking error on
// a reference (the axis's part of the fast circle, DESIGN.md) subject to a closed loop that is
// stable with a peak sensitivity Ms = 1 / min |1 + K P| of at most `max_sensitivity` on `plant`
// (the velocity loop as the controller sees it, P = V / (1 - z^-1)).
//
// The error of the linear loop from rest is e = S (1 - F P) r, S = 1 / (1 + K P): for given Pgain
// and Igain it is linear in FF1 and FF2, which are fitted by least squares (>= 0); Pgain and
// Igain are searched on a log grid (Igain also 0), the best refined by a pattern search. Dgain
// and FF0 stay 0, as for a velocity drive in LinuxCNC. Each candidate is scored by `score` when
// given (pmfbc_design scores on the simulated axis, friction and encoder included:
// plant/axis_trial.hpp), else by the linear prediction.
#pragma once

#include <functional>
#include <vector>

#include "pmfbc_motion/design/pid_ff.hpp"

namespace pmfbc_motion {

struct PidFfTuning {
  PidFfGains gains;
  double peak_sensitivity = 0.0;  // Ms on the plant
  double rms_error = 0.0;         // its score: the RMS tracking error on the reference [m]
};

// The RMS tracking error [m] of candidate gains.
using PidFfScore = std::function<double(const PidFfGains&)>;

// Throws DesignError for a reference of fewer than 3 samples or a non-finite one, a bound that is
// not > 1, and when no gains on the grid meet the bound (naming it and the least Ms found).
PidFfTuning tunePidFf(const TransferFunction& plant, const std::vector<double>& reference,
                      double max_sensitivity = 2.0, const PidFfScore& score = {});

// The predicted RMS tracking error [m] of `gains` on `plant` for `reference` (from rest at its
// first sample).
double predictedRmsError(const PidFfGains& gains, const TransferFunction& plant,
                         const std::vector<double>& reference);

}  // namespace pmfbc_motion
