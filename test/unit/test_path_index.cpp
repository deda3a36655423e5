// The path index against the linear scan it replaces: on seeded random paths of lines and arcs in
// every plane (connected, crossing and retracing themselves, from 1 to 3,000 segments) and random
// points near and far, distance() equals distanceToPath() and closest() equals closestOnPath()
// bit for bit; on a long path it computes the distance to a few dozen segments, not to all.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <random>

#include "pmfbc_motion/design/design_error.hpp"
#include "pmfbc_motion/path/path_index.hpp"

namespace pmfbc_motion {
namespace {

// A connected random path: lines and arcs (every plane, both directions, up to a full circle)
// within a 20 mm cube, so that it crosses and retraces itself often.
std::vector<Segment> randomPath(std::mt19937& rng, std::size_t n) {
  std::uniform_real_distribution<double> pos(-0.01, 0.01), unit(0.0, 1.0);
  std::vector<Segment> path;
  Eigen::Vector3d at(pos(rng), pos(rng), pos(rng));
  while (path.size() < n) {
    if (unit(rng) < 0.5) {
      const Eigen::Vector3d to(pos(rng), pos(rng), pos(rng));
      if ((to - at).norm() < 1e-6) continue;
      path.push_back(Segment::line(at, to));
    } else {
      const int plane = static_cast<int>(unit(rng) * 3.0) % 3;
      const Plane pl = plane == 0 ? Plane::kXY : plane == 1 ? Plane::kZX : Plane::kYZ;
      // The centre in the arc's plane through `at`.
      Eigen::Vector3d c = at;
      const double du = pos(rng) * 0.5, dv = pos(rng) * 0.5;
      if (pl == Plane::kXY) c += Eigen::Vector3d(du, dv, 0.0);
      if (pl == Plane::kZX) c += Eigen::Vector3d(dv, 0.0, du);
      if (pl == Plane::kYZ) c += Eigen::Vector3d(0.0, du, dv);
      if ((c - at).norm() < 1e-5) continue;
      path.push_back(
          Segment::arc(at, c, 2.0 * M_PI * (0.01 + 0.99 * unit(rng)), unit(rng) < 0.5, pl));
    }
    at = path.back().end();
  }
  return path;
}

TEST(PathIndex, EqualsTheLinearScanOnRandomPathsAndPoints) {
  std::mt19937 rng(20261221);
  std::uniform_real_distribution<double> near(-0.012, 0.012), far(-1.0, 1.0);
  std::size_t checked = 0;
  for (std::size_t n : {1, 2, 3, 5, 8, 17, 64, 333, 3000}) {
    for (int trial = 0; trial < (n > 1000 ? 2 : 10); ++trial) {
      const std::vector<Segment> path = randomPath(rng, n);
      const PathIndex index(path);
      ASSERT_EQ(index.segments().size(), path.size());
      for (int k = 0; k < 300; ++k) {
        Eigen::Vector3d p;
        if (k % 10 == 0) {
          p = Eigen::Vector3d(far(rng), far(rng), far(rng));
        } else if (k % 3 == 0) {  // on the path, where segments meet and overlap
          const Segment& s = path[static_cast<std::size_t>(k) % path.size()];
          p = s.point(s.length() * (k % 7) / 6.0);
        } else {
          p = Eigen::Vector3d(near(rng), near(rng), near(rng));
        }
        const double want = distanceToPath(path, p);
        ASSERT_EQ(index.distance(p), want) << n << " segments, point " << p.transpose();
        const Eigen::Vector3d c = index.closest(p);
        ASSERT_EQ(c, closestOnPath(path, p)) << n << " segments, point " << p.transpose();
        ++checked;
      }
    }
  }
  EXPECT_GT(checked, 20000u);
}

// A long program (10,000 short segments in a row, as a CAM output): the index answers points beside
// the path as the scan does, computing the distance to a few dozen segments per point at most.
TEST(PathIndex, ALongPathIsSearchedNotScanned) {
  std::vector<Segment> path;
  Eigen::Vector3d at = Eigen::Vector3d::Zero();
  for (int i = 0; i < 10000; ++i) {
    const double phi = i * 0.01;
    const Eigen::Vector3d to(1e-4 * (i + 1), 0.005 * std::sin(phi), 0.0);
    path.push_back(Segment::line(at, to));
    at = to;
  }
  const PathIndex index(path);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> x(0.0, 1.0), y(-0.006, 0.006);
  std::size_t visited = 0;
  const int points = 1000;
  for (int k = 0; k < points; ++k) {
    const Eigen::Vector3d p(x(rng), y(rng), 0.0);
    ASSERT_EQ(index.distance(p, &visited), distanceToPath(path, p));
  }
  const double per_point = static_cast<double>(visited) / points;
  std::printf("path index: %.1f of 10000 segments visited per point\n", per_point);
  EXPECT_LT(per_point, 100.0);
}

// beyond(): against the scan of max(0, distance - tolerance) over every segment, with random
// tolerances (some zero) on random paths.
TEST(PathIndex, HowFarBeyondTheToleranceBandEqualsTheScan) {
  std::mt19937 rng(26);
  std::uniform_real_distribution<double> near(-0.012, 0.012), unit(0.0, 1.0);
  for (std::size_t n : {1, 4, 50, 600}) {
    const std::vector<Segment> path = randomPath(rng, n);
    std::vector<double> tolerance;
    double widest = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      tolerance.push_back(unit(rng) < 0.3 ? 0.0 : 2e-3 * unit(rng));
      widest = std::max(widest, tolerance.back());
    }
    const PathIndex index(path);
    int inside = 0;
    for (int k = 0; k < 500; ++k) {
      const Eigen::Vector3d p(near(rng), near(rng), near(rng));
      double want = std::numeric_limits<double>::infinity();
      for (std::size_t i = 0; i < n; ++i)
        want = std::min(want, std::max(0.0, path[i].distance(p) - tolerance[i]));
      ASSERT_NEAR(index.beyond(p, tolerance, widest), want, 1e-15) << n << " segments";
      inside += want == 0.0 ? 1 : 0;
    }
    EXPECT_GT(inside, 0) << "some points inside the band";
  }
  const std::vector<Segment> one = randomPath(rng, 3);
  EXPECT_THROW(PathIndex(one).beyond(Eigen::Vector3d::Zero(), {1e-3}, 1e-3), DesignError);
}

TEST(PathIndex, RefusesAnEmptyPath) {
  EXPECT_THROW(PathIndex(std::vector<Segment>{}), DesignError);
}

}  // namespace
}  // namespace pmfbc_motion
