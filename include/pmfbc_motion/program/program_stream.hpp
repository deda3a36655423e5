// A part program read and planned as it runs, for programs of any length (10^6 lines): the
// interpreter (pmfbc_rs274, as interpretProgram) writes its records into a pipe that is read only
// as far as the next plan needs (the full pipe holds it back), and its moves go into a PathStream
// under programPath's rules (an exact stop before every event, the dwells before a move summed).
// Memory is bounded by the path stream's window, not by the program; the first plan is ready as
// soon as its window is read.
#pragma once

#include <deque>
#include <memory>
#include <string>

#include "pmfbc_motion/path/path_stream.hpp"
#include "pmfbc_motion/program/child_process.hpp"
#include "pmfbc_motion/program/part_program.hpp"

namespace pmfbc_motion {

class ProgramStream {
 public:
  // Starts the interpreter on the program file `file` (options and interpreter as for
  // interpretProgram; interpreter.timeout bounds the wait for each next record, not the program).
  // Throws ProgramError when it does not start.
  ProgramStream(const std::string& file, const ProgramOptions& options,
                const InterpreterOptions& interpreter, PathStream& path);

  // The plan of the program's segments from where TrajectoryRunner::wanted() says (plan(0): the
  // first), reading the program as far as that plan needs. Throws ProgramError for the
  // interpreter's error (its line and text), a move the cell cannot take, an interpreter that gives
  // no record within the timeout or fails, and a program without moves; DesignError for what the
  // planner refuses.
  std::shared_ptr<const Trajectory> plan(const TrajectoryRunner::NextPlan& start);
  std::shared_ptr<const Trajectory> plan(std::size_t from) {
    return plan(TrajectoryRunner::NextPlan{from, 0.0, 0.0});
  }
  // The moves and events read since the last take (an event's before_move counts from the
  // program's first move), with every file name so far: for the caller's lines and events.
  PartProgram take();
  std::size_t moves() const { return reader_.moves(); }  // read so far
  bool ended() const { return ended_; }                  // the interpreter's records have ended

 private:
  void readMove();  // reads records until one more move is in or the records end
  void pushReady();

  ProgramOptions options_;
  InterpreterOptions interpreter_;
  PathStream& path_;
  ChildStream child_;
  CanonicalReader reader_;
  bool ended_ = false;
  std::deque<ProgramMove> unpushed_;  // read, from program index pushed_
  std::deque<ProgramEvent> rules_;    // events at or after move pushed_
  std::size_t pushed_ = 0;
  PartProgram taken_;  // for take()
};

}  // namespace pmfbc_motion
