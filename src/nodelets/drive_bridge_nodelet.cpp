// pmfbc_motion/DriveBridgeNodelet: the drive bridge in a nodelet manager (zero-copy with the
// controllers); see src/ros/drive_bridge_ros.hpp for its ROS API.
#include <pluginlib/class_list_macros.hpp>

#include "../ros/drive_bridge_ros.hpp"
#include "ros_class_nodelet.hpp"

namespace pmfbc_motion {

class DriveBridgeNodelet : public RosClassNodelet<DriveBridgeRos> {};

}  // namespace pmfbc_motion

PLUGINLIB_EXPORT_CLASS(pmfbc_motion::DriveBridgeNodelet, nodelet::Nodelet)
