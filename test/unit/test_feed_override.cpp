// The feed override and the per-axis limits: TrajectoryRunner at 100 % gives Trajectory::at(k)
// exactly; a sequence of overrides (up to 150 %, down to a feed hold and back) changes the feed
// smoothly, never exceeds a limit on any sample, and still ends at rest exactly on the end point;
// per-axis velocity and acceleration limits hold on lines and arcs, at any override.
#include <gtest/gtest.h>

#include <cmath>

#include "pmfbc_motion/design/design_error.hpp"
#include "pmfbc_motion/program/part_program.hpp"
#include "trajectory_check.hpp"

namespace pmfbc_motion {
namespace {

constexpr double kTs = 1e-3;
constexpr double kFeed = 5.0 / 60.0;

Segment circle30() {
  return Segment::arc(Eigen::Vector3d(0.03, 0.0, 0.0), Eigen::Vector3d::Zero(), 2.0 * M_PI, true,
                      Plane::kXY);
}

Segment line45() {
  const double h = 0.1 / std::sqrt(2.0);
  return Segment::line(Eigen::Vector3d::Zero(), Eigen::Vector3d(h, h, 0.0));
}

Trajectory program() {
  std::vector<Segment> segs;
  std::vector<double> feeds;
  InterpreterOptions interpreter;
  interpreter.interpreter = PMFBC_RS274;
  for (const ProgramMove& g :
       interpretProgram("G21 G1 X10 F3000\nG3 X20 Y10 I0 J10\nG1 Y20\nG2 X10 Y30 R-10\nG0 X0 Y0\n",
                        {}, interpreter)
           .moves) {
    segs.push_back(g.segment);
    feeds.push_back(g.feed);
  }
  PathLimits l;
  l.axis_velocity = Eigen::Vector3d(0.1, 0.08, 0.1);
  l.axis_acceleration = Eigen::Vector3d(2.0, 1.5, 2.0);
  return Trajectory(segs, feeds, l, kTs);
}

TEST(FeedOverride, AtOneHundredPercentTheRunnerIsTheTrajectory) {
  for (const Trajectory& tr :
       {Trajectory({circle30()}, MotionLimits{kFeed, 1.0, 20.0}, kTs),
        Trajectory({line45()}, MotionLimits{0.6 / 60.0, 1.0, 20.0}, kTs), program()}) {
    TrajectoryRunner run(tr);
    for (std::int64_t k = 0; k < static_cast<std::int64_t>(tr.cycles()) + 5; ++k)
      ASSERT_EQ(run.next(), tr.at(k)) << "cycle " << k;
    EXPECT_TRUE(run.done());
    EXPECT_NEAR(run.pathPosition(), tr.length(), 1e-15);
  }
}

TEST(FeedOverride, ASequenceOfOverridesKeepsEveryLimitAndEndsOnTheEnd) {
  const Trajectory tr({circle30()}, MotionLimits{kFeed, 1.0, 20.0}, kTs);
  const std::int64_t n = static_cast<std::int64_t>(tr.cycles());
  const test::Samples x = test::sample(tr, [&](TrajectoryRunner& r, std::int64_t k) {
    if (k == n / 8) r.setOverride(1.5);
    if (k == n / 4) r.setOverride(0.3);
    if (k == n / 3) r.setOverride(0.0);  // feed hold
    if (k == n / 3 + 900) r.setOverride(1.2);
    if (k == n / 3 + 1000) r.setOverride(1.0);
  });
  // Samples are offset by the 3 at rest before cycle 0. From 30 % the stop takes < 400 cycles.
  const std::size_t hold = static_cast<std::size_t>(n / 3 + 3);
  for (std::size_t k = hold + 400; k < hold + 900; ++k)
    ASSERT_EQ(x.p[k], x.p[hold + 400]) << "held at rest, cycle " << k - 3;
  EXPECT_NE(x.p[hold + 910], x.p[hold + 900]) << "and on again";
  EXPECT_LT((x.p.back() - circle30().end()).norm(), 1e-15) << "at rest on the end point";
  EXPECT_NEAR(x.s.back(), circle30().length(), 1e-12);
  EXPECT_GT(static_cast<std::int64_t>(x.s.size()), n + 800) << "the hold and 30 % took longer";
  test::Bounds b{1.5 * kFeed, 1.0, 20.0, PathLimits{}};
  test::expectWithinLimits(x, b, kTs);
  // Speed reached 150 % and the hold really stopped.
  double vmax = 0.0;
  for (std::size_t k = 1; k < x.s.size(); ++k) vmax = std::max(vmax, (x.s[k] - x.s[k - 1]) / kTs);
  EXPECT_GT(vmax, 1.49 * kFeed);
  for (std::size_t k = 1; k < x.s.size(); ++k)
    ASSERT_GE(x.s[k], x.s[k - 1] - 1e-15) << "never backwards, cycle " << k;
}

TEST(FeedOverride, OverridesNearTheEndStillStopOnTheEnd) {
  const Trajectory tr({line45()}, MotionLimits{kFeed, 1.0, 20.0}, kTs);
  const std::int64_t n = static_cast<std::int64_t>(tr.cycles());
  for (const double scale : {0.0, 0.5, 1.5}) {
    for (const std::int64_t at : {n - 60, n - 20, n - 2}) {
      SCOPED_TRACE("override " + std::to_string(scale) + " at cycle " + std::to_string(at));
      const test::Samples x = test::sample(tr, [&](TrajectoryRunner& r, std::int64_t k) {
        if (k == at) r.setOverride(scale);
        if (scale == 0.0 && k == at + 2000) r.setOverride(1.0);
      });
      EXPECT_LT((x.p.back() - line45().end()).norm(), 1e-15);
      test::expectWithinLimits(x, test::Bounds{1.5 * kFeed, 1.0, 20.0, PathLimits{}}, kTs);
    }
  }
}

TEST(FeedOverride, PerAxisLimitsHoldOnLinesArcsAndAProgramAtAnyOverride) {
  PathLimits l;
  l.axis_velocity = Eigen::Vector3d(0.04, 0.1, 0.1);
  l.axis_acceleration = Eigen::Vector3d(0.5, 0.3, 1.0);
  for (const Segment& seg : {line45(), circle30()}) {
    const Trajectory tr({seg}, {kFeed}, l, kTs);
    const SegmentLimits& sl = tr.limits().front();
    EXPECT_LT(sl.motion.velocity, kFeed) << "an axis limit lowers the feed";
    for (const double scale : {1.0, 1.5}) {
      const test::Samples x = test::sample(tr, [&](TrajectoryRunner& r, std::int64_t k) {
        if (k == 100) r.setOverride(scale);
      });
      test::expectWithinLimits(x, test::Bounds{sl.max_velocity, 1.0, 20.0, l}, kTs);
    }
  }
  // A steep helix (0.2 m up in one turn of 30 mm): its normal axis Z is capped like a line's.
  PathLimits lz;
  lz.axis_velocity = Eigen::Vector3d(0.1, 0.1, 0.02);
  lz.axis_acceleration = Eigen::Vector3d(1.0, 1.0, 0.1);
  const Segment helix = Segment::arc(Eigen::Vector3d(0.03, 0.0, 0.0), Eigen::Vector3d::Zero(),
                                     2.0 * M_PI, true, Plane::kXY, std::nullopt, 0.2);
  const Trajectory th({helix}, {kFeed}, lz, kTs);
  EXPECT_LT(th.limits().front().motion.velocity, 0.02 / (0.2 / helix.length()) + 1e-15);
  for (const double scale : {1.0, 1.5}) {
    const test::Samples x = test::sample(th, [&](TrajectoryRunner& r, std::int64_t k) {
      if (k == 100) r.setOverride(scale);
    });
    test::expectWithinLimits(x, test::Bounds{th.limits().front().max_velocity, 1.0, 20.0, lz}, kTs);
    EXPECT_LT((x.p.back() - helix.end()).norm(), 1e-15);
  }
  const Trajectory p = program();
  PathLimits axes;
  axes.axis_velocity = Eigen::Vector3d(0.1, 0.08, 0.1);
  axes.axis_acceleration = Eigen::Vector3d(2.0, 1.5, 2.0);
  for (const double scale : {1.0, 1.5}) {
    const test::Samples x = test::sample(p, [&](TrajectoryRunner& r, std::int64_t k) {
      if (k == 0) r.setOverride(scale);
    });
    // G0 asks for the rapid feed (0.15 m/s), which the axis limits lower: the fastest speed any
    // segment allows is the tangential bound.
    double vcap = 0.0;
    for (const SegmentLimits& sl : p.limits()) vcap = std::max(vcap, sl.max_velocity);
    test::expectWithinLimits(x, test::Bounds{vcap, 1.0, 20.0, axes}, kTs);
    EXPECT_LT((x.p.back() - Eigen::Vector3d::Zero()).norm(), 1e-15);
  }
}

// G4: at rest before a segment and after the last; the runner at 100 % is still the trajectory.
TEST(FeedOverride, DwellsHoldAtRestAndTheRunnerIsTheTrajectory) {
  const Segment a = line45();
  const Segment b = Segment::line(a.end(), a.end() + Eigen::Vector3d(0.0, 0.02, 0.0));
  const Trajectory plain({a, b}, MotionLimits{kFeed, 1.0, 20.0}, kTs);
  const Trajectory tr({a, b}, {kFeed, kFeed}, PathLimits{}, kTs, {0.1, 0.25, 0.05});
  EXPECT_NEAR(tr.duration(), plain.duration() + 0.4, 1e-12);
  TrajectoryRunner run(tr);
  for (std::int64_t k = 0; k < static_cast<std::int64_t>(tr.cycles()) + 5; ++k) {
    ASSERT_EQ(run.next(), tr.at(k)) << "cycle " << k;
    ASSERT_EQ(run.done(), k + 1 >= static_cast<std::int64_t>(tr.cycles())) << "cycle " << k;
  }
  EXPECT_EQ(tr.at(99), a.start()) << "the first dwell: on the start";
  EXPECT_THROW(Trajectory({a, b}, {kFeed, kFeed}, PathLimits{}, kTs, {0.1, -1.0, 0.0}),
               DesignError);
  EXPECT_THROW(Trajectory({a, b}, {kFeed, kFeed}, PathLimits{}, kTs, {0.1}), DesignError);
}

// M0: held at rest on the start of the segment until resumed, under any override; the limits hold
// and the end is exact.
TEST(FeedOverride, APauseHoldsUntilResumed) {
  const Segment a = line45();
  const Segment b = Segment::line(a.end(), a.end() + Eigen::Vector3d(0.0, 0.02, 0.0));
  const Trajectory tr({a, b}, {kFeed, kFeed}, PathLimits{}, kTs, {0.0, 0.2, 0.0});
  std::int64_t paused_at = -1;
  const test::Samples x = test::sample(tr, [&](TrajectoryRunner& r, std::int64_t k) {
    if (k == 0) r.pauseBefore(1);
    if (k == 500) r.setOverride(0.5);  // while it moves, then in the pause
    if (r.paused() && paused_at < 0) paused_at = k;
    if (paused_at >= 0 && k == paused_at + 1000) {
      EXPECT_EQ(r.segment(), 1u);
      r.setOverride(1.2);
      r.resume();
    }
  });
  ASSERT_GT(paused_at, 0);
  const std::size_t from = static_cast<std::size_t>(paused_at) + 3;
  for (std::size_t k = from; k < from + 1000; ++k)
    ASSERT_EQ(x.p[k], a.end()) << "held on the segment's start, cycle " << k - 3;
  EXPECT_NE(x.p[from + 1000 + 200 + 20], a.end()) << "on again after the dwell";
  EXPECT_GT(x.p.size(), tr.cycles() + 1000) << "the pause took its time";
  EXPECT_EQ(x.p.back(), b.end());
  test::expectWithinLimits(x, test::Bounds{1.2 * kFeed, 1.0, 20.0, PathLimits{}}, kTs);
  TrajectoryRunner r(tr);
  EXPECT_THROW(r.pauseBefore(2), DesignError);
  r.pauseBefore(0);
  EXPECT_TRUE(r.paused()) << "a pause before the first segment holds from the start";
  EXPECT_EQ(r.next(), a.start());
}

TEST(FeedOverride, BadOverridesAreRefused) {
  const Trajectory tr({line45()}, MotionLimits{kFeed, 1.0, 20.0}, kTs);
  TrajectoryRunner r(tr);
  EXPECT_THROW(r.setOverride(-0.01), DesignError);
  EXPECT_THROW(r.setOverride(1.51), DesignError);
  EXPECT_THROW(r.setOverride(std::nan("")), DesignError);
  EXPECT_EQ(r.feedOverride(), 1.0) << "the override in force stays";
}

}  // namespace
}  // namespace pmfbc_motion
