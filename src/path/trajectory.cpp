#include "pmfbc_motion/path/trajectory.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "pmfbc_motion/design/design_error.hpp"

namespace pmfbc_motion {

Trajectory::Trajectory(std::vector<Segment> segments, const MotionLimits& limits,
                       double sample_time, std::vector<double> feeds)
    : segments_(std::move(segments)), ts_(sample_time) {
  if (segments_.empty()) throw DesignError("trajectory: no segments");
  if (!(sample_time > 0.0)) throw DesignError("trajectory: sample_time must be > 0");
  if (feeds.empty()) feeds.assign(segments_.size(), limits.velocity);
  if (feeds.size() != segments_.size()) throw DesignError("trajectory: one feed per segment");
  starts_.push_back(0.0);
  for (std::size_t i = 0; i < segments_.size(); ++i) {
    if (!(feeds[i] > 0.0) || !std::isfinite(feeds[i]))
      throw DesignError("trajectory: the feed must be > 0");
    MotionLimits l = limits;
    l.velocity = feeds[i];
    moves_.emplace_back(segments_[i].length(), l);
    starts_.push_back(starts_.back() + moves_.back().duration());
  }
  cycles_ = static_cast<std::size_t>(std::ceil(duration() / ts_ - 1e-9)) + 1;
}

Eigen::Vector3d Trajectory::at(std::int64_t k) const {
  const double t = static_cast<double>(k) * ts_;
  if (t <= 0.0) return segments_.front().start();
  if (t >= duration()) return segments_.back().end();
  const std::size_t i = static_cast<std::size_t>(
                            std::upper_bound(starts_.begin(), starts_.end(), t) - starts_.begin()) -
                        1;
  return segments_[i].point(moves_[i].position(t - starts_[i]));
}

double Trajectory::distance(const Eigen::Vector3d& p) const {
  double d = std::numeric_limits<double>::infinity();
  for (const Segment& s : segments_) d = std::min(d, s.distance(p));
  return d;
}

}  // namespace pmfbc_motion
