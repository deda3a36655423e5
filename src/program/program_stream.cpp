#include "pmfbc_motion/program/program_stream.hpp"

namespace pmfbc_motion {

ProgramStream::ProgramStream(const std::string& file, const ProgramOptions& options,
                             const InterpreterOptions& interpreter, PathStream& path)
    : options_(options),
      interpreter_(interpreter),
      path_(path),
      child_(interpreterCommand(interpreter, options.start, file), interpreter.directory),
      reader_(options_) {
  if (!child_.failure().empty())
    throw ProgramError(
        options.label, 0,
        "the interpreter (" + interpreter.interpreter + ") did not run: " + child_.failure());
}

void ProgramStream::readMove() {
  const std::size_t before = reader_.moves();
  std::string record;
  while (!ended_ && reader_.moves() == before) {
    if (child_.readLine(record, interpreter_.timeout)) {
      reader_.record(record);  // an error record throws here, with its line
      continue;
    }
    if (child_.timedOut())
      throw ProgramError(options_.label, 0,
                         "the interpreter gave no record for " +
                             std::to_string(interpreter_.timeout) +
                             " s (a loop that does not end?)");
    ended_ = true;
    const ChildResult r = child_.finish();
    if (!r.failure.empty())
      throw ProgramError(
          options_.label, 0,
          "the interpreter (" + interpreter_.interpreter + ") did not run: " + r.failure);
    if (r.signal != 0)
      throw ProgramError(options_.label, 0,
                         "the interpreter stopped on signal " + std::to_string(r.signal) + ": " +
                             firstLines(r.err, 3));
    if (r.exit_status != 0)
      throw ProgramError(options_.label, 0,
                         "the interpreter failed (exit " + std::to_string(r.exit_status) +
                             "): " + firstLines(r.err, 3));
  }
  PartProgram got = reader_.take();
  for (ProgramMove& m : got.moves) unpushed_.push_back(m);
  for (const ProgramEvent& e : got.events) rules_.push_back(e);
  taken_.moves.insert(taken_.moves.end(), std::make_move_iterator(got.moves.begin()),
                      std::make_move_iterator(got.moves.end()));
  taken_.events.insert(taken_.events.end(), got.events.begin(), got.events.end());
  taken_.files = std::move(got.files);
  if (ended_ && reader_.moves() == 0)
    throw ProgramError(options_.label, 0, "the program has no moves");
}

// A move goes to the path once every event up to the next move is known (the next move is read,
// or the program has ended): its dwell before (the G4s before it) and whether an event follows.
void ProgramStream::pushReady() {
  while (!unpushed_.empty() && (reader_.moves() > pushed_ + 1 || ended_)) {
    const ProgramMove& m = unpushed_.front();
    double dwell = 0.0;
    while (!rules_.empty() && rules_.front().before_move == pushed_) {
      if (rules_.front().kind == ProgramEvent::kDwell) dwell += rules_.front().seconds;
      rules_.pop_front();
    }
    SegmentMode mode{m.mode, m.tolerance, m.naivecam_tolerance};
    if (!rules_.empty() && rules_.front().before_move == pushed_ + 1)
      mode.path = PathMode::kExactStop;
    path_.push(m.segment, m.feed, dwell, mode);
    unpushed_.pop_front();
    ++pushed_;
  }
  if (ended_ && unpushed_.empty() && !path_.finished()) {
    double dwell = 0.0;
    for (const ProgramEvent& e : rules_)
      if (e.kind == ProgramEvent::kDwell) dwell += e.seconds;
    rules_.clear();
    path_.finish(dwell);
  }
}

std::shared_ptr<const Trajectory> ProgramStream::plan(const TrajectoryRunner::NextPlan& start) {
  const std::size_t from = start.segment;
  for (;;) {
    if (auto t = path_.plan(start)) return t;
    while (path_.pushed() < path_.needs(from) && !path_.finished()) {
      readMove();
      pushReady();
    }
  }
}

PartProgram ProgramStream::take() {
  PartProgram out = std::move(taken_);
  taken_ = PartProgram{};
  taken_.files = out.files;
  return out;
}

}  // namespace pmfbc_motion
