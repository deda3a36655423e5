// Shared helpers of the identification tests: an excitation run open loop on a simulated axis
// and the fit of its record (estimation on the first PRBS period, validation on the second).
#pragma once

#include <cstdint>
#include <vector>

#include "pmfbc_motion/identify/excitation.hpp"
#include "pmfbc_motion/identify/fit.hpp"
#include "pmfbc_motion/plant/simulated_axis.hpp"

namespace pmfbc_motion::test {

constexpr double kTs = 1e-3;

struct Record {
  std::vector<double> u, y;  // command and measured velocity per sample [m]
};

// Runs the excitation open loop on a simulated axis: y(k) the increment measured at cycle k,
// u(k) the command applied at cycle k (it first shows in y(k + 1)).
inline Record run(const TransferFunction& plant, const Excitation& e, bool friction, double noise,
                  std::uint32_t seed) {
  SimulatedAxisParams p;
  p.velocity_loop = plant;
  p.friction.enabled = friction;
  p.encoder_resolution = 1e-6;
  p.noise = noise;
  p.seed = seed;
  SimulatedAxis axis(p);
  Record r;
  for (double v : e.velocity) {
    r.y.push_back(axis.measuredIncrement());
    r.u.push_back(v * kTs);
    axis.apply(v * kTs);
  }
  return r;
}

inline IdentifiedAxis identifyFrom(const Record& r, const Excitation& e) {
  const auto part = [&](const std::vector<double>& x, std::size_t from, std::size_t to) {
    return std::vector<double>(x.begin() + static_cast<std::ptrdiff_t>(from),
                               x.begin() + static_cast<std::ptrdiff_t>(to));
  };
  const std::size_t mid = e.first + e.period;
  return identifyAxis(part(r.u, e.first, mid), part(r.y, e.first, mid), part(r.u, mid, e.last),
                      part(r.y, mid, e.last), 1, 6, kTs);
}

}  // namespace pmfbc_motion::test
