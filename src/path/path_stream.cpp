#include "pmfbc_motion/path/path_stream.hpp"

#include <algorithm>
#include <string>

#include "pmfbc_motion/design/design_error.hpp"

namespace pmfbc_motion {

PathStream::PathStream(const PathLimits& limits, double sample_time, std::size_t window,
                       std::size_t max_window)
    : limits_(limits), ts_(sample_time), window_(window), max_window_(max_window) {
  if (window < 2 || max_window < window)
    throw DesignError("path stream: the window must be >= 2 segments and max_window >= it");
}

void PathStream::push(const Segment& segment, double feed, double dwell_before,
                      const SegmentMode& mode) {
  if (finished_) throw DesignError("path stream: a segment after the program's end");
  held_.push_back(Entry{segment, feed, dwell_before, mode});
}

void PathStream::finish(double dwell_after) {
  finished_ = true;
  dwell_after_ = dwell_after;
}

std::size_t PathStream::needs(std::size_t from) const {
  const std::size_t want = from + windowFor(from) + 1;  // and one more: the dwell after the last
  return finished_ ? std::min(want, pushed()) : want;
}

std::shared_ptr<const Trajectory> PathStream::plan(const TrajectoryRunner::NextPlan& start) {
  const std::size_t from = start.segment;
  if (!finished_ && from >= pushed()) return nullptr;
  if (from < base_ || from >= pushed())
    throw DesignError("path stream: no segment " + std::to_string(from) +
                      " (held: " + std::to_string(base_) + " to " + std::to_string(pushed()) + ")");
  held_.erase(held_.begin(), held_.begin() + static_cast<std::ptrdiff_t>(from - base_));
  base_ = from;
  for (;;) {
    if (needs(from) > pushed()) return nullptr;
    const std::size_t n = std::min(windowFor(from), held_.size());
    const bool more = !finished_ || n < held_.size();
    std::vector<Segment> segments;
    std::vector<double> feeds, dwells;
    std::vector<SegmentMode> modes;
    segments.reserve(n);
    for (std::size_t i = 0; i < n; ++i) {
      segments.push_back(held_[i].segment);
      feeds.push_back(held_[i].feed);
      dwells.push_back(held_[i].dwell);
      modes.push_back(held_[i].mode);
    }
    dwells.push_back(more ? held_[n].dwell : dwell_after_);
    auto plan = std::make_shared<const Trajectory>(std::move(segments), std::move(feeds), limits_,
                                                   ts_, std::move(dwells), std::move(modes),
                                                   PathContinuation{start.speed, more, start.trim});
    if (!more || plan->cut() || windowFor(from) >= max_window_) return plan;
    grown_ = std::min(2 * windowFor(from), max_window_);  // no joint final: look further ahead
    grown_from_ = from;
  }
}

}  // namespace pmfbc_motion
