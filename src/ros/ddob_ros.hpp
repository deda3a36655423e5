// DDOB block of one axis on ROS: e(k) = u(k) - Q (D_n v(k) - N_n e(k)), computed when u(k) comes;
// pass-through (e = u) when the design has no DDOB. The PMFBC's output carries v(k) and the command
// the drive really applied in k - 1 (feedback(k).applied_command) beside u(k), so a halt, a
// saturation or a limit does not wind the observer up, and the DDOB joins nothing: the feedback
// reaches it in the same hop as u(k).
//   subscribes  control (AxisControl: u, v, the applied command)
//   publishes   command (AxisCommand, e [m/s]), ddob/state (DdobState, at state_rate)
// Parameters: see AxisBlockRos.
#pragma once

#include <pmfbc_motion/AxisCommand.h>
#include <pmfbc_motion/AxisControl.h>

#include "axis_block_ros.hpp"

namespace pmfbc_motion {

// What the DDOB takes per cycle, from the control topic.
struct DdobInput {
  double control = 0.0;            // u(k) [m/s]
  double feedback_velocity = 0.0;  // v(k) [m/s]
  double applied_command = 0.0;    // e(k - 1) as the drive applied it [m/s]
  double friction = 0.0;           // the part of u that is the friction feedforward [m/s]
};

class DdobRos : public JoinedBlockRos<DdobBlock, 1, DdobInput, AxisCommand> {
 public:
  DdobRos(ros::NodeHandle nh, ros::NodeHandle pnh);

 private:
  DdobBlock make(const AxisRuntimeDesign& design, std::size_t max_preview) const override;
  void offer(std::uint64_t cycle, const DdobInput& value);

  IntraSubscriber<AxisControl> control_sub_;
  ros::Publisher state_pub_;
};

}  // namespace pmfbc_motion
