// ZPETC block of one axis on ROS: reference r(k + max_preview) in, r_f(k) out.
//   subscribes  reference            (AxisReference, cycle k + max_preview)
//   publishes   reference_filtered   (AxisReference, cycle k)
//               zpetc/state          (ZpetcState, at state_rate)
// Parameters: see AxisBlockRos.
#pragma once

#include <pmfbc_motion/AxisReference.h>

#include "axis_block_ros.hpp"

namespace pmfbc_motion {

class ZpetcRos : public JoinedBlockRos<ZpetcBlock, 1, double, AxisReference> {
 public:
  ZpetcRos(ros::NodeHandle nh, ros::NodeHandle pnh);

 private:
  ZpetcBlock make(const AxisRuntimeDesign& design, std::size_t max_preview) const override;
  void onReference(const AxisReference::ConstPtr& msg);

  bool primed_ = false;
  ros::Subscriber reference_sub_;
  ros::Publisher state_pub_;
};

}  // namespace pmfbc_motion
