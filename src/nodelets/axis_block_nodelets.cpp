// The per-axis controller nodelets pmfbc_motion/{Zpetc,Pmfbc,Ddob}Nodelet, and AxisChainNodelet
// (the three fused): thin shells around the ROS classes, which the plain nodes share.
#include <pluginlib/class_list_macros.hpp>

#include "../ros/axis_chain_ros.hpp"
#include "../ros/ddob_ros.hpp"
#include "../ros/pmfbc_ros.hpp"
#include "../ros/zpetc_ros.hpp"
#include "ros_class_nodelet.hpp"

namespace pmfbc_motion {

class ZpetcNodelet : public RosClassNodelet<ZpetcRos> {};
class PmfbcNodelet : public RosClassNodelet<PmfbcRos> {};
class DdobNodelet : public RosClassNodelet<DdobRos> {};
class AxisChainNodelet : public RosClassNodelet<AxisChainRos> {};

}  // namespace pmfbc_motion

PLUGINLIB_EXPORT_CLASS(pmfbc_motion::ZpetcNodelet, nodelet::Nodelet)
PLUGINLIB_EXPORT_CLASS(pmfbc_motion::PmfbcNodelet, nodelet::Nodelet)
PLUGINLIB_EXPORT_CLASS(pmfbc_motion::DdobNodelet, nodelet::Nodelet)
PLUGINLIB_EXPORT_CLASS(pmfbc_motion::AxisChainNodelet, nodelet::Nodelet)
