// Friction feedforward: the command that cancels the axis's friction at the velocity the
// reference asks for, so that the feedback (and the DDOB) only see what the model misses. The
// model is the simulated machine's (plant/simulated_axis.hpp), with a smooth sign through zero:
//   f(v) = tanh(v / band) (Fc + (Fs - Fc) exp(-(v / ws)^2)) + sigma v
// [m/s], v the reference's velocity [m/s]. The feedback block adds T·f(v) to its output, v from
// the last two samples of its reference r_f (the ZPETC's output when it runs: ahead of the axis).
#pragma once

#include <cmath>

namespace pmfbc_motion {

struct FrictionFeedforward {
  double coulomb = 0.0;    // Fc [m/s]
  double stiction = 0.0;   // Fs [m/s], >= Fc
  double stribeck = 1e-3;  // ws [m/s], > 0
  double viscous = 0.0;    // sigma [1]
  double band = 1e-5;      // [m/s], > 0: the smooth sign's width
};

// Throws DesignError naming the parameter for one that is not finite, a negative one, a stiction
// below the Coulomb level, or a Stribeck velocity or band that is not > 0.
void checkFrictionFeedforward(const FrictionFeedforward& f);

inline double frictionForce(const FrictionFeedforward& f, double v) noexcept {
  const double x = v / f.stribeck;
  return std::tanh(v / f.band) * (f.coulomb + (f.stiction - f.coulomb) * std::exp(-x * x)) +
         f.viscous * v;
}

}  // namespace pmfbc_motion
