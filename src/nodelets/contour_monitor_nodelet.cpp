// pmfbc_motion/ContourMonitorNodelet: the contour-error monitor in the cell's nodelet manager; see
// src/ros/contour_monitor_ros.hpp for its ROS API.
#include <pluginlib/class_list_macros.hpp>

#include "../ros/contour_monitor_ros.hpp"
#include "ros_class_nodelet.hpp"

namespace pmfbc_motion {

class ContourMonitorNodelet : public RosClassNodelet<ContourMonitorRos> {};

}  // namespace pmfbc_motion

PLUGINLIB_EXPORT_CLASS(pmfbc_motion::ContourMonitorNodelet, nodelet::Nodelet)
