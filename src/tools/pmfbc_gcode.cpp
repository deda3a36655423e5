// pmfbc_gcode: reads a part program through LinuxCNC's interpreter the way the cell's trajectory
// generator does, without running it, and prints what the cell would do: its segments, path
// length, the time at the programmed feeds with no stop at all, the time planned under the
// config's limits and path modes (G64 runs through the joints that allow it), what the planner
// made of it (runs merged, corners blended, moves from rest) and the lines where it slows below
// half the feed, and its events with their lines; or the interpreter's error with its line. No ROS
// master needed.
//
//   pmfbc_gcode --config FILE [--ignore-axes LETTERS] [--tool-table FILE] [--brief] PROGRAM
//
// The tool table is LinuxCNC's format (the cell's: config/tools.tbl).
//
// --brief prints one line for scripts: segments, length [mm], the times without a stop and planned
// [s].
//
// Exit status 0: the program would run; 1: it is refused (the reason on stderr); 2: bad arguments.
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "pmfbc_motion/config/trajectory_config.hpp"
#include "pmfbc_motion/path/travel.hpp"
#include "pmfbc_motion/program/part_program.hpp"

using namespace pmfbc_motion;

namespace {

std::string currentDirectory() {
  char buf[4096];
  return getcwd(buf, sizeof buf) ? std::string(buf) + "/" : std::string("./");
}

}  // namespace

int main(int argc, char** argv) {
  std::string config, ignore, tools, file;
  bool brief = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--config" && i + 1 < argc)
      config = argv[++i];
    else if (a == "--ignore-axes" && i + 1 < argc)
      ignore = argv[++i];
    else if (a == "--tool-table" && i + 1 < argc)
      tools = argv[++i];
    else if (a == "--brief")
      brief = true;
    else if (file.empty() && !a.empty() && a[0] != '-')
      file = a;
    else
      file.clear(), config.clear(), i = argc;
  }
  if (config.empty() || file.empty()) {
    std::fprintf(stderr,
                 "usage: pmfbc_gcode --config FILE [--ignore-axes LETTERS] [--tool-table FILE] "
                 "[--brief] PROGRAM\n");
    return 2;
  }
  try {
    const TrajectoryConfig cfg = loadTrajectoryConfig(config);
    std::ifstream in(file);
    if (!in) throw ProgramError(file, 0, "cannot be read");
    std::stringstream text;
    text << in.rdbuf();
    ProgramOptions options;
    options.axes = cfg.axis_names.size();
    options.ignore_axes = ignore;
    options.rapid_feed = cfg.rapid_feed;
    options.path_mode = cfg.path_mode;
    options.label = file;
    InterpreterOptions interpreter;
    interpreter.interpreter = PMFBC_RS274;
    // The interpreter runs in the program's directory: a relative table is the caller's.
    interpreter.tool_table = tools.empty() || tools[0] == '/' ? tools : currentDirectory() + tools;
    const std::size_t slash = file.find_last_of('/');
    interpreter.directory = slash == std::string::npos ? "." : file.substr(0, slash);
    const PartProgram p = interpretProgram(text.str(), options, interpreter);
    if (p.moves.empty()) throw ProgramError(file, 0, "the program has no moves");
    const ProgramPath path = programPath(p);
    double length = 0.0, ideal = 0.0;
    for (std::size_t i = 0; i < path.segments.size(); ++i) {
      length += path.segments[i].length();
      ideal += path.segments[i].length() / path.feeds[i];
    }
    for (double d : path.dwells) ideal += d;
    Eigen::Vector3d lo, hi;
    travelBox(cfg, &lo, &hi);
    if (const auto out = leavesTravel(path.segments, Eigen::Vector3d::Zero(), lo, hi))
      throw ProgramError(file, p.moves[out->segment].line, "the path " + out->why);
    const Trajectory tr(path.segments, path.feeds, cfg.limits, cfg.sample_time, path.dwells,
                        path.modes);
    if (brief) {
      std::printf("%zu %.3f %.2f %.2f\n", path.segments.size(), length * 1e3, ideal, tr.duration());
      return 0;
    }
    const std::string merged =
        tr.pieces().size() == path.segments.size()
            ? ""
            : " (run as " + std::to_string(tr.pieces().size()) + " pieces: G64 P Q)";
    std::printf(
        "%s: %zu segments%s, %.3f mm, %.2f s at the programmed feeds without a stop, %.2f s "
        "planned (%.2f times; %zu moves from rest)\n",
        file.c_str(), path.segments.size(), merged.c_str(), length * 1e3, ideal, tr.duration(),
        tr.duration() / ideal, tr.stops());
    // Where the program slows: G64's merged runs and blends, the stops, the slowest joints run
    // through (at 100 %), with their lines.
    std::size_t blends = 0, runs = 0;
    for (const PathPiece& piece : tr.pieces()) {
      blends += piece.segment.isBlend() ? 1 : 0;
      runs += !piece.segment.isBlend() && piece.last > piece.first ? 1 : 0;
    }
    // By line (a loop's body is one line for many joints): how many, and the slowest of them.
    std::map<std::pair<std::uint32_t, int>, std::pair<std::size_t, double>> slow;
    std::size_t slow_joints = 0;
    for (const Trajectory::Joint& j : tr.joints()) {
      if (!(j.speed > 0.0) || !(j.speed < 0.5 * j.feed)) continue;
      ++slow_joints;
      const ProgramMove& m = p.moves[j.segment];
      auto [it, fresh] = slow.try_emplace({m.file, m.line}, 0, 1.0);
      it->second.first += 1;
      it->second.second = std::min(it->second.second, j.speed / j.feed);
      (void)fresh;
    }
    std::vector<std::pair<std::pair<std::uint32_t, int>, std::pair<std::size_t, double>>> lines(
        slow.begin(), slow.end());
    std::sort(lines.begin(), lines.end(),
              [](const auto& a, const auto& b) { return a.second.second < b.second.second; });
    std::printf(
        "  %zu runs of lines merged (G64 Q), %zu corners blended (G64 P), %zu moves from rest, %zu "
        "joints run through below half the feed",
        runs, blends, tr.stops(), slow_joints);
    for (std::size_t i = 0; i < lines.size() && i < 5; ++i) {
      const auto& [where, what] = lines[i];
      const std::string& f = p.files[where.first];
      std::printf("%s line %d%s%s (%zu, down to %.0f %%)", i == 0 ? "; the slowest:" : ",",
                  where.second, f.empty() ? "" : " of ", f.c_str(), what.first,
                  100.0 * what.second);
    }
    std::printf("\n");
    for (const ProgramEvent& e : p.events)
      std::printf("  line %d: %s %s\n", e.line, e.kind.c_str(), e.text.c_str());
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 1;
  }
}
