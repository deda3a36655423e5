// Feedback block (PMFBC K_pi, or a proportional gain) of one axis on ROS: u(k) = K (r_f(k) - a(k)),
// computed when both inputs of cycle k are there. r_f may run ahead of the feedback (the
// generator's lead through the ZPETC): one beyond the cycle being waited for is kept until that
// cycle is done.
//   subscribes  reference_filtered (AxisReference), feedback (AxisFeedback)
//   publishes   control (AxisControl: u [m/s], with feedback(k)'s velocity and applied command for
//               the DDOB), pmfbc/state (PmfbcState, at state_rate)
// Parameters: see AxisBlockRos.
#pragma once

#include <pmfbc_motion/AxisControl.h>
#include <pmfbc_motion/AxisFeedback.h>
#include <pmfbc_motion/AxisReference.h>

#include "axis_block_ros.hpp"

namespace pmfbc_motion {

// What the PMFBC joins per cycle: r_f(k) on input 0, feedback(k) on input 1 (its velocity and
// applied command passed on to the DDOB).
using PmfbcInput = ReferenceOrFeedback;

class PmfbcRos
    : public JoinedBlockRos<FeedbackBlock, 2, PmfbcInput, AxisControl> {  // 0: r_f, 1: feedback
 public:
  PmfbcRos(ros::NodeHandle nh, ros::NodeHandle pnh);

 private:
  FeedbackBlock make(const AxisRuntimeDesign& design, std::size_t max_preview) const override;
  void offer(std::size_t slot, std::uint64_t cycle, const PmfbcInput& value);

  IntraSubscriber<AxisReference> reference_sub_;
  IntraSubscriber<AxisFeedback> feedback_sub_;
  ros::Publisher state_pub_;
};

}  // namespace pmfbc_motion
