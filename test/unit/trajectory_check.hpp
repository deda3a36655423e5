// Samples a trajectory cycle by cycle (through TrajectoryRunner, so under a feed override when the
// test changes it) and checks every sample the way LinuxCNC's tests/motion/g0 checks its planner:
// finite differences of the arc length (tangential speed, acceleration, jerk) and of every axis's
// position (per-axis speed and acceleration) against the limits, plus rest at both ends.
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <vector>

#include "pmfbc_motion/path/trajectory.hpp"

namespace pmfbc_motion {
namespace test {

struct Samples {
  std::vector<Eigen::Vector3d> p;  // position of cycle k
  std::vector<double> s;           // arc length from the start
};

// Three samples at rest before the start and after the end are included.
inline Samples sample(const Trajectory& tr,
                      const std::function<void(TrajectoryRunner&, std::int64_t)>& before_cycle = {},
                      std::int64_t max_cycles = 10'000'000) {
  TrajectoryRunner run(tr);
  Samples out;
  for (int i = 0; i < 3; ++i) {
    out.p.push_back(tr.segments().front().start());
    out.s.push_back(0.0);
  }
  for (std::int64_t k = 0; k < max_cycles; ++k) {
    if (before_cycle) before_cycle(run, k);
    out.p.push_back(run.next());
    out.s.push_back(run.pathPosition());
    if (run.done()) break;
  }
  for (int i = 0; i < 3; ++i) {
    out.p.push_back(out.p.back());
    out.s.push_back(out.s.back());
  }
  return out;
}

struct Bounds {
  double velocity;      // tangential [m/s]
  double acceleration;  // tangential
  double jerk;          // tangential
  PathLimits axes;      // axis_velocity, axis_acceleration
};

// A k-th difference over T^k carries the rounding of the samples: 2^k eps max|x| / T^k is allowed
// on top of the 1e-9 relative.
inline void expectWithinLimits(const Samples& x, const Bounds& b, double ts) {
  const double eps = std::numeric_limits<double>::epsilon();
  double pmax = 0.0;
  for (const Eigen::Vector3d& p : x.p) pmax = std::max(pmax, p.cwiseAbs().maxCoeff());
  const double smax = x.s.back();
  const double rel = 1.0 + 1e-9;
  double v = 0.0, a = 0.0, j = 0.0;
  Eigen::Vector3d av = Eigen::Vector3d::Zero(), aa = Eigen::Vector3d::Zero();
  for (std::size_t k = 3; k < x.s.size(); ++k) {
    const auto& s = x.s;
    v = std::max(v, std::abs(s[k] - s[k - 1]) / ts);
    a = std::max(a, std::abs(s[k] - 2.0 * s[k - 1] + s[k - 2]) / (ts * ts));
    j = std::max(j, std::abs(s[k] - 3.0 * s[k - 1] + 3.0 * s[k - 2] - s[k - 3]) / (ts * ts * ts));
    av = av.cwiseMax((x.p[k] - x.p[k - 1]).cwiseAbs() / ts);
    aa = aa.cwiseMax((x.p[k] - 2.0 * x.p[k - 1] + x.p[k - 2]).cwiseAbs() / (ts * ts));
  }
  EXPECT_LE(v, b.velocity * rel + 2.0 * eps * smax / ts);
  EXPECT_LE(a, b.acceleration * rel + 4.0 * eps * smax / (ts * ts));
  EXPECT_LE(j, b.jerk * rel + 8.0 * eps * smax / (ts * ts * ts));
  for (int i = 0; i < 3; ++i) {
    EXPECT_LE(av[i], b.axes.axis_velocity[i] * rel + 2.0 * eps * pmax / ts) << "axis " << i;
    EXPECT_LE(aa[i], b.axes.axis_acceleration[i] * rel + 4.0 * eps * pmax / (ts * ts))
        << "axis " << i;
  }
  // At rest at both ends: the first and last four samples are equal.
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(x.p[static_cast<std::size_t>(k)], x.p[3]);
    EXPECT_EQ(x.p[x.p.size() - 1 - static_cast<std::size_t>(k)], x.p.back());
  }
}

}  // namespace test
}  // namespace pmfbc_motion
