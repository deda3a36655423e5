// Feedback block (PMFBC K_pi, or a proportional gain) of one axis on ROS: u(k) = K (r_f(k) - a(k)),
// computed when both inputs of cycle k are there. r_f may run ahead of the feedback (the
// generator's lead through the ZPETC): one beyond the cycle being waited for is kept until that
// cycle is done.
//   subscribes  reference_filtered (AxisReference), feedback (AxisFeedback)
//   publishes   control (AxisCommand, u [m/s]), pmfbc/state (PmfbcState, at state_rate)
// Parameters: see AxisBlockRos.
#pragma once

#include <pmfbc_motion/AxisCommand.h>
#include <pmfbc_motion/AxisFeedback.h>
#include <pmfbc_motion/AxisReference.h>

#include "axis_block_ros.hpp"

namespace pmfbc_motion {

class PmfbcRos : public JoinedBlockRos<FeedbackBlock, 2, double, AxisCommand> {  // 0: r_f, 1: a
 public:
  PmfbcRos(ros::NodeHandle nh, ros::NodeHandle pnh);

 private:
  FeedbackBlock make(const AxisRuntimeDesign& design, std::size_t max_preview) const override;
  void offer(std::size_t slot, std::uint64_t cycle, double value);

  IntraSubscriber<AxisReference> reference_sub_;
  IntraSubscriber<AxisFeedback> feedback_sub_;
  ros::Publisher state_pub_;
};

}  // namespace pmfbc_motion
