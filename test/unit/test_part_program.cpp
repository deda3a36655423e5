// Part programs through LinuxCNC's interpreter (the pmfbc_rs274 helper): moves, modal state and
// units; the language LinuxCNC users write (parameters, o-word subroutines and loops, canned
// cycles, work offsets, cutter compensation and tool length offsets from a tool table, inverse-time
// feed); the events between moves; CAM arcs rounded to four decimals; the cell's axes; and the
// errors, each with its line and the interpreter's own text.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "pmfbc_motion/path/trajectory.hpp"
#include "pmfbc_motion/program/part_program.hpp"
#include "test_support.hpp"
#include "trajectory_check.hpp"

namespace pmfbc_motion {
namespace {

InterpreterOptions helper() {
  InterpreterOptions o;
  o.interpreter = PMFBC_RS274;
  o.timeout = 20.0;
  return o;
}

PartProgram run(const std::string& program, ProgramOptions options = {},
                InterpreterOptions interpreter = helper()) {
  return interpretProgram(program, options, interpreter);
}

// The error's text, or a test failure when the program was accepted.
std::string refusal(const std::string& program, ProgramOptions options = {},
                    InterpreterOptions interpreter = helper(), int* line = nullptr) {
  try {
    run(program, options, interpreter);
  } catch (const ProgramError& e) {
    if (line) *line = e.line();
    return e.what();
  }
  ADD_FAILURE() << "accepted: " << program;
  return "";
}

bool has(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

TEST(PartProgram, LinesArcsPlanesUnitsAndModes) {
  const std::string program =
      "N10 G21 G90 G17 (mm, absolute, XY)\n"
      "G0 X30 Y0\n"
      "G3 X30 Y0 I-30 J0 F5000 ; full circle, counter-clockwise\n"
      "G1 X40 F600\n"
      "G2 X50 Y-10 R10        ; quarter circle, clockwise, radius form\n"
      "G91 G1 Y-5\n"
      "G90 G18 G3 Z10 X40 R10 ; ZX plane\n"
      "G20 G1 X2              ; inch\n"
      "M2\n";
  const PartProgram p = run(program);
  const std::vector<ProgramMove>& m = p.moves;
  ASSERT_EQ(m.size(), 7u);
  EXPECT_TRUE(m[0].rapid);
  EXPECT_LT((m[0].segment.end() - Eigen::Vector3d(0.03, 0, 0)).norm(), 1e-15);
  EXPECT_TRUE(m[1].segment.isArc());
  EXPECT_NEAR(m[1].segment.length(), 2.0 * M_PI * 0.03, 1e-12) << "end == start: a full circle";
  EXPECT_NEAR(m[1].feed, 5.0 / 60.0, 1e-15);
  EXPECT_NEAR(m[1].segment.point(m[1].segment.length() / 4.0).y(), 0.03, 1e-12)
      << "G3 is counter-clockwise";
  EXPECT_EQ(m[1].line, 3);
  EXPECT_NEAR(m[2].feed, 0.6 / 60.0, 1e-15);
  EXPECT_NEAR(m[3].segment.length(), M_PI / 2.0 * 0.01, 1e-12);
  EXPECT_LT((m[3].segment.center() - Eigen::Vector3d(0.04, -0.01, 0)).norm(), 1e-12)
      << "R > 0: the short arc";
  EXPECT_LT((m[4].segment.end() - Eigen::Vector3d(0.05, -0.015, 0)).norm(), 1e-15)
      << "G91 incremental";
  EXPECT_EQ(m[4].line, 6);
  EXPECT_EQ(m[5].segment.plane(), Plane::kZX);
  EXPECT_LT((m[5].segment.end() - Eigen::Vector3d(0.04, -0.015, 0.01)).norm(), 1e-12);
  EXPECT_LT((m[6].segment.end() - Eigen::Vector3d(2 * 0.0254, -0.015, 0.01)).norm(), 1e-15)
      << "G20 inch";
  EXPECT_NEAR(m[6].feed, 600 * 0.0254 / 60.0, 1e-15)
      << "LinuxCNC reads F in the units in force: 600 inch/min after G20";
  ASSERT_EQ(p.events.size(), 2u);  // M2 stops the spindle, then ends
  EXPECT_EQ(p.events.back().kind, ProgramEvent::kEnd);
  EXPECT_EQ(p.events.back().line, 9);
  EXPECT_EQ(p.events.back().before_move, 7u);
}

// The machine config's path mode holds until the program sets one; G64 without P takes the
// config's tolerance; G64 P and G61 are the program's own.
TEST(PartProgram, TheConfigsPathModeHoldsUntilTheProgramSetsOne) {
  ProgramOptions options;
  options.path_mode = SegmentMode{PathMode::kContinuous, 1e-5, 1e-5};
  const PartProgram p =
      run("G21 G1 X1 F100\nG61\nG1 X2\nG64\nG1 X3\nG64 P0.002\nG1 X4\nM2\n", options);
  ASSERT_EQ(p.moves.size(), 4u);
  EXPECT_EQ(p.moves[0].mode, PathMode::kContinuous);
  EXPECT_EQ(p.moves[0].tolerance, 1e-5);
  EXPECT_EQ(p.moves[1].mode, PathMode::kExactPath);
  EXPECT_EQ(p.moves[2].mode, PathMode::kContinuous);
  EXPECT_EQ(p.moves[2].tolerance, 1e-5) << "G64 without P: the config's";
  EXPECT_EQ(p.moves[2].naivecam_tolerance, 1e-5);
  EXPECT_NEAR(p.moves[3].tolerance, 2e-6, 1e-18) << "G64 P: the program's";
  EXPECT_EQ(run("G21 G1 X1 F100\nM2\n").moves[0].mode, PathMode::kExactStop) << "the default";
  options.path_mode.tolerance = -1.0;
  EXPECT_NE(refusal("G21 G1 X1 F100\nM2\n", options).find("default path tolerance"),
            std::string::npos);
}

// What LinuxCNC users write: parameters, subroutines, loops, work offsets, canned cycles.
TEST(PartProgram, TheLanguageLinuxcncUsersWrite) {
  const std::string program =
      "%\n"
      "G21 G17 G90 G64 P0.01 Q0.005\n"
      "#<depth> = -1.5\n"
      "o100 sub\n"
      "  G1 X[#1] Y0\n"
      "  G2 X0 Y[-#1] I[-#1] J0\n"
      "o100 endsub\n"
      "G0 X0 Y0 Z5\n"
      "F1000\n"
      "G1 Z#<depth>\n"
      "o100 call [10]\n"  // line 11
      "#2 = 0\n"
      "o200 while [#2 LT 3]\n"
      "  G1 X[#2 * 2 + 2] F[500 + #2 * 100]\n"
      "  #2 = [#2 + 1]\n"
      "o200 endwhile\n"
      "G10 L2 P1 X100 Y50\n"  // line 17: G54 moves to (100, 50)
      "G0 X0 Y0\n"
      "G81 X5 Y5 Z-2 R1 F200\n"  // line 19: a drilling cycle
      "G80\n"
      "%\n";
  const PartProgram p = run(program);
  const std::vector<ProgramMove>& m = p.moves;
  ASSERT_GE(m.size(), 10u);
  // The subroutine's line and arc, with #1 = 10.
  EXPECT_EQ(m[2].line, 5);
  EXPECT_LT((m[2].segment.end() - Eigen::Vector3d(0.01, 0.0, -0.0015)).norm(), 1e-15);
  EXPECT_TRUE(m[3].segment.isArc());
  EXPECT_LT((m[3].segment.end() - Eigen::Vector3d(0.0, -0.01, -0.0015)).norm(), 1e-15);
  EXPECT_FALSE(m[3].segment.ccw());
  EXPECT_EQ(m[3].mode, PathMode::kContinuous);
  EXPECT_NEAR(m[3].tolerance, 1e-5, 1e-18);
  EXPECT_NEAR(m[3].naivecam_tolerance, 5e-6, 1e-18);
  // The loop: three lines, the feed changing with #2.
  for (int i = 0; i < 3; ++i) {
    const ProgramMove& l = m[4 + static_cast<std::size_t>(i)];
    EXPECT_EQ(l.line, 14);
    EXPECT_NEAR(l.segment.end().x(), 0.002 * i + 0.002, 1e-15);
    EXPECT_NEAR(l.feed, (0.5 + 0.1 * i) / 60.0, 1e-15);
  }
  // G54 at (100, 50) mm: G0 X0 Y0 goes there in machine coordinates.
  EXPECT_EQ(m[7].line, 18);
  EXPECT_LT((m[7].segment.end() - Eigen::Vector3d(0.1, 0.05, -0.0015)).norm(), 1e-15);
  // G81: rapid over the hole, down to R, feed to Z-2, rapid back (G98: to the start height).
  std::vector<const ProgramMove*> drill;
  for (const ProgramMove& d : m)
    if (d.line == 19) drill.push_back(&d);
  ASSERT_GE(drill.size(), 3u);
  bool fed_to_bottom = false;
  for (const ProgramMove* d : drill)
    fed_to_bottom = fed_to_bottom || (!d->rapid && std::abs(d->segment.end().z() + 0.002) < 1e-15 &&
                                      std::abs(d->segment.end().x() - 0.105) < 1e-15);
  EXPECT_TRUE(fed_to_bottom) << "G81 feeds to Z-2 at X5 of G54";
  EXPECT_NEAR(drill.back()->segment.end().z(), 0.001, 1e-15)
      << "and returns to R (started below it)";
}

std::string toolTable() {
  const std::string path = ::testing::TempDir() + "pmfbc_tools.tbl";
  std::ofstream(path) << "T1 P1 D6.0 Z25.0 ; 6 mm end mill\nT2 P2 D3.0 Z-10.0\n";
  return path;
}

TEST(PartProgram, ToolLengthOffsetsAndCutterCompensationFromATable) {
  InterpreterOptions interpreter = helper();
  interpreter.tool_table = toolTable();
  const PartProgram p =
      run("G21 G90\nT1 M6\nG43 H1\nG1 X0 Y0 Z0 F100\n"  // line 4: Z0 with 25 mm of tool
          "G41 D1\nG1 X10 Y0\nG1 X10 Y10\nG40\nG1 X20\nM2\n",
          {}, interpreter);
  ASSERT_GE(p.moves.size(), 3u);
  EXPECT_NEAR(p.moves[0].segment.end().z(), 0.025, 1e-15) << "G43 H1: Z 25 mm";
  // Cutter compensation left of the path, radius 3 mm: the X10 line runs at Y +3.
  bool offset_line = false;
  for (const ProgramMove& m : p.moves)
    offset_line = offset_line || (m.line == 6 && std::abs(m.segment.end().y() - 0.003) < 1e-12);
  EXPECT_TRUE(offset_line) << "G41 D1: the X10 line 3 mm to the left";
  bool tool_event = false;
  for (const ProgramEvent& e : p.events)
    tool_event = tool_event || (e.kind == "tool" && e.line == 2);
  EXPECT_TRUE(tool_event);
}

TEST(PartProgram, G92OffsetsAndG28Home) {
  const PartProgram p = run("G21 G90 F600\nG1 X1\nG92 X0 Y0\nG1 X1\nG92.1\nG28\nM2\n");
  ASSERT_GE(p.moves.size(), 3u);
  EXPECT_EQ(p.moves[1].line, 4);
  EXPECT_NEAR(p.moves[1].segment.end().x(), 0.002, 1e-15) << "X1 of the G92 frame set at X1";
  EXPECT_TRUE(p.moves.back().rapid);
  EXPECT_EQ(p.moves.back().line, 6);
  EXPECT_LT(p.moves.back().segment.end().norm(), 1e-15) << "G28: home (parameters 5161-: 0)";
}

TEST(PartProgram, InverseTimeFeedAndTurns) {
  const PartProgram p = run("G21 G1 X10 F600\nG93 G1 X20 F12\nG94 G3 X10 Y0 I-5 J0 P2 F300\n");
  ASSERT_EQ(p.moves.size(), 4u);
  EXPECT_NEAR(p.moves[1].feed, 0.01 * 12 / 60.0, 1e-15) << "G93: 10 mm in 1/12 min";
  // G3 P2: a full turn, then the half turn to the end.
  EXPECT_NEAR(p.moves[2].segment.sweep(), 2.0 * M_PI, 1e-12);
  EXPECT_NEAR(p.moves[3].segment.sweep(), M_PI, 1e-12);
  EXPECT_EQ(p.moves[3].segment.end(), Eigen::Vector3d(0.01, 0.0, 0.0));
}

// Arcs from CAM output, their end points rounded to four decimals: the interpreter accepts them;
// each runs exactly from its start to its programmed end.
TEST(PartProgram, RoundedCamArcsEndOnTheProgrammedPoint) {
  std::ostringstream prog;
  prog.setf(std::ios::fixed);
  prog.precision(4);
  prog << "G21 G90 G17 F1000\nG0 X10 Y0\n";
  double a0 = 0.0;
  for (int i = 1; i <= 37; ++i) {
    const double a = i * 2.0 * M_PI / 37.0;
    const double x = 10.0 * std::cos(a), y = 10.0 * std::sin(a);
    prog << "G3 X" << x << " Y" << y << " I" << -10.0 * std::cos(a0) << " J" << -10.0 * std::sin(a0)
         << "\n";
    a0 = a;
  }
  const PartProgram p = run(prog.str());
  ASSERT_EQ(p.moves.size(), 38u);
  for (std::size_t i = 1; i + 1 < p.moves.size(); ++i) {
    EXPECT_LT((p.moves[i].segment.end() - p.moves[i + 1].segment.start()).norm(), 1e-15);
    EXPECT_NEAR(p.moves[i].segment.radius(), 0.01, 2e-7) << "line " << p.moves[i].line;
  }
  EXPECT_LT((p.moves.back().segment.end() - Eigen::Vector3d(0.01, 0.0, 0.0)).norm(), 1e-15);
}

TEST(PartProgram, EventsBetweenTheMoves) {
  const PartProgram p =
      run("G21 F1000\nS12000 M3\nM8\nG1 X1\nG4 P0.5\nM0\nG1 X2\nM1\n(MSG, half way)\nM64 P3\nM5 "
          "M9\nM30\n");
  std::vector<std::string> kinds;
  for (const ProgramEvent& e : p.events) kinds.push_back(e.kind);
  const auto find = [&](const std::string& k) {
    for (const ProgramEvent& e : p.events)
      if (e.kind == k) return e;
    ADD_FAILURE() << "no " << k << " event";
    return ProgramEvent{};
  };
  EXPECT_EQ(find("spindle").line, 2);
  EXPECT_EQ(find("spindle").before_move, 0u);
  EXPECT_TRUE(has(find("spindle").text, "S12000"));
  EXPECT_EQ(find("coolant").line, 3);
  const ProgramEvent dwell = find(ProgramEvent::kDwell);
  EXPECT_EQ(dwell.seconds, 0.5);
  EXPECT_EQ(dwell.before_move, 1u);
  EXPECT_EQ(find(ProgramEvent::kPause).line, 6);
  EXPECT_EQ(find(ProgramEvent::kPause).before_move, 1u);
  EXPECT_EQ(find(ProgramEvent::kOptionalPause).before_move, 2u);
  EXPECT_EQ(find("message").text, "half way");
  EXPECT_EQ(find("output").line, 10);
  EXPECT_EQ(find(ProgramEvent::kEnd).line, 12);
  // As a Trajectory takes it: the dwell before the second move.
  const ProgramPath path = programPath(p);
  ASSERT_EQ(path.segments.size(), 2u);
  EXPECT_EQ(path.feeds, (std::vector<double>{1.0 / 60.0, 1.0 / 60.0}));
  EXPECT_EQ(path.dwells, (std::vector<double>{0.0, 0.5, 0.0}));
}

TEST(PartProgram, TheCellsAxes) {
  ProgramOptions two;
  two.axes = 2;
  int line = 0;
  std::string why = refusal("G21 F100\nG1 X1\nG0 Z5\nG1 X2\n", two, helper(), &line);
  EXPECT_EQ(line, 3) << why;
  EXPECT_TRUE(has(why, "moves Z, which this cell (axes X Y) does not have")) << why;
  two.ignore_axes = "z";
  const PartProgram p = run("G21 F100\nG1 X1\nG0 Z5\nG1 X2 Z-1\n", two);
  ASSERT_EQ(p.moves.size(), 2u) << "the Z move left out";
  EXPECT_EQ(p.moves[1].segment.end(), Eigen::Vector3d(0.002, 0, 0));
  why = refusal("G21 F100\nG1 X1 A90\n", {}, helper(), &line);
  EXPECT_EQ(line, 2);
  EXPECT_TRUE(has(why, "moves A")) << why;
  two.ignore_axes = "Q";
  EXPECT_TRUE(has(refusal("G1 X1 F1\n", two), "ignore_axes: 'Q' is not an axis letter"));
}

TEST(PartProgram, ErrorsNameTheLineAndSayWhatTheInterpreterSays) {
  int line = 0;
  std::string why = refusal("G21 F100\nG1 X10 Y3\nG3 X0 Y0 I-5 J0\n", {}, helper(), &line);
  EXPECT_EQ(line, 3) << why;
  EXPECT_TRUE(has(why, "Radius to end of arc differs from radius to start")) << why;
  EXPECT_TRUE(has(why, "(G3 X0 Y0 I-5 J0)")) << why;
  why = refusal("G21 F100\nG1 X1\nG1 X2 Q5\n", {}, helper(), &line);
  EXPECT_EQ(line, 3) << why;
  why = refusal("G21 F100\nG18\nG5.1 X3 Z2 I1 J1\n", {}, helper(), &line);
  EXPECT_EQ(line, 3) << why;
  EXPECT_TRUE(has(why, "G5.1")) << why;
  why = refusal("G21 F100\nG38.2 Z-5\n", {}, helper(), &line);
  EXPECT_EQ(line, 2) << why;
  EXPECT_TRUE(has(why, "probing needs a probe input")) << why;
}

// Splines: G5.1 (quadratic), G5 (cubic), G5.2/G5.3 (NURBS) run as lines within 0.1 um of the
// curve, the joints inside run through (G61), the end under the mode in force.
TEST(PartProgram, SplinesRunAsLinesWithinATenthOfAMicronOfTheCurve) {
  const PartProgram q = run("G21 G17\nF600\nG5.1 X10 Y0 I5 J5\nG5 I0 J3 P0 Q-3 X11 Y1\nM2\n");
  // The quadratic from (0, 0) through the control point (5, 5) to (10, 0): y = x - x^2 / 10 [mm].
  const auto parabola = [](const Eigen::Vector3d& p) {
    const double x = p.x() * 1e3;
    return (x - x * x / 10.0) * 1e-3;
  };
  std::size_t quadratic = 0;
  for (const ProgramMove& m : q.moves) {
    if (m.line != 3) continue;
    ++quadratic;
    EXPECT_NEAR(m.segment.end().y(), parabola(m.segment.end()), 1e-12);
    const Eigen::Vector3d mid = m.segment.point(0.5 * m.segment.length());
    EXPECT_NEAR(mid.y(), parabola(mid), 1.1e-7) << "the line within 0.1 um of the curve";
  }
  ASSERT_GT(quadratic, 20u);
  const ProgramMove& end = q.moves[quadratic - 1];
  EXPECT_LT((end.segment.end() - Eigen::Vector3d(0.01, 0.0, 0.0)).norm(), 1e-15);
  EXPECT_EQ(end.mode, PathMode::kExactStop) << "the spline's end: the mode in force";
  EXPECT_EQ(q.moves[0].mode, PathMode::kExactPath) << "inside: run through";
  // The cubic leaves along (I, J) = (0, 3) and ends on (11, 1) mm.
  const ProgramMove& cubic = q.moves[quadratic];
  EXPECT_EQ(cubic.line, 4);
  EXPECT_GT(cubic.segment.tangent(0.0).y(), 0.999);
  EXPECT_LT((q.moves.back().segment.end() - Eigen::Vector3d(0.011, 0.001, 0.0)).norm(), 1e-15);
  // A NURBS (G5.2 ... G5.3): a closed curve through its first and last control point.
  const PartProgram n =
      run("G21 G17\nF600\nG5.2 X0 Y1 P1 L3\nX2 Y2 P1\nX2 Y0 P1\nX0 Y0 P2\nG5.3\nM2\n");
  ASSERT_GT(n.moves.size(), 10u);
  EXPECT_LT(n.moves.back().segment.end().norm(), 1e-15);
  // Under G64 the look-ahead runs them near their feed (1.4 times the ideal here: the 135 degree
  // corner between the two splines stops, the steps of curvature between merged arcs slow it).
  const ProgramPath path =
      programPath(run("G21 G17 G64 P0.001\nF600\nG5.1 X10 Y0 I5 J5\nG5 I0 J3 P0 Q-3 X11 Y1\nM2\n"));
  const Trajectory tr(path.segments, path.feeds, PathLimits{}, 1e-3, path.dwells, path.modes);
  double ideal = 0.0;
  for (const Segment& s : path.segments) ideal += s.length() / 0.01;
  EXPECT_LT(tr.pieces().size(), path.segments.size() / 4);
  EXPECT_LT(tr.duration(), 1.5 * ideal);
}

// pmfbc_gcode, as a user reads a program before running it: what the planner made of it and where
// it slows, with the line; a file that cannot be read exits 1 naming it.
TEST(PartProgram, TheGcodeToolSaysWhereAProgramSlows) {
  const auto tool = [](const std::string& args, int* status) {
    const test::ToolRun r =
        test::runCommand(std::string(PMFBC_GCODE_TOOL) + " --config " + PMFBC_SOURCE_DIR +
                         "/config/dyna1007_3axis.yaml " + args);
    *status = r.status;
    return r.output;
  };
  int status = -1;
  const std::string out =
      tool(std::string(PMFBC_SOURCE_DIR) + "/programs/circle_chords.ngc", &status);
  EXPECT_EQ(status, 0) << out;
  EXPECT_NE(out.find("1885 segments (run as 3 pieces: G64 P Q)"), std::string::npos) << out;
  EXPECT_NE(
      out.find("2 runs of lines merged (G64 Q), 0 corners blended (G64 P), 1 moves from rest"),
      std::string::npos)
      << out;
  EXPECT_NE(out.find("the slowest: line 1889 (1, down to 7 %)"), std::string::npos) << out;
  const std::string missing = tool("/nonexistent/part.ngc", &status);
  EXPECT_EQ(status, 1);
  EXPECT_NE(missing.find("/nonexistent/part.ngc"), std::string::npos) << missing;
  EXPECT_NE(missing.find("cannot be read"), std::string::npos) << missing;
  // A tool table relative to where the tool runs (the interpreter runs in the program's
  // directory); one that is not there is named as such.
  const test::ToolRun pocket = test::runCommand(
      std::string("cd ") + PMFBC_SOURCE_DIR + " && " + PMFBC_GCODE_TOOL +
      " --config config/dyna1007_3axis.yaml --tool-table config/tools.tbl programs/pocket.ngc");
  EXPECT_EQ(pocket.status, 0) << pocket.output;
  EXPECT_NE(pocket.output.find("83 segments"), std::string::npos) << pocket.output;
  const test::ToolRun no_table = test::runCommand(
      std::string("cd ") + PMFBC_SOURCE_DIR + " && " + PMFBC_GCODE_TOOL +
      " --config config/dyna1007_3axis.yaml --tool-table config/no_tools.tbl programs/pocket.ngc");
  EXPECT_EQ(no_table.status, 1);
  EXPECT_NE(no_table.output.find("config/no_tools.tbl: cannot be read"), std::string::npos)
      << no_table.output;
}

// A subroutine in a file of its own (o<name> call, found in the program's directory): its moves'
// lines are its file's, and say so.
TEST(PartProgram, SubroutineFilesAndTheirLines) {
  const std::string dir = ::testing::TempDir() + "pmfbc_subroutines";
  std::filesystem::create_directories(dir);
  std::ofstream(dir + "/square.ngc") << "o<square> sub\nG91 G1 X#1 F3000\nG1 Y#1\nG1 X-#1\n"
                                        "G1 Y-#1\nG90\no<square> endsub\nM2\n";
  std::ofstream(dir + "/deep.ngc") << "o<deep> sub\nG1 Z-1 F100\no<deep> endsub\nM2\n";
  InterpreterOptions interpreter = helper();
  interpreter.directory = dir;
  const PartProgram p = run("G21\no<square> call [5]\nG1 X1 F100\nM2\n", {}, interpreter);
  ASSERT_EQ(p.moves.size(), 5u);
  ASSERT_EQ(p.files.size(), 2u);
  EXPECT_EQ(p.files[0], "");
  EXPECT_EQ(p.files[1], "square.ngc");
  EXPECT_EQ(p.moves[0].line, 2);
  EXPECT_EQ(p.moves[0].file, 1u);
  EXPECT_EQ(p.moves[4].line, 3);
  EXPECT_EQ(p.moves[4].file, 0u) << "back in the program";
  ProgramOptions two;
  two.axes = 2;
  int line = 0;
  const std::string why = refusal("G21\no<deep> call\nM2\n", two, interpreter, &line);
  EXPECT_EQ(line, 2);
  EXPECT_TRUE(has(why, "program (deep.ngc) line 2: the program moves Z")) << why;
}

// A helical entry: two turns down 2 mm, each a helix of 1 mm, ending exactly on the program's
// point.
TEST(PartProgram, HelicalArcs) {
  const PartProgram p = run("G21 G90 F600\nG0 X10 Y0 Z0\nG3 X10 Y0 Z-2 I-10 J0 P2\nM2\n");
  ASSERT_EQ(p.moves.size(), 3u);
  for (std::size_t i : {1u, 2u}) {
    const Segment& h = p.moves[i].segment;
    EXPECT_NEAR(h.rise(), -0.001, 1e-15);
    EXPECT_NEAR(h.sweep(), 2.0 * M_PI, 1e-12);
    EXPECT_NEAR(h.length(), std::hypot(2.0 * M_PI * 0.01, 0.001), 1e-15);
    const Eigen::Vector3d half = h.point(h.length() / 2.0);
    EXPECT_LT((half - Eigen::Vector3d(-0.01, 0.0, h.start().z() - 0.0005)).norm(), 1e-15);
  }
  EXPECT_LT((p.moves[2].segment.start() - p.moves[1].segment.end()).norm(), 1e-15);
  EXPECT_EQ(p.moves[2].segment.end(), Eigen::Vector3d(0.01, 0.0, -0.002));
  // On a 2-axis cell with Z left out, the same program is two full circles.
  ProgramOptions two;
  two.axes = 2;
  two.ignore_axes = "Z";
  const PartProgram flat = run("G21 G90 F600\nG0 X10 Y0 Z0\nG3 X10 Y0 Z-2 I-10 J0 P2\nM2\n", two);
  ASSERT_EQ(flat.moves.size(), 3u);
  EXPECT_EQ(flat.moves[2].segment.rise(), 0.0);
}

TEST(PartProgram, AProgramThatDoesNotEndIsStopped) {
  InterpreterOptions quick = helper();
  quick.timeout = 1.0;
  EXPECT_TRUE(
      has(refusal("#1=0\no1 while [1]\n#1=[#1+1]\no1 endwhile\n", {}, quick), "ran longer than"));
  quick.timeout = 20.0;
  quick.max_output = 1 << 20;
  EXPECT_TRUE(has(refusal("G21 F100\no1 while [1]\nG1 X1\nG1 X0\no1 endwhile\n", {}, quick),
                  "more than 1 MiB of moves"));
  quick.interpreter = "/nonexistent/pmfbc_rs274";
  EXPECT_TRUE(has(refusal("G1 X1 F1\n", {}, quick), "did not run"));
}

TEST(PartProgram, RecordsThatDoNotParseAreRefusedWithTheLine) {
  const auto bad = [](const std::string& records, const std::string& part) {
    std::istringstream in(records);
    try {
      readCanonical(in, {});
      ADD_FAILURE() << "accepted: " << records;
    } catch (const ProgramError& e) {
      EXPECT_TRUE(has(e.what(), part)) << e.what();
    }
  };
  bad("line 4 feed -1 0 0 0 0 0 0 0 0 0\n", "line 4: the feed must be finite and > 0");
  bad("line 4 feed nan 0 0 0 0 0 0 0 0 0\n", "line 4: a move record without its feed");
  bad("line 5 feed 1 0.1 0 0\n", "line 5: a move record without its nine coordinates");
  bad("arc 6 feed 1 XW 1 0 0 0 0 0 0 0 0 0 0 0 0\n", "line 6: an arc in an unknown plane");
  bad("line 7 feed 1 inf 0 0 0 0 0 0 0 0\n", "line 7: a move record without its nine");
  bad("bogus 8\n", "line 8: an unknown record 'bogus'");
  bad("error 9 something the interpreter said\n", "line 9: something the interpreter said");
  // A move whose length overflows (each end finite): refused as a program error, not a crash.
  bad("line 1 rapid 0 1e308 0 0 0 0 0 0 0 0\nline 2 rapid 0 -1e308 0 0 0 0 0 0 0 0\n",
      "line 2: line: non-finite point");
}

// A program with lines and arcs, sampled at 1 kHz: limits on every sample, at rest on the
// programmed points at the end.
TEST(PartProgram, AProgramRunsWithinTheLimits) {
  const PartProgram p =
      run("G21 G1 X10 F3000\nG3 X20 Y10 I0 J10\nG1 Y20\nG2 X10 Y30 R-10\nG1 X0 Y0\n");
  std::vector<Segment> segs;
  std::vector<double> feeds;
  for (const ProgramMove& g : p.moves) {
    segs.push_back(g.segment);
    feeds.push_back(g.feed);
  }
  const MotionLimits l{0.05, 1.0, 20.0};
  const Trajectory tr(segs, l, 1e-3, feeds);
  const test::Samples x = test::sample(tr);
  test::expectWithinLimits(x, test::Bounds{0.05, 1.0, 20.0, PathLimits{}}, 1e-3);
  EXPECT_EQ((x.p.back() - Eigen::Vector3d::Zero()).norm(), 0.0);
  for (const Segment& s : segs) EXPECT_LT(tr.distance(s.end()), 1e-15);
}

// Random programs (lines, arcs by I J rounded to four decimals, helices, rapids, G91, inches, feed
// changes): every sample within the limits, the arc length never backwards, and the path ends at
// rest exactly where the program's last move ends.
TEST(PartProgram, RandomProgramsRunWithinTheLimitsToTheirEnd) {
  std::uint64_t state = 2024;
  const auto uniform = [&] {
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;
    return static_cast<double>(state >> 11) / 9007199254740992.0;
  };
  // Every number as written: four decimals.
  const auto round4 = [](Eigen::Vector3d v) {
    for (double& c : v) c = std::round(c * 1e4) / 1e4;
    return v;
  };
  PathLimits limits;
  limits.axis_velocity = Eigen::Vector3d(0.05, 0.04, 0.03);
  limits.axis_acceleration = Eigen::Vector3d(1.0, 0.8, 0.5);
  for (int program = 0; program < 12; ++program) {
    std::ostringstream text;
    text.setf(std::ios::fixed);
    text.precision(4);
    const bool inch = program % 3 == 2;
    const double unit = inch ? 25.4 : 1.0;  // [mm] per program unit
    text << (inch ? "G20" : "G21") << " G90 G17 F" << 1000.0 / unit << "\n";
    Eigen::Vector3d at = Eigen::Vector3d::Zero();  // [program units], absolute
    for (int move = 0; move < 15; ++move) {
      const double r = uniform();
      if (r < 0.15) {
        text << "F" << (200.0 + 2800.0 * uniform()) / unit << "\n";
      } else if (r < 0.5) {
        const Eigen::Vector3d d =
            round4(Eigen::Vector3d(20.0 * (uniform() - 0.5) / unit, 20.0 * (uniform() - 0.5) / unit,
                                   r < 0.25 ? 4.0 * (uniform() - 0.5) / unit : 0.0));
        at += d;
        if (program % 2 == 1)
          text << "G91 " << (r < 0.2 ? "G0" : "G1") << " X" << d.x() << " Y" << d.y() << " Z"
               << d.z() << "\nG90\n";
        else
          text << (r < 0.2 ? "G0" : "G1") << " X" << at.x() << " Y" << at.y() << " Z" << at.z()
               << "\n";
      } else {
        // An arc about a centre 2-8 mm away, to an end on its circle (rounded), maybe a helix.
        const double radius = (2.0 + 6.0 * uniform()) / unit;
        const double a0 = 2.0 * M_PI * uniform(), a1 = a0 + (uniform() - 0.5) * 3.0 * M_PI;
        const Eigen::Vector3d offset =
            round4(-radius * Eigen::Vector3d(std::cos(a0), std::sin(a0), 0));  // I J
        const Eigen::Vector3d centre = at + offset;
        const Eigen::Vector3d end =
            round4(centre + radius * Eigen::Vector3d(std::cos(a1), std::sin(a1), 0) +
                   Eigen::Vector3d(0, 0, at.z() + (r < 0.7 ? (uniform() - 0.5) / unit : 0.0)));
        text << (a1 > a0 ? "G3" : "G2") << " X" << end.x() << " Y" << end.y() << " Z" << end.z()
             << " I" << offset.x() << " J" << offset.y() << "\n";
        at = end;
      }
    }
    text << "M2\n";
    SCOPED_TRACE(text.str());
    PartProgram p;
    try {
      p = run(text.str());
    } catch (const ProgramError& e) {
      FAIL() << e.what();
    }
    ASSERT_FALSE(p.moves.empty());
    std::vector<Segment> segs;
    std::vector<double> feeds;
    for (std::size_t i = 0; i < p.moves.size(); ++i) {
      segs.push_back(p.moves[i].segment);
      feeds.push_back(p.moves[i].feed);
      if (i > 0) {
        ASSERT_LT((p.moves[i].segment.start() - p.moves[i - 1].segment.end()).norm(), 1e-12)
            << "a connected path, move " << i;
      }
    }
    // The last move ends where the program's last coordinates (as written) put it.
    const Eigen::Vector3d last = p.moves.back().segment.end();
    EXPECT_LT((last - at * unit * 1e-3).norm(), 1e-12);
    const Trajectory tr(segs, feeds, limits, 1e-3);
    const test::Samples x = test::sample(tr);
    double vcap = 0.0;
    for (const SegmentLimits& l : tr.limits()) vcap = std::max(vcap, l.max_velocity);
    test::expectWithinLimits(x, test::Bounds{vcap, 1.0, 20.0, limits}, 1e-3);
    EXPECT_EQ(x.p.back(), last) << "at rest exactly on the end";
    for (std::size_t k = 1; k < x.s.size(); ++k)
      ASSERT_GE(x.s[k], x.s[k - 1] - 1e-15) << "never backwards, sample " << k;
  }
}

}  // namespace
}  // namespace pmfbc_motion
