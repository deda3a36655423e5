// A part program read and planned as it runs (ProgramStream): the same samples, moves and events
// as the program interpreted and planned whole; the interpreter read only as far as the next plan
// needs; its errors with their line once the runner's plans get there; a loop without moves and an
// interpreter that does not run are refused.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iomanip>
#include <sstream>

#include "pmfbc_motion/program/program_stream.hpp"

namespace pmfbc_motion {
namespace {

constexpr double kTs = 1e-3;

InterpreterOptions helper() {
  InterpreterOptions o;
  o.interpreter = PMFBC_RS274;
  o.timeout = 20.0;
  return o;
}

PathLimits machine() {
  PathLimits l;
  l.axis_velocity = Eigen::Vector3d::Constant(0.12);
  l.axis_acceleration = Eigen::Vector3d::Constant(2.0);
  l.axis_jerk = Eigen::Vector3d(200.0, 200.0, 100.0);
  return l;
}

// A program file in /tmp, removed with it.
class ProgramFile {
 public:
  explicit ProgramFile(const std::string& text) {
    char name[] = "/tmp/pmfbc_stream_XXXXXX.ngc";
    const int fd = mkstemps(name, 4);
    path_ = name;
    std::ofstream(path_) << text;
    if (fd >= 0) close(fd);
  }
  ~ProgramFile() { std::remove(path_.c_str()); }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

// Chorded circles under G64 P Q, a dwell, a spindle word and corners: n circles of 200 chords.
std::string program(int circles) {
  std::ostringstream p;
  p << std::fixed << std::setprecision(4);
  p << "G21 G90 G17 G64 P0.01 Q0.001\nG1 F3000 X10 Y0\n";
  for (int c = 0; c < circles; ++c) {
    for (int i = 1; i <= 200; ++i) {
      const double a = 2.0 * M_PI * i / 200.0;
      p << "X" << 10.0 * std::cos(a) << " Y" << 10.0 * std::sin(a) << "\n";
    }
    if (c % 3 == 1) p << "G4 P0.05\n";
    if (c % 3 == 2) p << "M3 S1000\n";
    p << "G1 X12 Y1\nX10 Y0\n";
  }
  p << "M2\n";
  return p.str();
}

ProgramOptions options() {
  ProgramOptions o;
  o.label = "stream.ngc";
  return o;
}

struct Ran {
  std::vector<Eigen::Vector3d> p;
  std::vector<std::size_t> segment;
  std::size_t plans = 0;
};

Ran runStreamed(ProgramStream& program, PathStream& path, std::size_t* most_read = nullptr,
                std::size_t held = 200) {
  Ran out;
  TrajectoryRunner r(program.plan(0));
  out.plans = 1;
  for (std::int64_t k = 0; k < 5'000'000 && !r.done(); ++k) {
    if (const auto w = r.wanted()) {
      EXPECT_TRUE(r.offer(program.plan(*w), w->segment));
      ++out.plans;
    }
    if (most_read) *most_read = std::max(*most_read, program.moves() - r.segment());
    EXPECT_LE(path.held(), held + 2u);  // the window, the move after it, one read ahead
    out.p.push_back(r.next());
    out.segment.push_back(r.segment());
  }
  EXPECT_TRUE(r.done());
  return out;
}

TEST(ProgramStream, RunsAsTheProgramPlannedWhole) {
  const std::string text = program(7);
  const ProgramFile file(text);
  const PartProgram whole = interpretProgram(text, options(), helper());
  const ProgramPath wp = programPath(whole);
  const Trajectory all(wp.segments, wp.feeds, machine(), kTs, wp.dwells, wp.modes);
  TrajectoryRunner ref(all);

  PathStream path(machine(), kTs, 200);
  ProgramStream stream(file.path(), options(), helper(), path);
  std::size_t most_read = 0;
  const Ran ran = runStreamed(stream, path, &most_read);
  EXPECT_GT(ran.plans, 5u);
  ASSERT_EQ(ran.p.size(), all.cycles());
  for (std::size_t k = 0; k < ran.p.size(); ++k) {
    const Eigen::Vector3d p = ref.next();
    ASSERT_LT((ran.p[k] - p).norm(), 1e-12) << "cycle " << k;
    ASSERT_EQ(ran.segment[k], ref.segment()) << "cycle " << k;
  }
  // Read ahead of the runner by the plan in force and the next one's window, not the program.
  EXPECT_LT(most_read, 4u * 200u);
  EXPECT_GT(whole.moves.size(), 2u * most_read);

  const PartProgram got = stream.take();
  ASSERT_EQ(got.moves.size(), whole.moves.size());
  for (std::size_t i = 0; i < got.moves.size(); ++i)
    EXPECT_EQ(got.moves[i].line, whole.moves[i].line);
  ASSERT_EQ(got.events.size(), whole.events.size());
  for (std::size_t i = 0; i < got.events.size(); ++i) {
    EXPECT_EQ(got.events[i].before_move, whole.events[i].before_move);
    EXPECT_EQ(got.events[i].kind, whole.events[i].kind);
    EXPECT_EQ(got.events[i].line, whole.events[i].line);
  }
}

// A spiral of 9,000 chords merged into arcs (G64 Q) in the default windows: the cuts fall between
// merged arcs, which the next plan must not take for lines.
TEST(ProgramStream, MergedArcsRunAsThePlanWhole) {
  std::ostringstream text;
  text << std::fixed << std::setprecision(4) << "G21 G90 G17 G64 P0.01 Q0.001\nG1 F5000 X0 Y0\n";
  for (int i = 1; i <= 9000; ++i) {
    const double a = 0.01 * i;
    const double r = 10.0 + 0.001 * i;
    text << "X" << r * std::cos(a) - 10.0 << " Y" << r * std::sin(a) << "\n";
  }
  text << "M2\n";
  const ProgramFile file(text.str());
  const PartProgram whole = interpretProgram(text.str(), options(), helper());
  const ProgramPath wp = programPath(whole);
  const Trajectory all(wp.segments, wp.feeds, machine(), kTs, wp.dwells, wp.modes);
  ASSERT_LT(all.pieces().size(), 200u) << "merged";
  PathStream path(machine(), kTs);
  ProgramStream stream(file.path(), options(), helper(), path);
  const Ran ran = runStreamed(stream, path, nullptr, 4000);
  EXPECT_GE(ran.plans, 3u);
  ASSERT_EQ(ran.p.size(), all.cycles());
  double worst = 0.0;
  for (std::size_t k = 0; k < ran.p.size(); ++k)
    worst = std::max(worst, (ran.p[k] - all.at(static_cast<std::int64_t>(k))).norm());
  EXPECT_LT(worst, 1e-12);
}

TEST(ProgramStream, AnErrorLaterInTheProgramComesWithItsLine) {
  std::string text = program(6);
  const int bad_line = 1000;  // in the fifth circle
  std::istringstream in(text);
  std::string line, out;
  for (int n = 1; std::getline(in, line); ++n)
    out += (n == bad_line ? "G1 X1 Y1 Q\n" : line + "\n");
  const ProgramFile file(out);
  PathStream path(machine(), kTs, 200);
  ProgramStream stream(file.path(), options(), helper(), path);
  TrajectoryRunner r(stream.plan(0));  // the first window is read without the error
  try {
    for (int i = 0; i < 100; ++i)
      if (const auto w = r.wanted()) {
        r.offer(stream.plan(*w), w->segment);
      } else {
        for (int k = 0; k < 100000 && !r.wanted() && !r.done(); ++k) r.next();
      }
    FAIL() << "no error";
  } catch (const ProgramError& e) {
    EXPECT_EQ(e.line(), bad_line) << e.what();
    EXPECT_NE(std::string(e.what()).find("stream.ngc line 1000"), std::string::npos) << e.what();
  }
}

TEST(ProgramStream, ALoopWithoutMovesAndAMissingInterpreterAreRefused) {
  const ProgramFile loop("G21 G1 F100 X1\n#1=0\no1 while [1]\n#1=[#1+1]\no1 endwhile\nM2\n");
  InterpreterOptions quick = helper();
  quick.timeout = 1.0;
  PathStream path(machine(), kTs, 20);
  ProgramStream stream(loop.path(), options(), quick, path);
  try {
    stream.plan(0);
    FAIL() << "no error";
  } catch (const ProgramError& e) {
    EXPECT_NE(std::string(e.what()).find("gave no record for"), std::string::npos) << e.what();
  }
  const ProgramFile none("G21\nM2\n");
  PathStream p2(machine(), kTs, 20);
  ProgramStream empty(none.path(), options(), helper(), p2);
  EXPECT_THROW(empty.plan(0), ProgramError);
  InterpreterOptions missing = helper();
  missing.interpreter = "/nonexistent/pmfbc_rs274";
  PathStream p3(machine(), kTs, 20);
  try {
    ProgramStream s(none.path(), options(), missing, p3);
    s.plan(0);
    FAIL() << "no error";
  } catch (const ProgramError& e) {
    EXPECT_NE(std::string(e.what()).find("did not run"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace pmfbc_motion
