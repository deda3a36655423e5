// The G-code subset: moves, modal state and units, and malformed programs rejected with the line
// and column (and nothing returned).
#include <gtest/gtest.h>

#include <cmath>

#include "pmfbc_motion/path/gcode.hpp"
#include "pmfbc_motion/path/trajectory.hpp"
#include "trajectory_check.hpp"

namespace pmfbc_motion {
namespace {

TEST(Gcode, LinesArcsPlanesUnitsAndModes) {
  const std::string program =
      "N10 G21 G90 G17 (mm, absolute, XY)\n"
      "G0 X30 Y0\n"
      "G3 X30 Y0 I-30 J0 F5000 ; full circle, counter-clockwise\n"
      "G1 X40 F600\n"
      "G2 X50 Y-10 R10        ; quarter circle, clockwise, radius form\n"
      "G91 G1 Y-5\n"
      "G90 G18 G3 Z10 X40 R10 ; ZX plane\n"
      "G20 G1 X2              ; inch\n";
  const std::vector<GcodeMove> m = parseGcode(program);
  ASSERT_EQ(m.size(), 7u);
  EXPECT_TRUE(m[0].rapid);
  EXPECT_LT((m[0].segment.end() - Eigen::Vector3d(0.03, 0, 0)).norm(), 1e-15);
  EXPECT_TRUE(m[1].segment.isArc());
  EXPECT_NEAR(m[1].segment.length(), 2.0 * M_PI * 0.03, 1e-12) << "end == start: a full circle";
  EXPECT_NEAR(m[1].feed, 5.0 / 60.0, 1e-15);
  EXPECT_NEAR(m[1].segment.point(m[1].segment.length() / 4.0).y(), 0.03, 1e-12)
      << "G3 is counter-clockwise";
  EXPECT_NEAR(m[2].feed, 0.6 / 60.0, 1e-15);
  EXPECT_NEAR(m[3].segment.length(), M_PI / 2.0 * 0.01, 1e-12);
  EXPECT_LT((m[3].segment.center() - Eigen::Vector3d(0.04, -0.01, 0)).norm(), 1e-12)
      << "R > 0: the short arc";
  EXPECT_LT((m[4].segment.end() - Eigen::Vector3d(0.05, -0.015, 0)).norm(), 1e-15)
      << "G91 incremental";
  EXPECT_EQ(m[4].line, 6);
  EXPECT_LT((m[5].segment.end() - Eigen::Vector3d(0.04, -0.015, 0.01)).norm(), 1e-12);
  EXPECT_LT((m[6].segment.end() - Eigen::Vector3d(2 * 0.0254, -0.015, 0.01)).norm(), 1e-15)
      << "G20 inch";
  EXPECT_NEAR(m[6].feed, 0.6 / 60.0, 1e-15) << "an F keeps the speed it was given in (mm/min here)";
}

// A program with lines and arcs, sampled at 1 kHz: limits on every sample, at rest on the
// programmed points at the end.
TEST(Gcode, AProgramRunsWithinTheLimits) {
  const std::vector<GcodeMove> m =
      parseGcode("G1 X10 F3000\nG3 X20 Y10 I0 J10\nG1 Y20\nG2 X10 Y30 R-10\nG1 X0 Y0\n");
  std::vector<Segment> segs;
  std::vector<double> feeds;
  for (const GcodeMove& g : m) {
    segs.push_back(g.segment);
    feeds.push_back(g.feed);
  }
  const MotionLimits l{0.05, 1.0, 20.0};
  const Trajectory tr(segs, l, 1e-3, feeds);
  // Tangential speed, acceleration and jerk on every sample (the feed F3000 = 0.05 m/s).
  const test::Samples x = test::sample(tr);
  test::expectWithinLimits(x, test::Bounds{0.05, 1.0, 20.0, PathLimits{}}, 1e-3);
  EXPECT_EQ((x.p.back() - Eigen::Vector3d::Zero()).norm(), 0.0);
  for (const Segment& s : segs) EXPECT_LT(tr.distance(s.end()), 1e-15);
}

void expectError(const std::string& program, int line, int column, const std::string& part) {
  try {
    parseGcode(program);
    FAIL() << "accepted: " << program;
  } catch (const GcodeError& e) {
    EXPECT_EQ(e.line(), line) << e.what();
    EXPECT_EQ(e.column(), column) << e.what();
    EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
  }
}

TEST(Gcode, MalformedProgramsNameLineAndColumn) {
  expectError("G1 X1 F100\nG1 Q5\n", 2, 4, "unknown word 'Q'");
  expectError("G1 X F100\n", 1, 4, "expected a number after 'X'");
  expectError("G1 X10 F100\nG2 X20 Y5 I5 J0\n", 2, 1, "inconsistent arc");
  expectError("G1 X10 F0\n", 1, 8, "F must be > 0");
  expectError("G1 X10\n", 1, 1, "without a feed rate");
  expectError("F100\nG2 X10 Y10\n", 2, 1, "arc without a centre");
  expectError("G5 X1\n", 1, 1, "unsupported G code G5");
  expectError("G1 X1 F100 (no end\n", 1, 12, "not closed");
  expectError("X10\n", 1, 1, "without a motion mode");
  expectError("F100\nG2 X100 Y0 R10\n", 2, 1, "smaller than half");
  expectError("F100\nG1 X1 R5\n", 2, 1, "straight move");
  expectError("F3G3I3e213", 1, 5, "out of range");  // found by fuzz_gcode
}

}  // namespace
}  // namespace pmfbc_motion
