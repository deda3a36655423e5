// libFuzzer target: the reader of the interpreter helper's records (the boundary between
// LinuxCNC's interpreter in its own process and the path) and the trajectory built from what it
// accepts. Any input either yields a ProgramError, or moves with finite geometry and feeds from
// which a trajectory is built (or refused with a DesignError) whose samples are finite. Anything
// else (another exception, a crash, a hang, a sanitizer report) is a bug.
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

#include "pmfbc_motion/design/design_error.hpp"
#include "pmfbc_motion/path/trajectory.hpp"
#include "pmfbc_motion/program/part_program.hpp"

using namespace pmfbc_motion;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::istringstream records(std::string(reinterpret_cast<const char*>(data), size));
  PartProgram program;
  try {
    program = readCanonical(records, ProgramOptions{});
  } catch (const ProgramError&) {
    return 0;
  }
  std::vector<Segment> segments;
  std::vector<double> feeds;
  for (const ProgramMove& m : program.moves) {
    if (!m.segment.start().allFinite() || !m.segment.end().allFinite() || !(m.feed > 0.0) ||
        !std::isfinite(m.feed))
      std::abort();
    segments.push_back(m.segment);
    feeds.push_back(m.feed);
  }
  for (const ProgramEvent& e : program.events)
    if (e.before_move > program.moves.size() || !(e.seconds >= 0.0)) std::abort();
  if (segments.empty()) return 0;
  try {
    const Trajectory tr(segments, feeds, PathLimits{}, 1e-3);
    const auto n = static_cast<std::int64_t>(tr.cycles());
    for (std::int64_t k : {std::int64_t{0}, std::int64_t{1}, n / 2, n - 1, n})
      if (!tr.at(k).allFinite()) std::abort();
  } catch (const DesignError&) {
  }
  return 0;
}
