// Feedback block (PMFBC K_pi, or a proportional gain) of one axis on ROS: u(k) = K (r_f(k) - a(k)),
// computed when both inputs of cycle k are there.
//   subscribes  reference_filtered (AxisReference), feedback (AxisFeedback)
//   publishes   control (AxisCommand, u [m/s]), pmfbc/state (PmfbcState, at state_rate)
// Parameters: see AxisBlockRos.
#pragma once

#include <pmfbc_motion/AxisFeedback.h>
#include <pmfbc_motion/AxisReference.h>

#include <optional>

#include "axis_block_ros.hpp"
#include "pmfbc_motion/control/crossfade.hpp"

namespace pmfbc_motion {

class PmfbcRos : public AxisBlockRos {
 public:
  PmfbcRos(ros::NodeHandle nh, ros::NodeHandle pnh);

 private:
  void prepare(const AxisRuntimeDesign& design, std::size_t max_preview) override;
  void adopt(std::size_t blend_cycles) noexcept override;
  const JoinCounters& joinCounters() const override { return join_.counters(); }
  void offer(std::size_t slot, std::uint64_t cycle, double value);

  CycleJoin<2, double> join_;  // 0: r_f, 1: position
  std::optional<Crossfade<FeedbackBlock>> block_;
  std::optional<FeedbackBlock> next_;
  ros::Subscriber reference_sub_;
  ros::Subscriber feedback_sub_;
  ros::Publisher control_pub_;
  ros::Publisher state_pub_;
};

}  // namespace pmfbc_motion
