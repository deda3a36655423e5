// A program too long to plan at once (10^6 lines), planned in windows as its segments come: each
// plan covers the segments from where the runner wants the next one (TrajectoryRunner::wanted(),
// the cut of the plan before) up to `window` segments further, and is final up to its own cut
// (trajectory.hpp), so the runner goes from plan to plan at full speed and samples what one plan of
// the whole program would. A window within which no joint is final (tiny segments within a stop of
// its end) is doubled up to `max_window`; beyond that the plan stops at its end and the next one
// starts there from rest. Memory is bounded by the window, not by the program: the segments
// before a plan's start are forgotten when it is made.
#pragma once

#include <cstddef>
#include <deque>
#include <memory>

#include "pmfbc_motion/path/trajectory.hpp"

namespace pmfbc_motion {

class PathStream {
 public:
  // Throws DesignError for a window of fewer than 2 segments or a max_window below it.
  PathStream(const PathLimits& limits, double sample_time, std::size_t window = 4000,
             std::size_t max_window = 65536);

  // The program's next segment: its feed [m/s], the dwell [s] at rest before it, how its end joins
  // the next. Throws DesignError once finish() has been called.
  void push(const Segment& segment, double feed, double dwell_before, const SegmentMode& mode);
  // No more segments; `dwell_after` [s] at rest after the last.
  void finish(double dwell_after);
  bool finished() const { return finished_; }
  std::size_t pushed() const { return base_ + held_.size(); }
  std::size_t held() const { return held_.size(); }  // segments kept, for the memory bound
  // How many segments of the program must be pushed before plan(from, ...) can be made.
  std::size_t needs(std::size_t from) const;
  // The plan of the program's segments from `start.segment` on, entering at `start.speed` [m/s]
  // (trimmed as TrajectoryRunner::wanted() says): null while it needs more segments pushed
  // (needs(from) > pushed()). Forgets the segments before it. Throws DesignError for a start
  // already forgotten or beyond the finished program, and what Trajectory throws for a segment,
  // feed, dwell or mode it refuses. plan(from): from rest at the segment's start.
  std::shared_ptr<const Trajectory> plan(const TrajectoryRunner::NextPlan& start);
  std::shared_ptr<const Trajectory> plan(std::size_t from) {
    return plan(TrajectoryRunner::NextPlan{from, 0.0, 0.0});
  }

 private:
  struct Entry {
    Segment segment;
    double feed, dwell;
    SegmentMode mode;
  };
  std::size_t windowFor(std::size_t from) const { return from == grown_from_ ? grown_ : window_; }

  PathLimits limits_;
  double ts_;
  std::size_t window_, max_window_;
  std::size_t grown_from_ = static_cast<std::size_t>(-1);  // a plan start whose window grew
  std::size_t grown_ = 0;
  std::deque<Entry> held_;
  std::size_t base_ = 0;  // the program index of held_.front()
  bool finished_ = false;
  double dwell_after_ = 0.0;
};

}  // namespace pmfbc_motion
