// A path of segments run as rest-to-rest S-curve moves (exact stop at every segment end, as G61),
// sampled at the cycle time: the reference r(k) of every cycle. Before the start it is the start
// point, after the end the end point, so a trajectory can be sampled ahead by the ZPETC preview.
//
// Not yet here (trajectory generator issue): blending through tangent-continuous joints, per-axis
// velocity/acceleration limits, the feed override.
#pragma once

#include <vector>

#include "pmfbc_motion/path/s_curve.hpp"
#include "pmfbc_motion/path/segment.hpp"

namespace pmfbc_motion {

class Trajectory {
 public:
  // One feed per segment (limits.velocity is the default). Throws DesignError for no segments, a
  // feed that is not > 0, or a sample time that is not > 0.
  Trajectory(std::vector<Segment> segments, const MotionLimits& limits, double sample_time,
             std::vector<double> feeds = {});

  // Cycles from the first sample (k = 0, at rest on the start) to the first at rest on the end.
  std::size_t cycles() const { return cycles_; }
  double duration() const { return starts_.back(); }
  Eigen::Vector3d at(std::int64_t k) const;
  const std::vector<Segment>& segments() const { return segments_; }
  // Shortest distance from p to the path.
  double distance(const Eigen::Vector3d& p) const;

 private:
  std::vector<Segment> segments_;
  std::vector<SCurve> moves_;
  std::vector<double> starts_;  // start time of each move; back() = total duration
  double ts_;
  std::size_t cycles_ = 0;
};

}  // namespace pmfbc_motion
