// pmfbc_motion/IdentifierNodelet: the identification service in the cell's nodelet manager; see
// src/ros/identifier_ros.hpp for its ROS API.
#include <pluginlib/class_list_macros.hpp>

#include "../ros/identifier_ros.hpp"
#include "ros_class_nodelet.hpp"

namespace pmfbc_motion {

class IdentifierNodelet : public RosClassNodelet<IdentifierRos> {};

}  // namespace pmfbc_motion

PLUGINLIB_EXPORT_CLASS(pmfbc_motion::IdentifierNodelet, nodelet::Nodelet)
