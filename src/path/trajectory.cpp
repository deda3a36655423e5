#include "pmfbc_motion/path/trajectory.hpp"

#include <algorithm>
#include <cmath>

#include "pmfbc_motion/design/design_error.hpp"

namespace pmfbc_motion {
namespace {

// The machine axes an arc turns in, and the normal one (a helix rises along it).
std::array<int, 3> planeAxes(const Segment& arc) {
  switch (arc.plane()) {
    case Plane::kYZ:
      return {1, 2, 0};
    case Plane::kZX:
      return {0, 2, 1};
    case Plane::kXY:
      break;
  }
  return {0, 1, 2};
}

PathLimits fromMotion(const MotionLimits& l) {
  PathLimits p;
  p.acceleration = l.acceleration;
  p.jerk = l.jerk;
  return p;
}

}  // namespace

SegmentLimits segmentLimits(const Segment& s, double feed, const PathLimits& l) {
  if (!(feed > 0.0) || !std::isfinite(feed))
    throw DesignError("trajectory: the feed must be finite and > 0");
  for (double x : {l.acceleration, l.jerk})
    if (!(x > 0.0) || !std::isfinite(x))
      throw DesignError("trajectory: acceleration and jerk must be finite and > 0");
  for (int i = 0; i < 3; ++i)
    if (!(l.axis_velocity[i] > 0.0) || !(l.axis_acceleration[i] > 0.0))
      throw DesignError("trajectory: axis velocity and acceleration limits must be > 0");
  double vmax = std::numeric_limits<double>::infinity();
  double amax = l.acceleration;
  if (!s.isArc()) {
    const Eigen::Vector3d t = s.tangent(0.0).cwiseAbs();
    for (int i = 0; i < 3; ++i) {
      if (t[i] < 1e-12) continue;
      vmax = std::min(vmax, l.axis_velocity[i] / t[i]);
      amax = std::min(amax, l.axis_acceleration[i] / t[i]);
    }
  } else {
    const std::array<int, 3> ax = planeAxes(s);
    const double va = std::min(l.axis_velocity[ax[0]], l.axis_velocity[ax[1]]);
    const double aa = std::min(l.axis_acceleration[ax[0]], l.axis_acceleration[ax[1]]);
    vmax = va;
    if (std::isfinite(aa)) {
      vmax = std::min(vmax, std::sqrt(0.5 * aa * s.radius()));
      const double centripetal = vmax * vmax / s.radius();
      amax = std::min(amax, std::sqrt(aa * aa - centripetal * centripetal));
    }
    // A helix: the normal axis moves |rise| / length of the path, at a constant share of the
    // speed (the in-plane share is below 1: the bounds above hold with room).
    const double t_n = std::abs(s.rise()) / s.length();
    if (t_n > 1e-12) {
      vmax = std::min(vmax, l.axis_velocity[ax[2]] / t_n);
      amax = std::min(amax, l.axis_acceleration[ax[2]] / t_n);
    }
  }
  SegmentLimits out;
  out.feed = feed;
  out.max_velocity = vmax;
  out.motion = MotionLimits{std::min(feed, vmax), amax, l.jerk};
  return out;
}

Trajectory::Trajectory(std::vector<Segment> segments, std::vector<double> feeds,
                       const PathLimits& limits, double sample_time, std::vector<double> dwells)
    : segments_(std::move(segments)), dwells_(std::move(dwells)), ts_(sample_time) {
  if (segments_.empty()) throw DesignError("trajectory: no segments");
  if (!(sample_time > 0.0) || !std::isfinite(sample_time))
    throw DesignError("trajectory: sample_time must be > 0");
  if (feeds.size() != segments_.size()) throw DesignError("trajectory: one feed per segment");
  if (dwells_.empty()) dwells_.assign(segments_.size() + 1, 0.0);
  if (dwells_.size() != segments_.size() + 1)
    throw DesignError("trajectory: one dwell per segment and one after the last");
  for (double d : dwells_)
    if (!(d >= 0.0) || !std::isfinite(d))
      throw DesignError("trajectory: a dwell must be finite and >= 0 s");
  double t = 0.0;
  ends_.push_back(0.0);
  for (std::size_t i = 0; i < segments_.size(); ++i) {
    ends_.push_back(ends_.back() + segments_[i].length());
    limits_.push_back(segmentLimits(segments_[i], feeds[i], limits));
    moves_.emplace_back(segments_[i].length(), limits_.back().motion);
    starts_.push_back(t + dwells_[i]);
    t = starts_.back() + moves_.back().duration();
  }
  duration_ = t + dwells_.back();
  // A bound before the conversion to a count: 1e10 cycles are 116 days at 1 kHz.
  if (!(duration() / ts_ < 1e10))
    throw DesignError("trajectory: " + std::to_string(duration()) +
                      " s is longer than 1e10 cycles (a coordinate or length out of range?)");
  cycles_ = static_cast<std::size_t>(std::ceil(duration() / ts_ - 1e-9)) + 1;
}

Trajectory::Trajectory(const std::vector<Segment>& segments, const MotionLimits& limits,
                       double sample_time, const std::vector<double>& feeds)
    : Trajectory(segments,
                 feeds.empty() ? std::vector<double>(segments.size(), limits.velocity) : feeds,
                 fromMotion(limits), sample_time) {}

Eigen::Vector3d Trajectory::at(std::int64_t k) const {
  const double t = static_cast<double>(k) * ts_;
  if (t <= starts_.front()) return segments_.front().start();
  if (t >= duration()) return segments_.back().end();
  const std::size_t i = static_cast<std::size_t>(
                            std::upper_bound(starts_.begin(), starts_.end(), t) - starts_.begin()) -
                        1;
  return segments_[i].point(moves_[i].position(t - starts_[i]));
}

double Trajectory::plannedTimeAt(double s) const {
  if (s <= 0.0) return 0.0;
  if (s >= length()) return duration_;
  const std::size_t i =
      static_cast<std::size_t>(std::upper_bound(ends_.begin(), ends_.end(), s) - ends_.begin()) - 1;
  const double fraction = (s - ends_[i]) / segments_[i].length();
  return starts_[i] + fraction * moves_[i].duration();
}

double Trajectory::distance(const Eigen::Vector3d& p) const {
  return distanceToPath(segments_, p);
}

TrajectoryRunner::TrajectoryRunner(const Trajectory& trajectory, double max_override)
    : trajectory_(trajectory),
      max_override_(max_override),
      pauses_(trajectory.segments().size(), false),
      move_(trajectory.segments().front().length(), trajectory.limits().front().motion),
      move_start_(trajectory.dwellBefore(0)) {
  if (!(max_override >= 1.0) || !std::isfinite(max_override))
    throw DesignError("trajectory runner: max_override must be finite and >= 1");
}

void TrajectoryRunner::pauseBefore(std::size_t segment) {
  if (segment >= pauses_.size())
    throw DesignError("trajectory runner: no segment " + std::to_string(segment) +
                      " to pause before");
  pauses_[segment] = true;
  if (segment == 0 && k_ == 0) paused_ = true;
}

// At rest at the start of segment_, at time t: its dwell, then its pause.
void TrajectoryRunner::enter(double t) noexcept {
  move_start_ = t + trajectory_.dwellBefore(segment_);
  move_offset_ = 0.0;
  // From rest: a plan always exists.
  move_ = *SCurve::fromState(trajectory_.segments()[segment_].length(), 0.0, 0.0, target(segment_));
  if (pauses_[segment_]) paused_ = true;
}

void TrajectoryRunner::setOverride(double scale) {
  if (!(scale >= 0.0) || !(scale <= max_override_))
    throw DesignError("feed override must be in [0, " + std::to_string(max_override_) + "], got " +
                      std::to_string(scale));
  if (scale == override_) return;
  override_ = scale;
  replan_ = true;
}

MotionLimits TrajectoryRunner::target(std::size_t i) const {
  const SegmentLimits& l = trajectory_.limits()[i];
  MotionLimits m = l.motion;
  m.velocity = std::min(override_ * l.feed, l.max_velocity);
  return m;
}

void TrajectoryRunner::replan(double t) noexcept {
  const Segment& seg = trajectory_.segments()[segment_];
  if (t < move_start_) {  // in a dwell, at rest: the move from rest at the new feed, on time
    move_ = *SCurve::fromState(seg.length() - move_offset_, 0.0, 0.0, target(segment_));
    return;
  }
  const SCurve::State x = move_.at(t - move_start_);
  try {
    std::optional<SCurve> next =
        SCurve::fromState(seg.length() - move_offset_ - x.s, x.v, x.a, target(segment_));
    if (!next) return;  // already in the final stop: it ends where it must
    move_offset_ += x.s;
    move_start_ = t;
    move_ = *next;
  } catch (const DesignError&) {
    // Unreachable with validated limits; the move in force stays.
  }
}

Eigen::Vector3d TrajectoryRunner::next() noexcept {
  const std::vector<Segment>& segs = trajectory_.segments();
  const double t = static_cast<double>(k_++) * trajectory_.sampleTime();
  if (paused_ && segment_ < segs.size()) return heldAtStart(t);
  while (segment_ < segs.size() && move_.reachesEnd() && t >= move_start_ + move_.duration()) {
    const double end = move_start_ + move_.duration();
    done_length_ += segs[segment_].length();
    if (++segment_ < segs.size()) {
      enter(end);
      if (paused_) return heldAtStart(t);
    } else {
      end_time_ = end + trajectory_.dwellBefore(segs.size());
    }
  }
  if (segment_ >= segs.size()) {
    path_position_ = done_length_;
    end_reached_ = t >= end_time_;
    return segs.back().end();
  }
  if (replan_) {
    replan_ = false;
    replan(t);
  }
  const double s = move_offset_ + move_.position(std::max(0.0, t - move_start_));  // 0 in a dwell
  path_position_ = done_length_ + s;
  if (t <= 0.0) return segs.front().start();
  return segs[segment_].point(s);
}

// Paused at rest on the segment's start: its move (after what is left of its dwell) begins with
// the first sample after resume().
Eigen::Vector3d TrajectoryRunner::heldAtStart(double t) noexcept {
  move_start_ = std::max(move_start_, t + trajectory_.sampleTime());
  path_position_ = done_length_;
  return trajectory_.segments()[segment_].start();
}

}  // namespace pmfbc_motion
