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

#include "axis_block_ros.hpp"

namespace pmfbc_motion {

// What the DDOB joins per cycle: u on input 0 (in .velocity), the feedback on input 1.
struct DdobInput {
  double velocity = 0.0;         // u(k) or v(k) [m/s]
  double applied_command = 0.0;  // e(k - 1) as the drive applied it [m/s]
};

class DdobRos
    : public JoinedBlockRos<DdobBlock, 2, DdobInput, AxisCommand> {  // 0: u, 1: the feedback
 public:
  DdobRos(ros::NodeHandle nh, ros::NodeHandle pnh);

 private:
  DdobBlock make(const AxisRuntimeDesign& design, std::size_t max_preview) const override;
  void offer(std::size_t slot, std::uint64_t cycle, const DdobInput& value);

  IntraSubscriber<AxisCommand> control_sub_;
  IntraSubscriber<AxisFeedback> feedback_sub_;
  ros::Publisher state_pub_;
};

}  // namespace pmfbc_motion
