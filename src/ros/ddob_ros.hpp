// DDOB block of one axis on ROS: e(k) = u(k) - Q (D_n v(k) - N_n e(k)), computed when u(k) and the
// feedback of cycle k are there; pass-through (e = u) when the design has no DDOB. N_n·e uses the
// commands the drive really applied (feedback.applied_command), so a halt, a saturation or a
// limit does not wind the observer up.
//   subscribes  control (AxisCommand, u), feedback (AxisFeedback, v)
//   publishes   command (AxisCommand, e [m/s]), ddob/state (DdobState, at state_rate)
// Parameters: see AxisBlockRos.
#pragma once

#include <pmfbc_motion/AxisCommand.h>
#include <pmfbc_motion/AxisFeedback.h>

#include <optional>

#include "axis_block_ros.hpp"
#include "pmfbc_motion/control/crossfade.hpp"

namespace pmfbc_motion {

class DdobRos : public AxisBlockRos {
 public:
  DdobRos(ros::NodeHandle nh, ros::NodeHandle pnh);

 private:
  struct Measured {
    double velocity = 0.0;         // v(k) [m/s]
    double applied_command = 0.0;  // e(k - 1) as the drive applied it [m/s]
  };

  void prepare(const AxisRuntimeDesign& design, std::size_t max_preview) override;
  void adopt(std::size_t blend_cycles) noexcept override;
  const JoinCounters& joinCounters() const override { return join_.counters(); }
  void offer(std::size_t slot, std::uint64_t cycle, const Measured& value);

  CycleJoin<2, Measured> join_;  // 0: u [m/s] (in .velocity), 1: the feedback
  std::optional<Crossfade<DdobBlock>> block_;
  std::optional<DdobBlock> next_;
  ros::Subscriber control_sub_;
  ros::Subscriber feedback_sub_;
  ros::Publisher command_pub_;
  ros::Publisher state_pub_;
};

}  // namespace pmfbc_motion
