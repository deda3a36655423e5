#include "pmfbc_motion/identify/excitation.hpp"

#include <algorithm>
#include <cmath>

namespace pmfbc_motion {
namespace {

// Taps of maximal-length Fibonacci LFSRs of 3..20 bits (Xilinx XAPP052; 0 = unused): the new bit
// is the XOR of the bits that entered tap steps ago.
constexpr unsigned kTaps[][4] = {
    {3, 2, 0, 0},   {4, 3, 0, 0},    {5, 3, 0, 0},   {6, 5, 0, 0},   {7, 6, 0, 0},  {8, 6, 5, 4},
    {9, 5, 0, 0},   {10, 7, 0, 0},   {11, 9, 0, 0},  {12, 6, 4, 1},  {13, 4, 3, 1}, {14, 5, 3, 1},
    {15, 14, 0, 0}, {16, 15, 13, 4}, {17, 14, 0, 0}, {18, 11, 0, 0}, {19, 6, 2, 1}, {20, 17, 0, 0}};

void require(bool ok, const std::string& what) {
  if (!ok) throw IdentifyError(what);
}

double finitePositive(double v, const std::string& name) {
  require(std::isfinite(v) && v > 0.0, name + " must be finite and > 0, got " + std::to_string(v));
  return v;
}

// Ramps `body` (the excitation proper) in from rest and out to rest, then checks the limits.
Excitation assemble(const std::vector<double>& body, double bias, std::size_t ramp,
                    double sample_time, const ExcitationLimits& limits, std::size_t period) {
  Excitation e;
  e.period = period;
  for (std::size_t i = 0; i < ramp; ++i)
    e.velocity.push_back(bias * static_cast<double>(i + 1) / static_cast<double>(ramp + 1));
  e.first = e.velocity.size();
  e.velocity.insert(e.velocity.end(), body.begin(), body.end());
  e.last = e.velocity.size();
  for (std::size_t i = 0; i < ramp; ++i)
    e.velocity.push_back(bias * static_cast<double>(ramp - i) / static_cast<double>(ramp + 1));
  e.velocity.push_back(0.0);
  const double v = peakVelocity(e.velocity);
  require(v <= limits.max_velocity, "bias + amplitude (" + std::to_string(v) +
                                        " m/s) exceeds max_velocity (" +
                                        std::to_string(limits.max_velocity) + " m/s)");
  const double x = peakExcursion(e.velocity, sample_time);
  require(x <= limits.max_travel,
          "the excitation travels " + std::to_string(x) + " m, more than max_travel (" +
              std::to_string(limits.max_travel) + " m): lower the bias or shorten it");
  return e;
}

void checkCommon(double bias, double amplitude, double sample_time,
                 const ExcitationLimits& limits) {
  finitePositive(sample_time, "sample_time");
  finitePositive(amplitude, "amplitude");
  finitePositive(limits.max_velocity, "max_velocity");
  finitePositive(limits.max_travel, "max_travel");
  require(std::isfinite(bias) && bias >= 0.0, "bias must be finite and >= 0");
}

}  // namespace

std::vector<int> maximalLengthSequence(unsigned bits) {
  require(bits >= 3 && bits <= 20, "register_bits must be in [3, 20], got " + std::to_string(bits));
  const unsigned* taps = kTaps[bits - 3];
  std::uint32_t state = 1;  // bit i: the bit that entered i steps ago
  const std::size_t n = (std::size_t{1} << bits) - 1;
  std::vector<int> out;
  out.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    out.push_back((state & 1u) != 0 ? 1 : -1);
    std::uint32_t bit = 0;
    for (int t = 0; t < 4; ++t)
      if (taps[t] != 0) bit ^= (state >> (taps[t] - 1)) & 1u;
    state = ((state << 1) | bit) & ((1u << bits) - 1);
  }
  return out;
}

Excitation prbsExcitation(const PrbsSpec& spec, double sample_time,
                          const ExcitationLimits& limits) {
  checkCommon(spec.bias, spec.amplitude, sample_time, limits);
  require(spec.clock_divider >= 1, "clock_divider must be >= 1");
  require(spec.periods >= 1, "periods must be >= 1");
  const std::vector<int> m = maximalLengthSequence(spec.register_bits);
  std::vector<double> body;
  for (std::size_t p = 0; p < spec.periods; ++p)
    for (int s : m)
      for (std::size_t d = 0; d < spec.clock_divider; ++d)
        body.push_back(spec.bias + spec.amplitude * s);
  return assemble(body, spec.bias, spec.ramp_samples, sample_time, limits,
                  m.size() * spec.clock_divider);
}

Excitation chirpExcitation(const ChirpSpec& spec, double sample_time,
                           const ExcitationLimits& limits) {
  checkCommon(spec.bias, spec.amplitude, sample_time, limits);
  finitePositive(spec.w0, "w0");
  require(std::isfinite(spec.w1) && spec.w1 > spec.w0, "w1 must be finite and > w0");
  require(spec.w1 < M_PI / sample_time,
          "w1 must be below Nyquist (" + std::to_string(M_PI / sample_time) + " rad/s)");
  require(spec.samples >= 16, "samples must be >= 16");
  std::vector<double> body;
  const double duration = static_cast<double>(spec.samples) * sample_time;
  for (std::size_t i = 0; i < spec.samples; ++i) {
    const double t = static_cast<double>(i) * sample_time;
    const double phase = spec.w0 * t + 0.5 * (spec.w1 - spec.w0) * t * t / duration;
    body.push_back(spec.bias + spec.amplitude * std::sin(phase));
  }
  return assemble(body, spec.bias, spec.ramp_samples, sample_time, limits, 0);
}

double peakVelocity(const std::vector<double>& velocity) {
  double m = 0.0;
  for (double v : velocity) m = std::max(m, std::abs(v));
  return m;
}

double peakExcursion(const std::vector<double>& velocity, double sample_time) {
  double x = 0.0, m = 0.0;
  for (double v : velocity) {
    x += v * sample_time;
    m = std::max(m, std::abs(x));
  }
  return m;
}

}  // namespace pmfbc_motion
