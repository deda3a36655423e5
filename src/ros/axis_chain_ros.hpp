// One axis's whole controller on ROS in one callback, ZPETC -> PMFBC -> DDOB (the core's
// AxisController): the fused alternative to the three block nodelets, for throughput and latency.
// Cycle k is computed when the reference r(k + max_preview) and feedback(k) are both there; the
// command goes out one hop after the feedback instead of three. The blocks' computation (the
// DDOB's N_n·e uses feedback.applied_command) without their u/T·T round trip between nodelets, so
// the commands agree with theirs up to the last bits; same switch at the design's cycle, same state
// topics.
//   subscribes  reference (AxisReference, cycle k + max_preview), feedback (AxisFeedback)
//   publishes   command (AxisCommand, e [m/s]); reference_filtered (AxisReference) and control
//               (AxisControl, u [m/s] and the feedback's) every cycle while somebody subscribes;
//               zpetc/state, pmfbc/state, ddob/state at state_rate; chain/design_ack
// Parameters: see AxisBlockRos.
#pragma once

#include <pmfbc_motion/AxisCommand.h>
#include <pmfbc_motion/AxisControl.h>
#include <pmfbc_motion/AxisFeedback.h>
#include <pmfbc_motion/AxisReference.h>

#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>

#include "axis_block_ros.hpp"

namespace pmfbc_motion {

// What the chain joins per cycle: r(k + max_preview) on input 0, feedback(k) on input 1.
using ChainInput = ReferenceOrFeedback;

// The chain's per-cycle intermediate signals, published after the cycle's commands are taken
// (DeferObservers::later): the two messages are built there too, not in the window from feedback
// to commands, where they delayed every axis after this one. Shared with the deferred work, so an
// unloaded chain's last values are still published safely.
class ChainSignals {
 public:
  ChainSignals(ros::Publisher reference_filtered, ros::Publisher control)
      : reference_filtered_pub_(std::move(reference_filtered)), control_pub_(std::move(control)) {}
  // The signals of `cycle` [m, m/s] (control with the feedback it came from), for the end of the
  // calling thread's DeferObservers scope (at once outside one). A cycle's signals not yet
  // published when the next comes go out first.
  static void publishLater(const std::shared_ptr<ChainSignals>& self, std::uint64_t cycle,
                           double reference_filtered, double control, const ChainInput& feedback);

 private:
  struct Values {
    std::uint64_t cycle = 0;
    double reference_filtered = 0.0;  // [m]
    double control = 0.0;             // [m/s]
    ChainInput feedback;
  };
  static void publishPending(void* self);
  void publish(const Values& v) const;
  std::mutex mutex_;  // the chain's thread writes, the scope's thread publishes (the same in use)
  bool pending_ = false;
  Values values_;
  ros::Publisher reference_filtered_pub_;
  ros::Publisher control_pub_;
};

class AxisChainRos : public JoinedInputsRos<2, ChainInput, AxisCommand> {
 public:
  AxisChainRos(ros::NodeHandle nh, ros::NodeHandle pnh);

 private:
  void prepare(const AxisRuntimeDesign& design, std::size_t max_preview) override;
  void adopt(std::size_t blend_cycles) noexcept override;
  void onReference(const AxisReference::ConstPtr& msg);
  void onFeedback(const AxisFeedback::ConstPtr& msg);
  void offer(std::size_t slot, std::uint64_t cycle, const ChainInput& value);
  void publishObservers(std::uint64_t cycle, const AxisStep& s, const ChainInput& feedback);

  std::optional<AxisController> controller_;
  std::optional<AxisBlocks> next_;
  bool primed_ = false;
  ros::Subscriber reference_sub_;
  IntraSubscriber<AxisFeedback> feedback_sub_;
  std::shared_ptr<ChainSignals> signals_;
  ros::Publisher zpetc_state_pub_;
  ros::Publisher pmfbc_state_pub_;
  ros::Publisher ddob_state_pub_;
};

}  // namespace pmfbc_motion
