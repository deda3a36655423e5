// ZPETC block of one axis on ROS: reference r(k + max_preview) in, r_f(k) out.
//   subscribes  reference            (AxisReference, cycle k + max_preview)
//   publishes   reference_filtered   (AxisReference, cycle k)
//               zpetc/state          (ZpetcState, at state_rate)
// Parameters: see AxisBlockRos.
#pragma once

#include <pmfbc_motion/AxisReference.h>

#include <optional>

#include "axis_block_ros.hpp"
#include "pmfbc_motion/control/crossfade.hpp"

namespace pmfbc_motion {

class ZpetcRos : public AxisBlockRos {
 public:
  ZpetcRos(ros::NodeHandle nh, ros::NodeHandle pnh);

 private:
  void prepare(const AxisRuntimeDesign& design, std::size_t max_preview) override;
  void adopt(std::size_t blend_cycles) noexcept override;
  const JoinCounters& joinCounters() const override { return join_.counters(); }
  void onReference(const AxisReference::ConstPtr& msg);

  CycleJoin<1, double> join_;
  std::optional<Crossfade<ZpetcBlock>> block_;
  std::optional<ZpetcBlock> next_;
  bool primed_ = false;
  ros::Subscriber reference_sub_;
  ros::Publisher filtered_pub_;
  ros::Publisher state_pub_;
};

}  // namespace pmfbc_motion
