// Excitation signals for identifying an axis's velocity loop V(z^-1):
// a velocity command per sample around a bias velocity, so that the axis never stops and friction
// stays on its Coulomb level instead of dominating the response. Velocities in m/s.
//   PRBS: a maximal-length pseudo-random binary sequence (LFSR of `register_bits` bits, period
//     2^bits - 1 clocks), each value held for `clock_divider` samples: bias +- amplitude.
//   Chirp: bias + amplitude sin(phase), the frequency rising linearly from w0 to w1 [rad/s].
// Every sequence starts and ends with a ramp from and to rest (ramp_samples long) and is checked
// against the user's limits: the largest velocity and the travel (the distance covered, the sum of
// |v|·T, and the largest excursion from the start). A request that does not fit is refused with
// IdentifyError naming the parameter.
#pragma once

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace pmfbc_motion {

class IdentifyError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct ExcitationLimits {
  double max_velocity = 0.1;  // [m/s] of |command|
  double max_travel = 0.3;    // [m] largest excursion from the start position
};

struct PrbsSpec {
  double bias = 0.02;              // [m/s]
  double amplitude = 0.01;         // [m/s]
  unsigned register_bits = 10;     // 3..20: period 2^bits - 1 clocks
  std::size_t clock_divider = 1;   // samples per PRBS clock
  std::size_t periods = 2;         // whole periods (one for estimation, one for validation)
  std::size_t ramp_samples = 200;  // to the bias from rest, and back at the end
};

struct ChirpSpec {
  double bias = 0.02;  // [m/s]
  double amplitude = 0.01;
  double w0 = 1.0;     // [rad/s]
  double w1 = 2000.0;  // [rad/s], below Nyquist
  std::size_t samples = 8192;
  std::size_t ramp_samples = 200;
};

struct Excitation {
  std::vector<double> velocity;  // [m/s] per sample, from rest to rest
  std::size_t first = 0;         // the excitation proper: samples [first, last)
  std::size_t last = 0;
  std::size_t period = 0;  // PRBS: samples per period (0 for a chirp)
};

// The maximal-length sequence of a `bits`-bit Fibonacci LFSR as +-1, one period.
std::vector<int> maximalLengthSequence(unsigned bits);

Excitation prbsExcitation(const PrbsSpec& spec, double sample_time, const ExcitationLimits& limits);
Excitation chirpExcitation(const ChirpSpec& spec, double sample_time,
                           const ExcitationLimits& limits);

// The largest |v| and the largest excursion of the integrated position, for the limit checks.
double peakVelocity(const std::vector<double>& velocity);
double peakExcursion(const std::vector<double>& velocity, double sample_time);

}  // namespace pmfbc_motion
