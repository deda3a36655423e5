// A program planned in windows (PathStream) runs as the whole program planned at once: the same
// samples, segments and path positions, through chorded arcs merged under G64 Q, blended corners,
// stops, a dwell and exact-path joints; a runner that gets its next plan too late stops at its
// plan's end within every limit and goes on from rest; tiny segments grow the window; the segments
// held stay bounded by the window on a long program; bad use is refused.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <random>

#include "pmfbc_motion/design/design_error.hpp"
#include "pmfbc_motion/path/path_stream.hpp"
#include "pmfbc_motion/path/trajectory.hpp"
#include "trajectory_check.hpp"
#include "xy_path.hpp"

namespace pmfbc_motion {
namespace {

constexpr double kTs = 1e-3;
constexpr double kFeed = 5.0 / 60.0;

PathLimits machine() {
  PathLimits l;  // config/dyna1007_3axis.yaml's
  l.axis_velocity = Eigen::Vector3d::Constant(0.12);
  l.axis_acceleration = Eigen::Vector3d::Constant(2.0);
  l.axis_jerk = Eigen::Vector3d(200.0, 200.0, 100.0);
  return l;
}

struct Program {
  std::vector<Segment> segments;
  std::vector<double> feeds;
  std::vector<double> dwells;  // one per segment and one after the last
  std::vector<SegmentMode> modes;
  void add(const Segment& s, double feed, SegmentMode mode, double dwell = 0.0) {
    segments.push_back(s);
    feeds.push_back(feed);
    dwells.push_back(dwell);
    modes.push_back(mode);
  }
  Eigen::Vector3d end() const {
    return segments.empty() ? Eigen::Vector3d::Zero() : segments.back().end();
  }
};

// The program's heading at its end [rad].
double heading(const Program& p) {
  return test::headingAtEnd(p.segments.back());
}

// What a CAM post writes: chorded arcs (merged within Q), polygon corners (blended within P),
// arcs joined to lines at corners and to each other in an S-bend (blended within P), short
// zig-zags, a true arc, an exact stop with a dwell and a stretch under G61.
Program mixed(int repeats) {
  const SegmentMode g64{PathMode::kContinuous, 1e-5, 1e-6};
  const SegmentMode g61{PathMode::kExactPath, 0.0, 0.0};
  const SegmentMode stop{};
  Program p;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int r = 0; r < repeats; ++r) {
    // A quarter circle of 8 mm radius as 0.1 mm chords.
    const Eigen::Vector3d c = p.end() + Eigen::Vector3d(-0.008, 0.0, 0.0);
    for (int i = 0; i < 125; ++i) {
      const auto at = [&](int k) {
        const double a = 0.5 * M_PI * k / 125.0;
        return Eigen::Vector3d(c.x() + 0.008 * std::cos(a), c.y() + 0.008 * std::sin(a), c.z());
      };
      p.add(Segment::line(i == 0 ? p.end() : at(i), at(i + 1)), kFeed, g64);
    }
    // A 36-gon's edges, 1 mm.
    for (int i = 0; i < 12; ++i) {
      const double a = (10.0 * i) * M_PI / 180.0;
      p.add(Segment::line(p.end(), p.end() + 1e-3 * Eigen::Vector3d(std::cos(a), std::sin(a), 0.0)),
            kFeed, g64);
    }
    // A corner into an arc, an S-bend (tangent, the curvature reverses), a corner out of it.
    p.add(test::arcAlong(p.end(), heading(p) + 0.25, 0.003, 0.6, true), kFeed, g64);
    p.add(test::arcAlong(p.end(), heading(p), 0.002, 0.8, false), kFeed, g64);
    p.add(Segment::line(p.end(), p.end() + 1e-3 * test::direction(heading(p) - 0.35)), kFeed, g64);
    // Random short moves under G61, one of them in Z.
    for (int i = 0; i < 20; ++i)
      p.add(Segment::line(p.end(),
                          p.end() + 2e-4 * Eigen::Vector3d(u(rng), u(rng), i == 5 ? 0.5 : 0.0)),
            0.5 * kFeed, g61);
    // An arc, then a stop and a dwell before the next run.
    p.add(Segment::arc(p.end(), Eigen::Vector3d(p.end() + Eigen::Vector3d(0.002, 0.0, 0.0)),
                       M_PI / 3.0, true, Plane::kXY),
          kFeed, stop);
    p.add(Segment::line(p.end(), p.end() + Eigen::Vector3d(0.0, 0.001, 0.0)), kFeed, g64,
          r % 2 == 0 ? 0.05 : 0.0);
  }
  p.dwells.push_back(0.02);
  return p;
}

// Every axis's speed, acceleration and jerk from the samples' differences within the machine's
// limits (a cycle's rounding allowed), and the path speed within the feed.
void expectAxesWithinLimits(const test::Samples& x, double feed) {
  const PathLimits l = machine();
  const double rel = 1.0 + 1e-9;
  Eigen::Vector3d v = Eigen::Vector3d::Zero(), a = v, j = v;
  double speed = 0.0;
  for (std::size_t k = 3; k < x.p.size(); ++k) {
    const auto& p = x.p;
    speed = std::max(speed, (p[k] - p[k - 1]).norm() / kTs);
    v = v.cwiseMax((p[k] - p[k - 1]).cwiseAbs() / kTs);
    a = a.cwiseMax((p[k] - 2.0 * p[k - 1] + p[k - 2]).cwiseAbs() / (kTs * kTs));
    j = j.cwiseMax((p[k] - 3.0 * p[k - 1] + 3.0 * p[k - 2] - p[k - 3]).cwiseAbs() /
                   (kTs * kTs * kTs));
  }
  EXPECT_LE(speed, feed * rel + 1e-9);
  for (int i = 0; i < 3; ++i) {
    EXPECT_LE(v[i], l.axis_velocity[i] * rel) << "axis " << i;
    EXPECT_LE(a[i], l.axis_acceleration[i] * rel) << "axis " << i;
    EXPECT_LE(j[i], l.axis_jerk[i] * rel + 1e-6) << "axis " << i;
  }
}

std::shared_ptr<const Trajectory> whole(const Program& p) {
  return std::make_shared<const Trajectory>(p.segments, p.feeds, machine(), kTs, p.dwells, p.modes);
}

struct Streamed {
  test::Samples x;
  std::vector<std::size_t> segment;
  std::size_t plans = 1, cuts = 0, starved = 0;
  std::size_t max_held = 0;
  std::size_t arc_trims = 0;  // plans that start into an arc a blend before them trimmed
};

// A planner reading a program: it pushes only what the next plan needs.
struct Feeder {
  Feeder(const Program& program, std::size_t window, std::size_t max_window = 65536)
      : p(program), stream(machine(), kTs, window, max_window) {}
  std::shared_ptr<const Trajectory> plan(const TrajectoryRunner::NextPlan& start) {
    const std::size_t from = start.segment;
    for (;;) {
      if (auto t = stream.plan(start)) return t;
      while (pushed < stream.needs(from) && pushed < p.segments.size()) {
        stream.push(p.segments[pushed], p.feeds[pushed], p.dwells[pushed], p.modes[pushed]);
        ++pushed;
      }
      if (pushed == p.segments.size() && !stream.finished()) stream.finish(p.dwells.back());
    }
  }
  const Program& p;
  PathStream stream;
  std::size_t pushed = 0;
};

// Runs a program through a stream of `window` segments, pushing only what the next plan needs;
// `late` delays offering each plan by that many cycles (a planner behind the runner).
Streamed streamed(const Program& p, std::size_t window, std::size_t max_window = 65536,
                  int late = 0) {
  Feeder feed(p, window, max_window);
  PathStream& stream = feed.stream;
  const auto plan = [&](const TrajectoryRunner::NextPlan& start) { return feed.plan(start); };
  const TrajectoryRunner::NextPlan start{0, 0.0, 0.0};
  Streamed out;
  auto first = plan(start);
  out.cuts += first->cut() ? 1 : 0;
  TrajectoryRunner r(first);
  for (int i = 0; i < 3; ++i) {
    out.x.p.push_back(p.segments.front().start());
    out.x.s.push_back(0.0);
  }
  int wait = 0;
  std::shared_ptr<const Trajectory> next;
  std::size_t next_from = 0;
  for (std::int64_t k = 0; k < 10'000'000 && !r.done(); ++k) {
    if (const auto w = r.wanted()) {
      if (!next || next_from != w->segment || next->entrySpeed() != w->speed) {
        next = plan(*w);
        next_from = w->segment;
        wait = late;
      }
      if (wait-- <= 0) {
        const bool waiting = r.waiting();
        EXPECT_TRUE(r.offer(next, next_from));
        if (waiting) {  // taken up at once, at rest on its start
          EXPECT_EQ(r.segment(), next_from);
        }
        out.cuts += next->cut() ? 1 : 0;
        out.arc_trims += w->trim > 0.0 && next->pieces().front().segment.isArc() ? 1 : 0;
        ++out.plans;
        next.reset();
      }
    }
    out.max_held = std::max(out.max_held, stream.held());
    out.x.p.push_back(r.next());
    out.x.s.push_back(r.pathPosition());
    out.segment.push_back(r.segment());
  }
  EXPECT_TRUE(r.done());
  out.starved = r.starved();
  for (int i = 0; i < 3; ++i) {
    out.x.p.push_back(out.x.p.back());
    out.x.s.push_back(out.x.s.back());
  }
  return out;
}

TEST(PathStream, RunsAsTheWholeProgram) {
  const Program p = mixed(6);  // 972 segments
  const auto all = whole(p);
  TrajectoryRunner r(*all);
  std::vector<Eigen::Vector3d> ref;
  std::vector<std::size_t> seg;
  std::vector<double> s;
  while (!r.done()) {
    ref.push_back(r.next());
    seg.push_back(r.segment());
    s.push_back(r.pathPosition());
  }
  for (const std::size_t window : {40u, 150u, 400u}) {
    const Streamed run = streamed(p, window);
    ASSERT_EQ(run.segment.size(), ref.size()) << "window " << window;
    EXPECT_GT(run.plans, p.segments.size() / (4 * window)) << "window " << window;
    EXPECT_EQ(run.cuts + 1, run.plans) << "every plan but the last is cut";
    EXPECT_EQ(run.starved, 0u);
    double dp = 0.0, ds = 0.0;
    for (std::size_t k = 0; k < ref.size(); ++k) {
      dp = std::max(dp, (run.x.p[k + 3] - ref[k]).norm());
      ds = std::max(ds, std::abs(run.x.s[k + 3] - s[k]));
      ASSERT_EQ(run.segment[k], seg[k]) << "window " << window << " cycle " << k;
    }
    EXPECT_LT(dp, 1e-12) << "window " << window;
    EXPECT_LT(ds, 1e-12) << "window " << window;
    EXPECT_LE(run.max_held, 4 * window + 1);  // 40 segments of 0.1 mm are within a stop: grown
  }
}

// Scallops: arcs meeting at corners, each blended within P into the next, so that every cut is
// into an arc the blend before it trimmed: the samples are the whole program's.
TEST(PathStream, ArcsTrimmedByBlendsRunAsTheWholeProgram) {
  const SegmentMode g64{PathMode::kContinuous, 1e-5, 0.0};
  Program p;
  p.add(Segment::line(Eigen::Vector3d::Zero(), Eigen::Vector3d(1e-3, 0.0, 0.0)), kFeed, g64);
  for (int i = 0; i < 120; ++i)
    p.add(test::arcAlong(p.end(), heading(p) + (i % 2 == 0 ? 0.1 : -0.1), 0.01, 0.3, i % 2 == 0),
          kFeed, g64);
  p.dwells.push_back(0.0);
  const auto all = whole(p);
  std::size_t blends = 0;
  for (const PathPiece& piece : all->pieces()) blends += piece.segment.isBlend() ? 1 : 0;
  EXPECT_EQ(blends, 120u) << "every corner";
  TrajectoryRunner r(*all);
  std::vector<Eigen::Vector3d> ref;
  while (!r.done()) ref.push_back(r.next());
  for (const std::size_t window : {10u, 25u}) {
    const Streamed run = streamed(p, window);
    ASSERT_EQ(run.segment.size(), ref.size()) << "window " << window;
    EXPECT_EQ(run.cuts + 1, run.plans);
    EXPECT_GT(run.arc_trims, 2u) << "window " << window;
    double dp = 0.0;
    for (std::size_t k = 0; k < ref.size(); ++k)
      dp = std::max(dp, (run.x.p[k + 3] - ref[k]).norm());
    EXPECT_LT(dp, 1e-12) << "window " << window;
  }
}

TEST(PathStream, ALatePlanStopsAtThePlansEndAndGoesOnFromRest) {
  const Program p = mixed(3);
  const Streamed on_time = streamed(p, 60);
  const Streamed late = streamed(p, 60, 65536, 100000);  // every plan offered long after its cut
  EXPECT_GE(late.starved, 3u);
  EXPECT_EQ(late.x.p.back(), p.segments.back().end());
  EXPECT_GT(late.x.p.size(), on_time.x.p.size());  // it stopped on the way
  for (std::size_t k = 1; k < late.x.s.size(); ++k)
    ASSERT_GE(late.x.s[k], late.x.s[k - 1] - 1e-15) << "cycle " << k;
  expectAxesWithinLimits(late.x, kFeed);
}

TEST(PathStream, TinySegmentsGrowTheWindow) {
  // 3,000 collinear steps of 2 um under G61: no joint slows, and a stop takes 3.5 mm, far more
  // than a small window: the window grows to the whole program.
  Program p;
  const SegmentMode g61{PathMode::kExactPath, 0.0, 0.0};
  for (int i = 0; i < 3000; ++i)
    p.add(Segment::line(p.end(), p.end() + Eigen::Vector3d(2e-6, 0.0, 0.0)), kFeed, g61);
  p.dwells.push_back(0.0);
  const auto all = whole(p);
  const Streamed grown = streamed(p, 16);
  EXPECT_EQ(grown.starved, 0u);
  EXPECT_GT(grown.max_held, 16u);
  EXPECT_EQ(grown.x.p.size(), all->cycles() + 6);
  // Bounded: the stream stops at each window's end instead.
  const Streamed bounded = streamed(p, 16, 32);
  EXPECT_LE(bounded.max_held, 33u);
  EXPECT_GT(bounded.x.p.size(), grown.x.p.size());
  EXPECT_EQ(bounded.x.p.back(), p.segments.back().end());
  expectAxesWithinLimits(bounded.x, kFeed);
}

TEST(PathStream, HoldsBoundedOnALongProgram) {
  const Program p = mixed(70);  // 11,130 segments
  const Streamed run = streamed(p, 500);
  EXPECT_LE(run.max_held, 501u);
  EXPECT_EQ(run.x.p.back(), p.segments.back().end());
  EXPECT_EQ(run.starved, 0u);
}

TEST(PathStream, PausesInALaterPlan) {
  const Program p = mixed(3);
  // The segment after the first dwell (an exact stop before it) is in the second or a later plan.
  std::size_t held = 0;
  for (std::size_t i = 0; i < p.segments.size(); ++i)
    if (p.dwells[i] > 0.0) held = i;
  ASSERT_GT(held, 60u);
  Feeder feed(p, 60);
  const auto plan = [&](const TrajectoryRunner::NextPlan& start) { return feed.plan(start); };
  const TrajectoryRunner::NextPlan start{0, 0.0, 0.0};
  TrajectoryRunner r(plan(start));
  r.pauseBefore(held);
  EXPECT_THROW(r.pauseBefore(1), DesignError);  // the first plan runs through segment 1
  std::int64_t k = 0;
  for (; k < 1'000'000 && !r.paused(); ++k) {
    if (const auto w = r.wanted()) {
      EXPECT_TRUE(r.offer(plan(*w), w->segment));
    }
    r.next();
  }
  ASSERT_TRUE(r.paused());
  const Eigen::Vector3d at = r.next();
  for (int i = 0; i < 100; ++i) EXPECT_EQ(r.next(), at);
  EXPECT_EQ(at, p.segments[held].start());
  EXPECT_EQ(r.segment(), held);
  r.resume();
  for (; k < 2'000'000 && !r.done(); ++k) {
    if (const auto w = r.wanted()) {
      EXPECT_TRUE(r.offer(plan(*w), w->segment));
    }
    r.next();
  }
  EXPECT_TRUE(r.done());
}

TEST(PathStream, RefusesBadUse) {
  EXPECT_THROW(PathStream(machine(), kTs, 1), DesignError);
  EXPECT_THROW(PathStream(machine(), kTs, 100, 50), DesignError);
  // Lines of 1 mm with an exact stop after each: every joint is final.
  Program p;
  for (int i = 0; i < 100; ++i)
    p.add(Segment::line(p.end(), p.end() + Eigen::Vector3d(1e-3, 1e-3 * (i % 2), 0.0)), kFeed,
          SegmentMode{});
  p.dwells.push_back(0.0);
  PathStream stream(machine(), kTs, 20);
  for (std::size_t i = 0; i < 40; ++i)
    stream.push(p.segments[i], p.feeds[i], p.dwells[i], p.modes[i]);
  EXPECT_NE(stream.plan(0), nullptr);
  EXPECT_NE(stream.plan(5), nullptr);
  EXPECT_THROW(stream.plan(4), DesignError);  // forgotten
  EXPECT_EQ(stream.plan(400), nullptr);       // not pushed yet
  EXPECT_EQ(stream.plan(30), nullptr);        // needs more segments
  stream.finish(0.0);
  EXPECT_THROW(stream.plan(400), DesignError);  // beyond the program
  EXPECT_THROW(stream.push(p.segments[40], kFeed, 0.0, SegmentMode{}), DesignError);
  EXPECT_EQ(stream.plan(30)->more(), false);
  // An entry speed above the first segment's is refused.
  EXPECT_THROW(Trajectory({p.segments[0]}, {kFeed}, machine(), kTs, {}, {},
                          PathContinuation{2.0 * kFeed, false}),
               DesignError);
  EXPECT_THROW(Trajectory({p.segments[0]}, {kFeed}, machine(), kTs, {0.1, 0.0}, {},
                          PathContinuation{0.5 * kFeed, false}),
               DesignError);
  // A plan entered at speed does not start at rest: no pause before its first segment.
  const Trajectory moving({p.segments[0]}, {kFeed}, machine(), kTs, {}, {},
                          PathContinuation{0.5 * kFeed, false});
  EXPECT_FALSE(moving.startsAtRest(0));
  EXPECT_THROW(TrajectoryRunner(moving).pauseBefore(0), DesignError);
  // A plan that does not start where the runner wants it is not taken.
  const Program q = mixed(1);
  PathStream s2(machine(), kTs, 130);
  for (std::size_t i = 0; i < q.segments.size(); ++i)
    s2.push(q.segments[i], q.feeds[i], q.dwells[i], q.modes[i]);
  s2.finish(0.0);
  TrajectoryRunner r(s2.plan(0));
  const auto w = r.wanted();
  ASSERT_TRUE(w);
  const auto good = s2.plan(*w);
  EXPECT_FALSE(r.offer(good, w->segment + 1));
  const auto faster = std::make_shared<const Trajectory>(
      std::vector<Segment>{q.segments[w->segment]}, std::vector<double>{kFeed}, machine(), kTs,
      std::vector<double>{}, std::vector<SegmentMode>{}, PathContinuation{w->speed + 1e-3, false});
  EXPECT_FALSE(r.offer(faster, w->segment));
  EXPECT_FALSE(r.offer(nullptr, w->segment));
  EXPECT_TRUE(r.offer(good, w->segment));
  EXPECT_FALSE(r.wanted());
}

}  // namespace
}  // namespace pmfbc_motion
