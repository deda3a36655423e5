// pmfbc_motion/TrajectoryGeneratorNodelet: the trajectory generator in the cell's nodelet manager;
// see src/ros/trajectory_generator_ros.hpp for its ROS API.
#include <pluginlib/class_list_macros.hpp>

#include "../ros/trajectory_generator_ros.hpp"
#include "ros_class_nodelet.hpp"

namespace pmfbc_motion {

class TrajectoryGeneratorNodelet : public RosClassNodelet<TrajectoryGeneratorRos> {};

}  // namespace pmfbc_motion

PLUGINLIB_EXPORT_CLASS(pmfbc_motion::TrajectoryGeneratorNodelet, nodelet::Nodelet)
