// Frequency-response helpers for the design checks and the Bode data behind Figs. 2-6, 9, 11.
#pragma once

#include <functional>
#include <vector>

#include "pmfbc_motion/design/polynomial.hpp"

namespace pmfbc_motion {

using FrequencyResponse = std::function<Complex(double)>;  // w [rad/s] -> H(e^{j w T})

// n frequencies spaced logarithmically over [w_min, w_max] (n >= 2, 0 < w_min < w_max).
std::vector<double> logSpace(double w_min, double w_max, std::size_t n);

// The largest w in [0, w_max] such that |20 log10 |H(v)|| <= tolerance_db for every sampled
// v <= w (step `step` rad/s): the unity-gain region of Fig. 11. Returns 0 if it fails at DC.
double unityGainBand(const FrequencyResponse& h, double tolerance_db, double w_max,
                     double step = 0.5);

// max over the frequencies of |a(w) - b(w)| / |b(w)|.
double maxRelativeDifference(const FrequencyResponse& a, const FrequencyResponse& b,
                             const std::vector<double>& frequencies);

}  // namespace pmfbc_motion
