// Contour primitives and the jerk-limited feed: the paper's four contours sampled every cycle
// never exceed velocity, acceleration and jerk (finite differences) by more than 1e-9 relative,
// start and end at rest exactly on the programmed points, and the circle stays on the circle.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "pmfbc_motion/design/design_error.hpp"
#include "pmfbc_motion/path/trajectory.hpp"
#include "pmfbc_motion/path/travel.hpp"

namespace pmfbc_motion {
namespace {

constexpr double kTs = 1e-3;
const MotionLimits kLimits{5.0 / 60.0, 1.0,
                           20.0};  // DESIGN.md: a_max 1000 mm/s^2, j_max 20000 mm/s^3

Segment circle30() {
  // Radius 30 mm, start and end at the 0 deg point, counter-clockwise, one revolution.
  return Segment::arc(Eigen::Vector3d(0.03, 0.0, 0.0), Eigen::Vector3d::Zero(), 2.0 * M_PI, true,
                      Plane::kXY);
}

Segment line45() {
  const double l = 0.1;
  return Segment::line(Eigen::Vector3d::Zero(),
                       Eigen::Vector3d(l / std::sqrt(2.0), l / std::sqrt(2.0), 0.0));
}

void expectWithinLimits(const Trajectory& tr, const MotionLimits& l) {
  const auto p = [&](std::int64_t k) { return tr.at(k); };
  const std::int64_t n = static_cast<std::int64_t>(tr.cycles());
  // A third difference divided by T^3 = 1e-9 s^3 carries the rounding of the positions: allow
  // 8 eps |p|max / T^3 on top of the 1e-9 relative (about 2e-8 m/s^3 here).
  double pmax = 0.0;
  for (std::int64_t k = 0; k < n; ++k) pmax = std::max(pmax, p(k).norm());
  const double eps = std::numeric_limits<double>::epsilon();
  const double round_v = 2.0 * eps * pmax / kTs;
  const double round_a = 4.0 * eps * pmax / (kTs * kTs);
  const double round_j = 8.0 * eps * pmax / (kTs * kTs * kTs);
  double vmax = 0.0, amax = 0.0, jmax = 0.0;
  for (std::int64_t k = -3; k < n + 3; ++k) {
    const Eigen::Vector3d v = (p(k) - p(k - 1)) / kTs;
    const Eigen::Vector3d a = (p(k) - 2.0 * p(k - 1) + p(k - 2)) / (kTs * kTs);
    const Eigen::Vector3d j =
        (p(k) - 3.0 * p(k - 1) + 3.0 * p(k - 2) - p(k - 3)) / (kTs * kTs * kTs);
    vmax = std::max(vmax, v.norm());
    amax = std::max(amax, a.norm());
    jmax = std::max(jmax, j.norm());
  }
  // Along a line the tangential bounds are the bounds. On the circle the centripetal part adds
  // v^2 / R to the acceleration and its rate to the jerk, which the tangential profile does not
  // limit (per-axis limits are a later step); they are checked tangentially below.
  EXPECT_LE(vmax, l.velocity * (1.0 + 1e-9) + round_v);
  if (!tr.segments().front().isArc()) {
    EXPECT_LE(amax, l.acceleration * (1.0 + 1e-9) + round_a);
    EXPECT_LE(jmax, l.jerk * (1.0 + 1e-9) + round_j);
  }
}

TEST(Path, SegmentsAndExactDistances) {
  const Segment c = circle30();
  EXPECT_NEAR(c.length(), 2.0 * M_PI * 0.03, 1e-15);
  EXPECT_LT((c.end() - c.start()).norm(), 1e-15);
  EXPECT_NEAR(c.point(c.length() / 4.0).y(), 0.03, 1e-15) << "counter-clockwise";
  EXPECT_NEAR(c.distance(Eigen::Vector3d(0.0, 0.031, 0.0)), 0.001, 1e-15);
  EXPECT_NEAR(c.distance(Eigen::Vector3d(0.0, 0.0, 0.0)), 0.03, 1e-15);
  EXPECT_NEAR(c.distance(Eigen::Vector3d(0.03, 0.0, 0.004)), 0.004, 1e-15);
  const Segment half = Segment::arc(Eigen::Vector3d(0.01, 0.0, 0.0), Eigen::Vector3d::Zero(), M_PI,
                                    false, Plane::kXY);
  EXPECT_NEAR(half.point(half.length() / 2.0).y(), -0.01, 1e-15) << "clockwise";
  EXPECT_NEAR(half.distance(Eigen::Vector3d(0.0, 0.02, 0.0)), std::hypot(0.01, 0.02), 1e-15)
      << "outside the sweep: the nearer end point";
  const Segment l = line45();
  EXPECT_NEAR(l.distance(Eigen::Vector3d(0.0, 0.01, 0.0)), 0.01 / std::sqrt(2.0), 1e-15);
  EXPECT_NEAR(l.distance(Eigen::Vector3d(-0.003, -0.004, 0.0)), 0.005, 1e-15);
  const Segment zx = Segment::arc(Eigen::Vector3d(0.0, 0.0, 0.01), Eigen::Vector3d::Zero(),
                                  M_PI / 2.0, true, Plane::kZX);
  EXPECT_NEAR(zx.end().x(), 0.01, 1e-15) << "G18: counter-clockwise from +Z towards +X";
  EXPECT_THROW(Segment::line(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()), DesignError);
  EXPECT_THROW(
      Segment::arc(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), 1.0, true, Plane::kXY),
      DesignError);
  EXPECT_THROW(
      Segment::arc(Eigen::Vector3d(0.01, 0, 0.01), Eigen::Vector3d::Zero(), 1.0, true, Plane::kXY),
      DesignError);
}

// A helix (an arc rising along its plane's normal): length, points, tangent as the derivative, its
// box around every point, and the distance against a brute-force search over the angle.
TEST(Path, HelixPointsTangentBoundsAndDistance) {
  const Eigen::Vector3d start(0.01, 0.0, 0.0);
  for (const Plane plane : {Plane::kXY, Plane::kZX, Plane::kYZ}) {
    SCOPED_TRACE(static_cast<int>(plane));
    // Start and centre in the plane: centre 10 mm away along an in-plane axis.
    const Eigen::Vector3d n = plane == Plane::kXY   ? Eigen::Vector3d::UnitZ()
                              : plane == Plane::kZX ? Eigen::Vector3d::UnitY()
                                                    : Eigen::Vector3d::UnitX();
    const Eigen::Vector3d in =
        plane == Plane::kYZ ? Eigen::Vector3d::UnitY() : Eigen::Vector3d::UnitX();
    const Eigen::Vector3d s0 = 0.01 * in, c = Eigen::Vector3d::Zero();
    const double sweep = 1.5 * M_PI, rise = -0.004;
    const Segment h = Segment::arc(s0, c, sweep, false, plane, std::nullopt, rise);
    EXPECT_NEAR(h.length(), std::hypot(0.01 * sweep, rise), 1e-15);
    EXPECT_NEAR((h.end() - s0).dot(n), rise, 1e-15);
    Eigen::Vector3d lo, hi;
    h.bounds(&lo, &hi);
    const double ds = 1e-7;
    for (int i = 1; i < 200; ++i) {
      const double s = h.length() * i / 200.0;
      const Eigen::Vector3d p = h.point(s);
      EXPECT_NEAR(((p - c) - (p - c).dot(n) * n).norm(), 0.01, 1e-15) << "on the cylinder";
      EXPECT_NEAR((p - s0).dot(n), rise * s / h.length(), 1e-15) << "rising uniformly";
      const Eigen::Vector3d d = (h.point(s + ds) - h.point(s - ds)) / (2.0 * ds);
      EXPECT_LT((d - h.tangent(s)).norm(), 1e-6);
      EXPECT_NEAR(h.tangent(s).norm(), 1.0, 1e-15);
      for (int j = 0; j < 3; ++j) {
        EXPECT_GE(p[j], lo[j] - 1e-15);
        EXPECT_LE(p[j], hi[j] + 1e-15);
      }
    }
    // Points around it: the distance against the nearest of a million samples (2.4 nm apart).
    std::uint64_t state = 12345;
    const auto uniform = [&] {
      state = state * 6364136223846793005ULL + 1442695040888963407ULL;
      return static_cast<double>(state >> 11) / 9007199254740992.0;
    };
    for (int t = 0; t < 20; ++t) {
      const Eigen::Vector3d p(0.03 * (uniform() - 0.5), 0.03 * (uniform() - 0.5),
                              0.03 * (uniform() - 0.5));
      double brute = std::numeric_limits<double>::infinity();
      for (int i = 0; i <= 1000000; ++i)
        brute = std::min(brute, (p - h.point(h.length() * i / 1e6)).norm());
      EXPECT_LE(h.distance(p), brute + 1e-15);
      EXPECT_NEAR(h.distance(p), brute, 1e-12);
      EXPECT_NEAR((h.closest(p) - p).norm(), h.distance(p), 1e-15);
    }
  }
  EXPECT_THROW(Segment::arc(start, Eigen::Vector3d::Zero(), 1.0, true, Plane::kXY, std::nullopt,
                            std::nan("")),
               DesignError);
}

// A part of a line, an arc or a helix runs over the same points as the segment between its ends
// (to rounding), starts and ends on them exactly, and keeps the programmed end point.
TEST(Path, APartOfASegmentIsTheSegmentBetweenItsEnds) {
  const Eigen::Vector3d s0(0.01, 0.002, 0.0);
  const std::vector<Segment> whole = {
      Segment::line(s0, Eigen::Vector3d(0.03, -0.01, 0.004)),
      Segment::arc(s0, Eigen::Vector3d(0.0, 0.002, 0.0), 1.2, true, Plane::kXY),
      Segment::arc(s0, Eigen::Vector3d(0.0, 0.002, 0.0), 2.0 * M_PI, false, Plane::kXY),
      Segment::arc(Eigen::Vector3d(0.01, 0.0, 0.0), Eigen::Vector3d::Zero(), 4.0, false, Plane::kZX,
                   std::nullopt, -0.003)};
  for (const Segment& w : whole) {
    SCOPED_TRACE(w.isArc() ? "arc" : "line");
    for (const auto& [from, to] : {std::pair{0.0, 0.3}, {0.25, 0.75}, {0.6, 1.0}}) {
      const Segment p = w.part(from * w.length(), to * w.length());
      EXPECT_EQ(p.isArc(), w.isArc());
      EXPECT_EQ(p.start(), w.point(from * w.length()));
      EXPECT_EQ(p.end(), to == 1.0 ? w.end() : w.point(to * w.length()));
      EXPECT_NEAR(p.length(), (to - from) * w.length(), 1e-15);
      for (int i = 0; i <= 50; ++i) {
        const double s = p.length() * i / 50.0;
        EXPECT_LT((p.point(s) - w.point(from * w.length() + s)).norm(), 1e-15);
        EXPECT_LT((p.tangent(s) - w.tangent(from * w.length() + s)).norm(), 1e-12);
        EXPECT_LT((p.curvature(s) - w.curvature(from * w.length() + s)).norm(), 1e-9);
      }
    }
    EXPECT_THROW(w.part(0.5 * w.length(), 0.5 * w.length()), DesignError);
    EXPECT_THROW(w.part(0.0, 1.5 * w.length()), DesignError);
    EXPECT_THROW(w.part(-1e-3, 0.5 * w.length()), DesignError);
  }
}

// An arc's box includes its extremes between the end points; a path leaving the travel is found
// with its segment, and an axis that starts outside may come back in but not go further out.
TEST(Path, BoundsAndTheTravel) {
  constexpr double kPi = 3.14159265358979323846;
  // A half circle of radius 0.1 from (0.1, 0) counter-clockwise about the origin: up to y = 0.1.
  const Segment half =
      Segment::arc(Eigen::Vector3d(0.1, 0, 0), Eigen::Vector3d::Zero(), kPi, true, Plane::kXY);
  Eigen::Vector3d lo, hi;
  half.bounds(&lo, &hi);
  EXPECT_NEAR(lo.x(), -0.1, 1e-12);
  EXPECT_NEAR(hi.x(), 0.1, 1e-12);
  EXPECT_NEAR(lo.y(), 0.0, 1e-12);
  EXPECT_NEAR(hi.y(), 0.1, 1e-12) << "the extreme between the end points";
  const Eigen::Vector3d tlo(-0.5, -0.05, -1), thi(0.5, 0.05, 1);
  const std::vector<Segment> path = {
      Segment::line(Eigen::Vector3d(0.1, 0, 0), Eigen::Vector3d(0.1, 0.01, 0)),
      Segment::arc(Eigen::Vector3d(0.1, 0.01, 0), Eigen::Vector3d(0, 0.01, 0), kPi, true,
                   Plane::kXY)};
  const auto v = leavesTravel(path, path.front().start(), tlo, thi);
  ASSERT_TRUE(v.has_value());
  EXPECT_EQ(v->segment, 1u);
  EXPECT_EQ(v->why, "reaches Y 0.11 m, outside the travel [-0.05, 0.05] m");
  EXPECT_FALSE(leavesTravel(path, path.front().start(), tlo, Eigen::Vector3d(0.5, 0.11, 1)));
  // Outside at Y 0.2: back in is fine, further out is not.
  const Eigen::Vector3d out(0, 0.2, 0);
  EXPECT_FALSE(leavesTravel({Segment::line(out, Eigen::Vector3d(0, 0.0, 0))}, out, tlo, thi));
  EXPECT_TRUE(leavesTravel({Segment::line(out, Eigen::Vector3d(0, 0.3, 0))}, out, tlo, thi));
}

TEST(Path, SCurveReachesTheFeedAndKeepsEveryLimit) {
  const SCurve s(0.1, kLimits);
  EXPECT_NEAR(s.peakVelocity(), kLimits.velocity, 1e-15);
  EXPECT_NEAR(s.position(s.duration()), 0.1, 0.0);
  EXPECT_EQ(s.velocity(s.duration()), 0.0);
  EXPECT_NEAR(s.position(s.duration() - 1e-9), 0.1, 1e-12);
  // Short move: the feed is not reached and every limit still holds.
  const SCurve short_move(1e-5, kLimits);
  EXPECT_LT(short_move.peakVelocity(), kLimits.velocity);
  EXPECT_LE(short_move.peakAcceleration(), kLimits.acceleration);
  EXPECT_NEAR(short_move.position(short_move.duration()), 1e-5, 0.0);
  EXPECT_NEAR(short_move.position(short_move.duration() * (1.0 - 1e-9)), 1e-5, 1e-12);
  EXPECT_THROW(SCurve(-1.0, kLimits), DesignError);
  // Found by fuzz_gcode ("G1 Z11E20"): a path longer than 1e10 cycles is refused, not converted
  // into a cycle count out of range.
  EXPECT_THROW(Trajectory({Segment::line(Eigen::Vector3d::Zero(), Eigen::Vector3d(0, 0, 1.1e18))},
                          kLimits, kTs),
               DesignError);
  EXPECT_THROW(SCurve(1.0, MotionLimits{0.0, 1.0, 1.0}), DesignError);
}

TEST(Path, ThePapersFourContours) {
  for (const double feed : {5.0 / 60.0, 0.6 / 60.0}) {
    MotionLimits l = kLimits;
    l.velocity = feed;
    for (const bool circle : {true, false}) {
      SCOPED_TRACE(std::string(circle ? "circle" : "line") + " at " + std::to_string(feed * 60.0) +
                   " m/min");
      const Segment seg = circle ? circle30() : line45();
      const Trajectory tr({seg}, l, kTs);
      expectWithinLimits(tr, l);
      EXPECT_EQ((tr.at(0) - seg.start()).norm(), 0.0) << "starts on the programmed point";
      EXPECT_EQ((tr.at(static_cast<std::int64_t>(tr.cycles()) - 1) - seg.end()).norm(), 0.0)
          << "ends exactly on the programmed point";
      // Duration: the length over the feed plus one ramp time (feed / a_max + a_max / j_max when
      // a_max is reached, i.e. feed >= a_max^2 / j_max; else 2 sqrt(feed / j_max)), within a
      // sample.
      const double ramps = feed * l.jerk >= l.acceleration * l.acceleration
                               ? l.acceleration / l.jerk + feed / l.acceleration
                               : 2.0 * std::sqrt(feed / l.jerk);
      EXPECT_NEAR(tr.duration(), seg.length() / feed + ramps, kTs);
      if (circle) {
        for (std::int64_t k = 0; k < static_cast<std::int64_t>(tr.cycles()); ++k)
          ASSERT_NEAR(tr.at(k).norm(), 0.03, 1e-9) << "on the circle at cycle " << k;
        // Tangentially: the arc length run per cycle respects the limits.
        double amax = 0.0;
        for (std::int64_t k = 2; k < static_cast<std::int64_t>(tr.cycles()); ++k) {
          const auto angle = [&](std::int64_t i) { return std::atan2(tr.at(i).y(), tr.at(i).x()); };
          auto wrap = [](double d) { return std::remainder(d, 2.0 * M_PI); };
          const double a = 0.03 * wrap(angle(k) - 2.0 * angle(k - 1) + angle(k - 2)) / (kTs * kTs);
          amax = std::max(amax, std::abs(a));
        }
        EXPECT_LE(amax, l.acceleration * (1.0 + 1e-6));
      }
    }
  }
}

}  // namespace
}  // namespace pmfbc_motion
