// How long a part program takes from the request to a trajectory, by size (not a test): for
// programs of n segments as CAM output writes them (short G1 lines and G2/G3 arcs rounded to four
// decimals), the time LinuxCNC's interpreter in its helper takes with the reading of its records,
// the planning of the Trajectory, and the resident memory of this process and of the helper.
//
//   program_timing PMFBC_RS274 [n ...]      (default n: 1000 10000 100000)
#include <sys/resource.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

#include "pmfbc_motion/path/trajectory.hpp"
#include "pmfbc_motion/program/part_program.hpp"

using namespace pmfbc_motion;

namespace {

// A zig-zag of 0.1 mm lines with a 0.05 mm arc at every turn, 4 decimals, at F3000.
std::string program(std::size_t n) {
  std::ostringstream p;
  p.setf(std::ios::fixed);
  p.precision(4);
  p << "G21 G90 G17 F3000\nG0 X0 Y0\n";
  double x = 0.0, y = 0.0;
  int dir = 1;
  for (std::size_t i = 0; i < n; ++i) {
    if (i % 100 == 99) {
      p << (dir > 0 ? "G3" : "G2") << " X" << x << " Y" << y + 0.1 << " I0 J0.05\n";
      y += 0.1;
      dir = -dir;
    } else {
      x += 0.1 * dir;
      p << "G1 X" << x << " Y" << y << "\n";
    }
  }
  p << "M2\n";
  return p.str();
}

double seconds(std::chrono::steady_clock::time_point a) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - a).count();
}

long maxRssKb(int who) {
  rusage u{};
  getrusage(who, &u);
  return u.ru_maxrss;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: program_timing PMFBC_RS274 [n ...]\n");
    return 2;
  }
  std::vector<std::size_t> sizes;
  for (int i = 2; i < argc; ++i) sizes.push_back(std::strtoull(argv[i], nullptr, 10));
  if (sizes.empty()) sizes = {1000, 10000, 100000};
  InterpreterOptions interpreter;
  interpreter.interpreter = argv[1];
  interpreter.timeout = 600.0;
  std::printf(
      "| segments | program [MB] | interpreted and read [s] | per segment [us] | planned [s] "
      "| duration at 100 %% [s] | this process max RSS [MB] | helper max RSS [MB] |\n");
  std::printf("|---|---|---|---|---|---|---|---|\n");
  for (std::size_t n : sizes) {
    const std::string text = program(n);
    auto t0 = std::chrono::steady_clock::now();
    const PartProgram p = interpretProgram(text, ProgramOptions{}, interpreter);
    const double interpreted = seconds(t0);
    const ProgramPath path = programPath(p);
    t0 = std::chrono::steady_clock::now();
    const Trajectory tr(path.segments, path.feeds, PathLimits{}, 1e-3, path.dwells, path.modes);
    const double planned = seconds(t0);
    std::printf("| %zu | %.1f | %.3f | %.2f | %.3f | %.0f | %.0f | %.0f |\n", p.moves.size(),
                static_cast<double>(text.size()) / 1e6, interpreted,
                interpreted / static_cast<double>(p.moves.size()) * 1e6, planned, tr.duration(),
                static_cast<double>(maxRssKb(RUSAGE_SELF)) / 1024.0,
                static_cast<double>(maxRssKb(RUSAGE_CHILDREN)) / 1024.0);
    std::fflush(stdout);
  }
  return 0;
}
