// A part program in RS274NGC, as LinuxCNC runs it: interpreted by LinuxCNC's own interpreter
// (librs274, in the helper process pmfbc_rs274: parameters, expressions, o-word subroutines and
// loops, canned cycles, cutter compensation, work offsets, tool length offsets from a tool table,
// units), its canonical moves turned into path segments in machine coordinates [m] and its other
// commands into events placed between the moves.
//
// The cell's axes are X, Y, Z in that order, as many as the machine has; a program that moves an
// axis the cell does not have (also A, B, C, U, V, W) is refused with the line, unless that axis is
// in `ignore_axes` (its coordinates are then left out of the path). Arcs: the interpreter has
// checked the start and end radii (within its own tolerance); the centre is moved onto the
// perpendicular bisector of the chord (by at most half the radius difference), so the arc runs
// exactly from the start to the programmed end. Arcs of more than a turn (G2 P) become full turns
// and the rest; an arc that also moves the plane's normal axis is a helix, rising uniformly.
#pragma once

#include <Eigen/Dense>
#include <cstddef>
#include <cstdint>
#include <istream>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "pmfbc_motion/path/path_mode.hpp"
#include "pmfbc_motion/path/segment.hpp"

namespace pmfbc_motion {

class ProgramError : public std::runtime_error {
 public:
  // what(): "<file> line <line>: <why>", or "<file>: <why>" for line 0.
  ProgramError(const std::string& file, int line, const std::string& why);
  int line() const { return line_; }

 private:
  int line_;
};

struct ProgramMove {
  Segment segment;
  double feed;  // [m/s]
  bool rapid;   // G0: at the rapid feed
  int line;     // of the file the interpreter was in: the program, or files[file] (a subroutine's)
  std::uint32_t file = 0;  // PartProgram::files
  PathMode mode = PathMode::kExactStop;
  double tolerance = 0.0;           // [m] G64 P (0 = none given)
  double naivecam_tolerance = 0.0;  // [m] G64 Q
};

// A command between moves, before moves[before_move] (== moves.size(): after the last).
struct ProgramEvent {
  static constexpr const char* kDwell = "dwell";                   // G4: `seconds` at rest
  static constexpr const char* kPause = "pause";                   // M0
  static constexpr const char* kOptionalPause = "optional_pause";  // M1
  static constexpr const char* kEnd = "end";                       // M2, M30
  // Others, with no machine here: "spindle", "coolant", "tool", "output", "input", "override",
  // "message" ((MSG, ...)), "other".
  std::size_t before_move;
  int line;
  std::string kind;
  std::string text;
  double seconds = 0.0;
  std::uint32_t file = 0;  // PartProgram::files
};

struct PartProgram {
  std::vector<ProgramMove> moves;
  std::vector<ProgramEvent> events;
  std::vector<std::string> files = {""};  // where lines are: "" the program, or a subroutine's
};

// A program's path as a Trajectory takes it: the segments, their feeds, the dwells [s] before
// each segment and after the last (G4, summed), and each segment's path mode (G61.1, G61, G64 P Q;
// an exact stop before every event, so a spindle, coolant or tool word and a pause act at rest).
struct ProgramPath {
  std::vector<Segment> segments;
  std::vector<double> feeds;
  std::vector<double> dwells;
  std::vector<SegmentMode> modes;
};
ProgramPath programPath(const PartProgram& program);

struct ProgramOptions {
  Eigen::Vector3d start = Eigen::Vector3d::Zero();  // [m] machine coordinates of the axes
  std::size_t axes = 3;                             // the cell's: X, Y, Z in that order
  std::string ignore_axes;                          // letters, e.g. "Z" or "ABC"
  double rapid_feed = 0.15;                         // [m/s] for G0
  // Until the program sets one (G61.1, G61, G64); its tolerances also G64's without P.
  SegmentMode path_mode;
  std::string label = "program";  // names the program in errors
};

// The helper's records (pmfbc_rs274's stdout), one per line, lengths in m, feeds in m/s:
//   line <l> rapid 0 <x y z a b c u v w>          G0 to the machine position (a, b, c in deg)
//   line <l> feed <m/s> | inverse <1/min> <x ... w>
//   arc <l> feed <m/s> | inverse <1/min> <XY|ZX|YZ> <turns> <end x ... w> <centre x y z>
//                                                 turns: LinuxCNC's rotation, > 0 counter-clockwise
//   mode <l> <exact_stop|exact_path|continuous> <tolerance m> <naivecam tolerance m>
//   dwell <l> <s>
//   event <l> <kind> <text>
//   error <l> <text>
//   file 0 <name>                                 the records after are from this file ("": the
//                                                 program's; a subroutine's, o<name> call)
// Throws ProgramError (the line and why) for an error record, a move of an axis the cell does not
// have, a record that does not parse, or an arc the path cannot take.
PartProgram readCanonical(std::istream& records, const ProgramOptions& options);

// readCanonical one record at a time, for a program read as it runs (program_stream.hpp).
class CanonicalReader {
 public:
  // Throws ProgramError for options it cannot take (readCanonical's).
  explicit CanonicalReader(const ProgramOptions& options);
  ~CanonicalReader();
  CanonicalReader(const CanonicalReader&) = delete;
  CanonicalReader& operator=(const CanonicalReader&) = delete;
  // One record (an empty line is none); throws ProgramError as readCanonical does.
  void record(const std::string& text);
  // The moves and events read since the last take (an event's before_move counts from the
  // program's first move), with every file name so far.
  PartProgram take();
  std::size_t moves() const;  // read in all

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

struct InterpreterOptions {
  std::string interpreter;  // the pmfbc_rs274 executable
  std::string tool_table;   // a LinuxCNC tool table ("" = none)
  std::string parameters;   // a LinuxCNC parameter (.var) file to start from ("" = none)
  std::string directory;    // where o-word subroutine files are looked for ("" = /)
  double timeout = 30.0;    // [s] a program that runs longer is stopped and refused
  std::size_t max_output = std::size_t{1} << 29;  // [bytes] of records
};

// The helper's command line for the program file `file`, the axes at `start` [m].
std::vector<std::string> interpreterCommand(const InterpreterOptions& interpreter,
                                            const Eigen::Vector3d& start, const std::string& file);

// Interprets `program` (the text of a program) through the helper. Throws ProgramError.
PartProgram interpretProgram(const std::string& program, const ProgramOptions& options,
                             const InterpreterOptions& interpreter);

}  // namespace pmfbc_motion
