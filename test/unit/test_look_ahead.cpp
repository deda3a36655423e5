// The look-ahead through joints (G61, G64), the naive-CAM merge (G64 Q) and corner blends (G64 P):
// a circle posted as 1,885 chords runs as fast as the arc and as smoothly; tangent joints are run
// through at the speed their curvature change allows; a polygon's corners are blended within P
// where that saves time, sharp corners stop; the feed override, a feed hold and pauses still hold
// every limit and end exactly on the end point; random paths keep the axis limits.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <random>

#include "pmfbc_motion/design/design_error.hpp"
#include "pmfbc_motion/path/corner_blend.hpp"
#include "pmfbc_motion/path/naive_cam.hpp"
#include "pmfbc_motion/path/trajectory.hpp"
#include "pmfbc_motion/program/part_program.hpp"
#include "xy_path.hpp"

namespace pmfbc_motion {
namespace {

constexpr double kTs = 1e-3;
constexpr double kFeed = 5.0 / 60.0;
constexpr double kRadius = 0.03;
constexpr int kChords = 1885;  // of 0.1 mm

// A CAM post's coordinates: 4 decimals in mm.
Eigen::Vector3d posted(double x, double y, double z = 0.0) {
  const auto r = [](double v) { return std::round(v * 1e7) / 1e7; };
  return Eigen::Vector3d(r(x), r(y), r(z));
}

std::vector<Segment> chordedCircle() {
  std::vector<Segment> out;
  const auto at = [](int i) {
    const double a = 2.0 * M_PI * (i % kChords) / kChords;
    return posted(kRadius * std::cos(a), kRadius * std::sin(a));
  };
  for (int i = 0; i < kChords; ++i) out.push_back(Segment::line(at(i), at(i + 1)));
  return out;
}

PathLimits machine() {
  PathLimits l;  // config/dyna1007.yaml's
  l.axis_velocity = Eigen::Vector3d::Constant(0.12);
  l.axis_acceleration = Eigen::Vector3d::Constant(2.0);
  return l;
}

std::vector<SegmentMode> modes(std::size_t n, PathMode mode, double q = 0.0) {
  return std::vector<SegmentMode>(n, SegmentMode{mode, q, q});
}

// Every sample through the runner (checked against Trajectory::at at 100 %), with three at rest
// before and after.
struct Samples {
  std::vector<Eigen::Vector3d> p;
  std::vector<double> s;
  std::vector<std::size_t> segment;
};
Samples run(const Trajectory& tr,
            const std::function<void(TrajectoryRunner&, std::int64_t)>& before = {},
            bool check_at = false) {
  TrajectoryRunner r(tr);
  Samples out;
  for (int i = 0; i < 3; ++i) out.p.push_back(tr.segments().front().start());
  for (std::int64_t k = 0; k < 10'000'000 && !r.done(); ++k) {
    if (before) before(r, k);
    out.p.push_back(r.next());
    out.s.push_back(r.pathPosition());
    out.segment.push_back(r.segment());
    if (check_at) {
      EXPECT_EQ(out.p.back(), tr.at(k)) << "cycle " << k;
    }
  }
  for (int i = 0; i < 3; ++i) out.p.push_back(out.p.back());
  return out;
}

struct Peaks {
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();      // per axis
  Eigen::Vector3d acceleration = Eigen::Vector3d::Zero();  // per axis
  double jerk = 0.0;                                       // of the position vector
  Eigen::Vector3d axis_jerk = Eigen::Vector3d::Zero();
};
Peaks peaks(const std::vector<Eigen::Vector3d>& p) {
  Peaks out;
  for (std::size_t k = 3; k < p.size(); ++k) {
    out.velocity = out.velocity.cwiseMax((p[k] - p[k - 1]).cwiseAbs() / kTs);
    out.acceleration =
        out.acceleration.cwiseMax((p[k] - 2.0 * p[k - 1] + p[k - 2]).cwiseAbs() / (kTs * kTs));
    const Eigen::Vector3d j =
        (p[k] - 3.0 * p[k - 1] + 3.0 * p[k - 2] - p[k - 3]) / (kTs * kTs * kTs);
    out.jerk = std::max(out.jerk, j.norm());
    out.axis_jerk = out.axis_jerk.cwiseMax(j.cwiseAbs());
  }
  return out;
}

// Sampled rounding of 1e-15 m over Ts^2 is 1e-9 m/s^2: far below the margins below.
void expectAxisLimits(const Peaks& x, const PathLimits& l) {
  for (int i = 0; i < 3; ++i) {
    EXPECT_LE(x.velocity[i], l.axis_velocity[i] * (1.0 + 1e-9)) << "axis " << i;
    EXPECT_LE(x.acceleration[i], l.axis_acceleration[i] * (1.0 + 1e-6)) << "axis " << i;
  }
}

TEST(LookAhead, AnSCurveEndsAtAGivenSpeedWithinItsLimits) {
  const MotionLimits l{0.08, 1.0, 20.0};
  const auto c = SCurve::fromState(0.05, 0.02, 0.0, l, 0.04);
  ASSERT_TRUE(c);
  EXPECT_DOUBLE_EQ(c->endSpeed(), 0.04);
  EXPECT_EQ(c->position(c->duration()), 0.05);
  EXPECT_NEAR(c->velocity(c->duration() - 1e-9), 0.04, 1e-9);
  EXPECT_NEAR(c->peakVelocity(), 0.08, 1e-12) << "cruises at the target";
  EXPECT_LE(c->peakAcceleration(), 1.0 + 1e-12);
  // A speed-up too short for its end speed reaches what the distance allows.
  const auto short_up = SCurve::fromState(1e-4, 0.0, 0.0, l, 0.08);
  ASSERT_TRUE(short_up);
  EXPECT_GT(short_up->endSpeed(), 0.0);
  EXPECT_LT(short_up->endSpeed(), 0.08);
  EXPECT_EQ(short_up->position(short_up->duration()), 1e-4);
  // Slowing from 0.08 to 0 needs more than 0.1 mm: no plan, the caller keeps its own.
  EXPECT_FALSE(SCurve::fromState(1e-4, 0.08, 0.0, l, 0.0));
  EXPECT_THROW(SCurve::fromState(0.05, 0.0, 0.0, l, -1.0), DesignError);
  EXPECT_THROW(SCurve::fromState(0.05, 0.0, 0.0, l, std::nan("")), DesignError);
}

TEST(LookAhead, NaiveCamTakesChordsAsTheirArcAndCollinearLinesAsOne) {
  const std::vector<Segment> circle = chordedCircle();
  const std::vector<PathPiece> pieces =
      mergeNaiveCam(circle, std::vector<double>(circle.size(), 1e-6));
  ASSERT_LE(pieces.size(), 3u);
  std::size_t next = 0;
  for (const PathPiece& p : pieces) {
    EXPECT_EQ(p.first, next);
    next = p.last + 1;
    EXPECT_EQ(p.segment.start(), circle[p.first].start()) << "through the programmed points";
    EXPECT_EQ(p.segment.end(), circle[p.last].end());
    if (p.last - p.first > 10) {
      ASSERT_TRUE(p.segment.isArc());
      EXPECT_NEAR(p.segment.radius(), kRadius, 1e-7);
      EXPECT_TRUE(p.segment.ccw());
    }
  }
  EXPECT_EQ(next, circle.size());
  std::vector<Segment> run;
  for (const PathPiece& p : pieces) run.push_back(p.segment);
  for (const Segment& s : circle) EXPECT_LE(distanceToPath(run, s.end()), 1e-6);
  // Q = 0: nothing merges; below the posted rounding (5e-8 m) the chords stay chords.
  EXPECT_EQ(mergeNaiveCam(circle, std::vector<double>(circle.size(), 0.0)).size(), circle.size());
  EXPECT_GT(mergeNaiveCam(circle, std::vector<double>(circle.size(), 1e-8)).size(), 100u);

  // 1,000 lines of 0.025 mm along one 3-D direction, posted: one line.
  std::vector<Segment> straight;
  const Eigen::Vector3d dir = Eigen::Vector3d(0.6, 0.7, 0.3).normalized();
  for (int i = 0; i < 1000; ++i) {
    const Eigen::Vector3d a = 2.5e-5 * i * dir;
    const Eigen::Vector3d b = 2.5e-5 * (i + 1) * dir;
    straight.push_back(Segment::line(posted(a.x(), a.y(), a.z()), posted(b.x(), b.y(), b.z())));
  }
  const auto one = mergeNaiveCam(straight, std::vector<double>(1000, 1e-6));
  ASSERT_EQ(one.size(), 1u);
  EXPECT_FALSE(one.front().segment.isArc());
  EXPECT_EQ(one.front().segment.end(), straight.back().end());
  // A zig-zag of 0.01 mm: not within 1 um of a line or an arc.
  std::vector<Segment> zigzag;
  for (int i = 0; i < 100; ++i)
    zigzag.push_back(Segment::line(Eigen::Vector3d(1e-4 * i, (i % 2) * 1e-5, 0.0),
                                   Eigen::Vector3d(1e-4 * (i + 1), ((i + 1) % 2) * 1e-5, 0.0)));
  EXPECT_EQ(mergeNaiveCam(zigzag, std::vector<double>(100, 1e-6)).size(), 100u);
  // Back along the same line: not one line.
  const std::vector<Segment> back{
      Segment::line(Eigen::Vector3d::Zero(), Eigen::Vector3d(1e-3, 0, 0)),
      Segment::line(Eigen::Vector3d(1e-3, 0, 0), Eigen::Vector3d(5e-4, 0, 0))};
  EXPECT_EQ(mergeNaiveCam(back, {1e-6, 1e-6}).size(), 2u);
  EXPECT_THROW(mergeNaiveCam(back, {1e-6}), DesignError);
}

TEST(LookAhead, AChordedCircleUnderG64RunsAsFastAndAsSmoothAsTheArc) {
  const std::vector<Segment> chords = chordedCircle();
  const std::vector<double> feeds(chords.size(), kFeed);
  const Trajectory g64(chords, feeds, machine(), kTs, {},
                       modes(chords.size(), PathMode::kContinuous, 1e-6));
  const Trajectory exact(chords, feeds, machine(), kTs);
  const Trajectory g3(
      {Segment::arc(chords.front().start(), Eigen::Vector3d::Zero(), 2.0 * M_PI, true, Plane::kXY)},
      {kFeed}, machine(), kTs);
  EXPECT_LE(g64.duration(), 1.05 * g3.duration());
  EXPECT_GT(exact.duration(), 40.0 * g3.duration()) << "stop and go, as G61.1";
  const Samples x = run(g64, {}, true);
  // Within Q of the chords' vertices, and the chords within their sagitta of the circle.
  const double sagitta = 1e-4 * 1e-4 / (8.0 * kRadius);
  double deviation = 0.0;
  for (const Eigen::Vector3d& p : x.p)
    deviation = std::max(deviation, std::abs(p.norm() - kRadius));
  EXPECT_LE(deviation, 1e-6 + sagitta + 5e-8);
  EXPECT_EQ(x.p.back(), chords.back().end());
  const Peaks smooth = peaks(x.p);
  std::vector<Eigen::Vector3d> arc;
  for (std::int64_t k = -3; k < static_cast<std::int64_t>(g3.cycles()) + 3; ++k)
    arc.push_back(g3.at(k));
  EXPECT_LE(smooth.jerk, peaks(arc).jerk * 1.01) << "no jerkier than the arc";
  expectAxisLimits(smooth, machine());
  for (std::size_t k = 1; k < x.s.size(); ++k) {
    ASSERT_GE(x.s[k], x.s[k - 1]) << "progress never goes back, cycle " << k;
    ASSERT_GE(x.segment[k], x.segment[k - 1]) << "cycle " << k;
  }
  EXPECT_EQ(x.segment.back(), chords.size());
  for (double s = 0.0; s < g64.length(); s += g64.length() / 97.0)
    EXPECT_LE(g64.plannedTimeAt(s), g64.plannedTimeAt(s + g64.length() / 97.0));
  EXPECT_DOUBLE_EQ(g64.plannedTimeAt(g64.length()), g64.duration());
}

// A slot: line, half circle, line, half circle, each joined tangentially.
std::vector<Segment> slot() {
  const double r = 0.01;
  const Eigen::Vector3d a(0.0, 0.0, 0.0), b(0.04, 0.0, 0.0);
  const Segment l1 = Segment::line(a, b);
  const Segment c1 = Segment::arc(b, b + Eigen::Vector3d(0, r, 0), M_PI, true, Plane::kXY);
  const Segment l2 = Segment::line(c1.end(), Eigen::Vector3d(0.0, 2.0 * r, 0.0));
  const Segment c2 = Segment::arc(l2.end(), Eigen::Vector3d(0, r, 0), M_PI, true, Plane::kXY, a);
  return {l1, c1, l2, c2};
}

// A 20 mm circle as a polygon of `sides` lines, once round (6: 60 degree corners, 36: 10 degree).
std::vector<Segment> polygon(int sides) {
  std::vector<Segment> out;
  for (int i = 0; i < sides; ++i) {
    const double a0 = 2.0 * M_PI * i / sides, a1 = 2.0 * M_PI * (i + 1) / sides;
    out.push_back(Segment::line(Eigen::Vector3d(0.02 * std::cos(a0), 0.02 * std::sin(a0), 0.0),
                                Eigen::Vector3d(0.02 * std::cos(a1), 0.02 * std::sin(a1), 0.0)));
  }
  return out;
}

TEST(LookAhead, TangentJointsRunThroughAtTheirSpeedAndCornersStop) {
  const std::vector<Segment> s = slot();
  const std::vector<double> feeds(s.size(), kFeed);
  const Trajectory exact(s, feeds, machine(), kTs);
  const Trajectory path(s, feeds, machine(), kTs, {}, modes(s.size(), PathMode::kExactPath));
  EXPECT_EQ(exact.moves(), 4u);
  EXPECT_LT(path.duration(), exact.duration());
  for (std::size_t i = 1; i < s.size(); ++i) EXPECT_FALSE(path.startsAtRest(i)) << "segment " << i;
  const Samples x = run(path, {}, true);
  // Line to arc: the acceleration steps by v^2 / R <= jerk Ts at the joint, so the position's
  // jerk stays within the tangential jerk and the centripetal change of the S-curve on the arc.
  const Peaks p = peaks(x.p);
  EXPECT_LE(p.jerk, 2.0 * 20.0);
  expectAxisLimits(p, machine());
  // joints(): each one's segment and speed, for the tools that say where a program slows.
  const std::vector<Trajectory::Joint> joints = path.joints();
  ASSERT_EQ(joints.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(joints[i].segment, i);
    EXPECT_NEAR(joints[i].speed, std::sqrt(20.0 * kTs * 0.01), 1e-9) << "a line-arc joint";
    EXPECT_EQ(joints[i].feed, kFeed);
  }
  // The speed through the line-to-arc joint is sqrt(jerk Ts R), not rest.
  double slowest = 1.0;
  for (std::size_t k = 4; k < x.p.size() - 4; ++k)
    if (x.segment[k - 3] == 1 && x.segment[k - 4] == 0)
      slowest = std::min(slowest, (x.p[k] - x.p[k - 1]).norm() / kTs);
  EXPECT_NEAR(slowest, std::sqrt(20.0 * kTs * 0.01), 2e-3);

  // A square: a turn by more than a radian is a stop, under G64 as under G61.1.
  const Eigen::Vector3d c[] = {{0, 0, 0}, {0.01, 0, 0}, {0.01, 0.01, 0}, {0, 0.01, 0}};
  std::vector<Segment> square;
  for (int i = 0; i < 4; ++i) square.push_back(Segment::line(c[i], c[(i + 1) % 4]));
  const Trajectory sq(square, std::vector<double>(4, kFeed), machine(), kTs, {},
                      modes(4, PathMode::kContinuous, 1e-5));
  EXPECT_EQ(sq.stops(), 4u);
  EXPECT_DOUBLE_EQ(sq.duration(),
                   Trajectory(square, std::vector<double>(4, kFeed), machine(), kTs).duration());
  // A turn of 45 degrees slows to jerk Ts^2 / (pi / 4) = 25 um/s (between samples: within 10 %).
  const std::vector<Segment> bent{
      Segment::line(Eigen::Vector3d::Zero(), Eigen::Vector3d(0.01, 0, 0)),
      Segment::line(Eigen::Vector3d(0.01, 0, 0), Eigen::Vector3d(0.02, 0.01, 0))};
  const Samples corner = run(
      Trajectory(bent, {kFeed, kFeed}, machine(), kTs, {}, modes(2, PathMode::kContinuous, 1e-5)));
  double at_corner = 1.0;
  for (std::size_t k = 1; k < corner.p.size(); ++k)
    if ((corner.p[k] - bent[1].start()).norm() < 1e-4)
      at_corner = std::min(at_corner, (corner.p[k] - corner.p[k - 1]).norm() / kTs);
  EXPECT_GT(at_corner, 0.0);
  EXPECT_LE(at_corner, 1.1 * 20.0 * kTs * kTs / (M_PI / 4.0));
  // A turn of 0.01 deg changes the velocity by less than jerk Ts^2 at the feed: run through.
  const Eigen::Vector3d bend(0.02 * std::cos(1.745e-4), 0.02 * std::sin(1.745e-4), 0.0);
  const std::vector<Segment> kink{
      Segment::line(Eigen::Vector3d::Zero(), Eigen::Vector3d(0.02, 0, 0)),
      Segment::line(Eigen::Vector3d(0.02, 0, 0), Eigen::Vector3d(0.02, 0, 0) + bend)};
  const Trajectory through(kink, {kFeed, kFeed}, machine(), kTs, {},
                           modes(2, PathMode::kExactPath));
  EXPECT_EQ(through.stops(), 1u);
  for (const Trajectory::Joint& j : through.joints()) EXPECT_EQ(j.speed, kFeed);
  EXPECT_THROW(
      Trajectory(kink, {kFeed, kFeed}, machine(), kTs, {}, modes(2, PathMode::kContinuous, -1.0)),
      DesignError);
  EXPECT_THROW(
      Trajectory(kink, {kFeed, kFeed}, machine(), kTs, {}, modes(1, PathMode::kContinuous)),
      DesignError);
}

TEST(LookAhead, ACornerBlendGoesOnFromBothLinesWithinItsDeviation) {
  const Eigen::Vector3d corner(0.01, 0.02, 0.0);
  const Eigen::Vector3d in = Eigen::Vector3d(1.0, 0.2, 0.0).normalized();
  const double turn = 0.7;
  const Eigen::Vector3d out(std::cos(std::atan2(in.y(), in.x()) + turn),
                            std::sin(std::atan2(in.y(), in.x()) + turn), 0.0);
  const double reach = CornerBlend::reachFor(1e-5, turn);
  const CornerBlend b(corner, in, out, reach);
  EXPECT_LT((b.start() - (corner - reach * in)).norm(), 1e-15);
  EXPECT_LT((b.end() - (corner + reach * out)).norm(), 1e-15);
  EXPECT_LT((b.tangent(0.0) - in).norm(), 1e-12) << "on from the line before";
  EXPECT_LT((b.tangent(b.length()) - out).norm(), 1e-12) << "into the line after";
  EXPECT_LT(b.curvature(0.0).norm() * reach, 1e-9) << "zero curvature at both ends (G2)";
  EXPECT_LT(b.curvature(b.length()).norm() * reach, 1e-9);
  EXPECT_NEAR((b.closest(corner) - corner).norm(), 1e-5, 1e-10) << "P from the corner";
  // Arc length: 2,000 steps of length() / 2000 are chords of that length (shorter by the chord's
  // (ds k)^2 / 24, below 1e-7 here).
  const double ds = b.length() / 2000.0;
  for (int k = 0; k < 2000; ++k)
    ASSERT_NEAR((b.point((k + 1) * ds) - b.point(k * ds)).norm(), ds, 1e-7 * ds) << "step " << k;
  // closest() against 10^5 samples.
  const Eigen::Vector3d p(0.0101, 0.0203, 0.0);
  double brute = 1.0;
  for (int k = 0; k <= 100000; ++k)
    brute = std::min(brute, (b.point(k * b.length() / 1e5) - p).norm());
  EXPECT_NEAR((b.closest(p) - p).norm(), brute, 1e-12);
  EXPECT_THROW(CornerBlend(corner, in, in, reach), DesignError);
  EXPECT_THROW(CornerBlend(corner, in, -in, reach), DesignError);
  EXPECT_THROW(CornerBlend(corner, in, out, 0.0), DesignError);
}

// A 20 mm circle as a 36-gon: every 10 degree corner blended within P, faster than stopping, the
// tangential jerk and the axis limits on every sample.
TEST(LookAhead, APolygonsCornersAreBlendedWithinP) {
  const std::vector<Segment> gon = polygon(36);
  const std::vector<double> feeds(36, 0.05);
  const double p = 1e-5;
  const Trajectory blended(gon, feeds, machine(), kTs, {}, modes(36, PathMode::kContinuous, p));
  const Trajectory exact(gon, feeds, machine(), kTs);
  std::size_t blends = 0;
  for (const PathPiece& piece : blended.pieces()) blends += piece.segment.isBlend() ? 1 : 0;
  EXPECT_EQ(blends, 35u) << "every corner but the path's end";
  EXPECT_EQ(blended.stops(), 1u);
  EXPECT_LT(blended.duration(), 0.95 * exact.duration());
  const Samples x = run(blended, {}, true);
  double deviation = 0.0;
  for (const Eigen::Vector3d& q : x.p) deviation = std::max(deviation, distanceToPath(gon, q));
  EXPECT_LE(deviation, p * (1.0 + 1e-6));
  EXPECT_GT(deviation, 0.9 * p) << "the blends use their tolerance";
  const Peaks peak = peaks(x.p);
  EXPECT_LE(peak.jerk, 20.0 * 1.01);
  expectAxisLimits(peak, machine());
  EXPECT_EQ(x.p.back(), gon.back().end());
  for (std::size_t k = 1; k < x.s.size(); ++k) {
    ASSERT_GE(x.s[k], x.s[k - 1]) << "cycle " << k;
    ASSERT_GE(x.segment[k], x.segment[k - 1]) << "cycle " << k;
  }
  // Under G61 nothing is blended: each corner slows to jerk Ts^2 / 10 deg, about as slow as a stop.
  const Trajectory path(gon, feeds, machine(), kTs, {}, modes(36, PathMode::kExactPath));
  EXPECT_EQ(path.pieces().size(), 36u);
  EXPECT_GT(path.duration(), 0.99 * exact.duration());
}

// At a corner with an arc the blend leaves and joins each segment with its tangent and curvature
// vector (G2), and its deviation is the farthest any point of it lies from the nearer of the two.
TEST(LookAhead, ABlendAtAnArcGoesOnFromItsCurvatureWithinItsDeviation) {
  const Segment arc = test::arcAlong(Eigen::Vector3d(0.01, 0.0, 0.0), 0.4, 0.005, 1.0, true);
  const std::vector<std::pair<Segment, Segment>> corners = {
      {arc, Segment::line(arc.end(),
                          arc.end() + 0.005 * Eigen::Vector3d(std::cos(1.7), std::sin(1.7), 0.0))},
      {arc,
       test::arcAlong(arc.end(), test::headingAtEnd(arc), 0.003, 1.0, false)},  // S-bend, tangent
      {Segment::line(Eigen::Vector3d::Zero(), Eigen::Vector3d(0.01, 0.0, 0.0)), arc}};
  for (const auto& [a, b] : corners) {
    const double reach = 3e-4;
    const double back = a.length() - reach;
    const CornerBlend c({a.point(back), a.tangent(back), a.curvature(back)},
                        {b.point(reach), b.tangent(reach), b.curvature(reach)}, reach);
    EXPECT_EQ(c.start(), a.point(back));
    EXPECT_EQ(c.end(), b.point(reach));
    EXPECT_LT((c.tangent(0.0) - a.tangent(back)).norm(), 1e-12);
    EXPECT_LT((c.tangent(c.length()) - b.tangent(reach)).norm(), 1e-12);
    EXPECT_LT((c.curvature(0.0) - a.curvature(back)).norm(), 1e-6) << "of 200 or 333 1/m";
    EXPECT_LT((c.curvature(c.length()) - b.curvature(reach)).norm(), 1e-6);
    // Against 20,000 samples: where the nearer segment changes the distance has a kink, which the
    // samples miss by up to their spacing (the distance changes by at most 1 per m along it).
    double brute = 0.0;
    for (int k = 0; k <= 20000; ++k) {
      const Eigen::Vector3d q = c.point(c.length() * k / 2e4);
      brute = std::max(brute, std::min(a.distance(q), b.distance(q)));
    }
    EXPECT_GE(c.deviation(a, b), brute - 1e-15);
    EXPECT_LE(c.deviation(a, b), brute + c.length() / 2e4);
    EXPECT_GT(brute, 1e-7);
  }
  const BlendEnd e{Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitX(), Eigen::Vector3d::Zero()};
  BlendEnd back = e;
  back.tangent = -e.tangent;
  back.point = Eigen::Vector3d(0.001, 0.0, 0.0);
  EXPECT_THROW(CornerBlend(e, back, 1e-4), DesignError) << "a reversal";
  back.tangent = Eigen::Vector3d::UnitY();
  EXPECT_THROW(CornerBlend(e, back, 0.0), DesignError);
  back.curvature = Eigen::Vector3d(std::nan(""), 0.0, 0.0);
  EXPECT_THROW(CornerBlend(e, back, 1e-4), DesignError);
}

// A contour as CAM posts it: lines meeting arcs at corners, arcs meeting arcs at corners and in
// S-bends (tangent, the curvature reverses), six times round. Under G64 P every such joint is
// blended within P (the deviation from the programmed path on every sample), faster than G61, the
// tangential jerk, the axis limits and a jerk per axis on every sample, exactly on the end.
TEST(LookAhead, CornersWithArcsAreBlendedWithinP) {
  std::vector<Segment> path;
  Eigen::Vector3d at = Eigen::Vector3d::Zero();
  double h = 0.0;
  const auto add = [&](const Segment& s) {
    path.push_back(s);
    at = s.end();
    h = test::headingAtEnd(s);
  };
  for (int i = 0; i < 6; ++i) {
    add(Segment::line(at, at + 0.004 * test::direction(h + 0.1)));
    add(test::arcAlong(at, h + 0.1, 0.008, 0.5, true));   // a corner into an arc
    add(test::arcAlong(at, h, 0.004, 0.4, false));        // an S-bend
    add(test::arcAlong(at, h - 0.08, 0.006, 0.6, true));  // an arc-arc corner
  }
  const std::vector<double> feeds(path.size(), kFeed);
  const double p = 1e-5;
  PathLimits l = machine();
  l.axis_jerk = Eigen::Vector3d::Constant(100.0);
  const Trajectory blended(path, feeds, l, kTs, {}, modes(path.size(), PathMode::kContinuous, p));
  const Trajectory exact_path(path, feeds, l, kTs, {}, modes(path.size(), PathMode::kExactPath));
  std::size_t blends = 0;
  for (const PathPiece& piece : blended.pieces()) blends += piece.segment.isBlend() ? 1 : 0;
  EXPECT_EQ(blends, path.size() - 1) << "every joint but the path's end";
  EXPECT_EQ(blended.stops(), 1u);
  EXPECT_LT(blended.duration(), 0.9 * exact_path.duration());
  const Samples x = run(blended, {}, true);
  double deviation = 0.0;
  for (const Eigen::Vector3d& q : x.p) deviation = std::max(deviation, distanceToPath(path, q));
  EXPECT_LE(deviation, p * (1.0 + 1e-6));
  EXPECT_GT(deviation, 0.5 * p) << "the blends use their tolerance";
  const Peaks peak = peaks(x.p);
  EXPECT_LE(peak.jerk, 20.0 * 1.01);
  expectAxisLimits(peak, l);
  for (int i = 0; i < 3; ++i) EXPECT_LE(peak.axis_jerk[i], 100.0 * (1.0 + 1e-6)) << "axis " << i;
  EXPECT_EQ(x.p.back(), path.back().end());
  for (std::size_t k = 1; k < x.s.size(); ++k) {
    ASSERT_GE(x.s[k], x.s[k - 1]) << "cycle " << k;
    ASSERT_GE(x.segment[k], x.segment[k - 1]) << "cycle " << k;
  }
}

TEST(LookAhead, OverridesAndAFeedHoldOnAContinuousPathKeepTheLimitsAndEndOnTheEnd) {
  const std::vector<Segment> chords = chordedCircle();
  for (const Trajectory& tr :
       {Trajectory(chords, std::vector<double>(chords.size(), kFeed), machine(), kTs, {},
                   modes(chords.size(), PathMode::kContinuous, 1e-6)),
        Trajectory(slot(), std::vector<double>(4, kFeed), machine(), kTs, {},
                   modes(4, PathMode::kExactPath)),
        Trajectory(polygon(6), std::vector<double>(6, kFeed), machine(), kTs, {},
                   modes(6, PathMode::kContinuous, 1e-4))}) {
    const std::int64_t n = static_cast<std::int64_t>(tr.cycles());
    std::int64_t held_from = -1;
    const Samples x = run(tr, [&](TrajectoryRunner& r, std::int64_t k) {
      if (k == n / 8) r.setOverride(1.5);
      if (k == n / 4) r.setOverride(0.3);
      if (k == n / 3) r.setOverride(0.0);
      if (k == n / 3 + 900) r.setOverride(1.2);
      if (k == n / 3 + 1000) r.setOverride(1.0);
      if (k == n / 3 + 899) held_from = k;
    });
    ASSERT_GT(held_from, 0);
    EXPECT_EQ(x.p[static_cast<std::size_t>(held_from + 3)],
              x.p[static_cast<std::size_t>(held_from + 3 - 400)])
        << "at rest in the hold";
    EXPECT_EQ(x.p.back(), tr.segments().back().end());
    expectAxisLimits(peaks(x.p), machine());
    for (std::size_t k = 1; k < x.s.size(); ++k) ASSERT_GE(x.s[k], x.s[k - 1]) << "cycle " << k;
  }
}

TEST(LookAhead, PausesOnlyWhereThePathStops) {
  const std::vector<Segment> chords = chordedCircle();
  const Trajectory tr(chords, std::vector<double>(chords.size(), kFeed), machine(), kTs, {},
                      modes(chords.size(), PathMode::kContinuous, 1e-6));
  TrajectoryRunner r(tr);
  EXPECT_TRUE(tr.startsAtRest(0));
  EXPECT_FALSE(tr.startsAtRest(500)) << "inside a merged arc";
  EXPECT_THROW(r.pauseBefore(500), DesignError);
  r.pauseBefore(0);
  EXPECT_TRUE(r.paused());
}

// Random chains of lines and arcs, tangent or turning by up to 3 degrees, under random modes and
// overrides (every other one with a jerk per axis): every sample within the axis limits and within
// P and Q of the programmed path, progress monotone, exactly on the end.
TEST(LookAhead, RandomPathsKeepTheAxisLimitsAndEndOnTheEnd) {
  std::mt19937 rng(26);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int trial = 0; trial < 12; ++trial) {
    SCOPED_TRACE("trial " + std::to_string(trial));
    std::vector<Segment> segs;
    std::vector<SegmentMode> m;
    Eigen::Vector3d at = Eigen::Vector3d::Zero();
    double heading = 0.0;
    for (int i = 0; i < 40; ++i) {
      if (u(rng) < 0.3) heading += (u(rng) - 0.5) * 0.1;  // a small corner
      const Eigen::Vector3d t(std::cos(heading), std::sin(heading), 0.0);
      if (u(rng) < 0.5) {
        const double len = 1e-4 + 3e-3 * u(rng) * u(rng);
        segs.push_back(Segment::line(at, at + len * t));
      } else {
        const bool ccw = u(rng) < 0.5;
        const double r = 2e-3 + 0.02 * u(rng);
        const Eigen::Vector3d n(-t.y(), t.x(), 0.0);
        const double sweep = 0.1 + 2.0 * u(rng);
        segs.push_back(Segment::arc(at, at + (ccw ? r : -r) * n, sweep, ccw, Plane::kXY));
        heading += ccw ? sweep : -sweep;
      }
      at = segs.back().end();
      heading = std::atan2(segs.back().tangent(segs.back().length()).y(),
                           segs.back().tangent(segs.back().length()).x());
      const double pick = u(rng);
      m.push_back(SegmentMode{pick < 0.2   ? PathMode::kExactStop
                              : pick < 0.5 ? PathMode::kExactPath
                                           : PathMode::kContinuous,
                              1e-5, u(rng) < 0.5 ? 1e-6 : 0.0});
    }
    std::vector<double> feeds;
    for (std::size_t i = 0; i < segs.size(); ++i)
      feeds.push_back(u(rng) < 0.8 ? kFeed : 0.5 * kFeed);
    PathLimits l = machine();
    if (trial % 2 == 1) l.axis_jerk = Eigen::Vector3d::Constant(16.0);  // every other trial
    const Trajectory tr(segs, feeds, l, kTs, {}, m);
    const std::int64_t n = static_cast<std::int64_t>(tr.cycles());
    std::vector<std::pair<std::int64_t, double>> changes;
    for (int c = 0; c < 4; ++c)
      changes.emplace_back(static_cast<std::int64_t>(u(rng) * n), 1.5 * u(rng));
    changes.emplace_back(n, 1.0);
    const Samples x = run(tr, [&](TrajectoryRunner& r, std::int64_t k) {
      for (const auto& [when, scale] : changes)
        if (k == when) r.setOverride(scale);
    });
    EXPECT_EQ(x.p.back(), segs.back().end());
    double deviation = 0.0;
    for (const Eigen::Vector3d& q : x.p) deviation = std::max(deviation, distanceToPath(segs, q));
    EXPECT_LE(deviation, (1e-5 + 1e-6) * (1.0 + 1e-6)) << "within P and Q of the program";
    const Peaks p = peaks(x.p);
    expectAxisLimits(p, l);
    if (trial % 2 == 1) {
      for (int i = 0; i < 3; ++i) EXPECT_LE(p.axis_jerk[i], 16.0 * (1.0 + 1e-6)) << "axis " << i;
    }
    for (std::size_t k = 1; k < x.s.size(); ++k) {
      ASSERT_GE(x.s[k], x.s[k - 1]) << "cycle " << k;
      ASSERT_GE(x.segment[k], x.segment[k - 1]) << "cycle " << k;
    }
  }
}

// With a jerk per axis (16 m/s^3: 8 along a segment, 4 each for a joint's steps) no axis's jerk
// exceeds it on any sample: on the chord circle, the slot, the 36-gon and a hexagon, under
// overrides and a feed hold too (without the caps some axis sees more).
TEST(LookAhead, AJerkPerAxisHoldsOnEverySample) {
  PathLimits l = machine();
  l.axis_jerk = Eigen::Vector3d::Constant(16.0);
  const std::vector<Segment> gon = polygon(36);
  struct Path {
    std::vector<Segment> segments;
    PathMode mode;
    double tolerance;
  };
  const std::vector<Path> paths{{chordedCircle(), PathMode::kContinuous, 1e-6},
                                {slot(), PathMode::kExactPath, 0.0},
                                {gon, PathMode::kContinuous, 1e-5},
                                {polygon(6), PathMode::kContinuous, 1e-4}};
  double unbounded = 0.0;  // the largest axis jerk without the caps
  for (const Path& path : paths) {
    const std::size_t n = path.segments.size();
    const std::vector<double> feeds(n, kFeed);
    const Trajectory tr(path.segments, feeds, l, kTs, {}, modes(n, path.mode, path.tolerance));
    const Trajectory free(path.segments, feeds, machine(), kTs, {},
                          modes(n, path.mode, path.tolerance));
    unbounded = std::max(unbounded, peaks(run(free).p).axis_jerk.maxCoeff());
    const std::int64_t cycles = static_cast<std::int64_t>(tr.cycles());
    for (const bool overrides : {false, true}) {
      const Samples x = run(tr, [&](TrajectoryRunner& r, std::int64_t k) {
        if (!overrides) return;
        if (k == cycles / 5) r.setOverride(1.5);
        if (k == cycles / 3) r.setOverride(0.4);
        if (k == cycles / 2) r.setOverride(0.0);
        if (k == cycles / 2 + 600) r.setOverride(1.0);
      });
      const Peaks p = peaks(x.p);
      for (int i = 0; i < 3; ++i)
        EXPECT_LE(p.axis_jerk[i], 16.0 * (1.0 + 1e-6)) << n << " segments, axis " << i;
      expectAxisLimits(p, l);
      EXPECT_EQ(x.p.back(), path.segments.back().end());
    }
  }
  EXPECT_GT(unbounded, 16.0) << "without them an axis sees more";
}

// Through the interpreter: G64 P blends the chords, and a spindle word between moves stops there.
TEST(LookAhead, AProgramsPathModesAndEventsReachThePlanner) {
  std::string text = "G21 G17 G64 P0.001\nG1 X30 Y0 F5000\n";
  for (int i = 1; i <= kChords; ++i) {
    char line[96];
    const double a = 2.0 * M_PI * i / kChords;
    std::snprintf(line, sizeof line, "X%.4f Y%.4f\n", 30.0 * std::cos(a), 30.0 * std::sin(a));
    text += line;
    if (i == 1000) text += "M3 S1000\n";
  }
  text += "M2\n";
  InterpreterOptions interpreter;
  interpreter.interpreter = PMFBC_RS274;
  ProgramOptions options;
  options.start = Eigen::Vector3d(kRadius, 0.0, 0.0);
  const ProgramPath path = programPath(interpretProgram(text, options, interpreter));
  ASSERT_EQ(path.segments.size(), static_cast<std::size_t>(kChords));
  EXPECT_EQ(path.modes.front().path, PathMode::kContinuous);
  EXPECT_NEAR(path.modes.front().naivecam_tolerance, 1e-6, 1e-18) << "Q is P when not given";
  const Trajectory tr(path.segments, path.feeds, machine(), kTs, path.dwells, path.modes);
  EXPECT_TRUE(tr.startsAtRest(1000)) << "the spindle word acts at rest";
  EXPECT_FALSE(tr.startsAtRest(999));
  const Trajectory g3({Segment::arc(path.segments.front().start(), Eigen::Vector3d::Zero(),
                                    2.0 * M_PI, true, Plane::kXY)},
                      {kFeed}, machine(), kTs);
  EXPECT_LE(tr.duration(), 1.1 * g3.duration());
}

}  // namespace
}  // namespace pmfbc_motion
