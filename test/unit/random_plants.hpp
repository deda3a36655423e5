// Seeded random velocity loops for the randomized design checks and the design benchmark: stable
// poles, a one-sample delay, at least one zero outside the unit circle (nonminimum phase), and
// optionally an acceptable and a nearly unstable zero. Unit DC gain.
#pragma once

#include <random>
#include <vector>

#include "pmfbc_motion/design/transfer_function.hpp"

namespace pmfbc_motion::test {

inline TransferFunction randomVelocityLoop(std::mt19937& rng, std::size_t poles,
                                           double sample_time) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<Complex> p;
  while (p.size() < poles) {
    const double r = 0.05 + 0.8 * unit(rng);
    if (poles - p.size() >= 2 && unit(rng) < 0.5) {
      const double angle = 0.1 + 2.5 * unit(rng);
      p.push_back(std::polar(r, angle));
      p.push_back(std::polar(r, -angle));
    } else {
      p.push_back(unit(rng) < 0.5 ? r : -r);
    }
  }
  std::vector<Complex> z;
  const double sign = unit(rng) < 0.7 ? -1.0 : 1.0;  // sampled motors: NMP zeros mostly negative
  z.push_back(sign * (1.2 + 2.8 * unit(rng)));
  if (unit(rng) < 0.5) z.push_back((unit(rng) < 0.5 ? -1.0 : 1.0) * 0.6 * unit(rng));
  if (unit(rng) < 0.5) z.push_back(-(0.8 + 0.15 * unit(rng)));
  const Polynomial num = Polynomial::delay(1) * Polynomial::fromRoots(z);
  const Polynomial den = Polynomial::fromRoots(p);
  const double scale = den.sum() / num.sum();
  return TransferFunction(num * scale, den, sample_time);
}

}  // namespace pmfbc_motion::test
