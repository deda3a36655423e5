// The cell designer as a node (see src/ros/cell_designer_ros.hpp for its ROS API).
#include <ros/ros.h>

#include "../ros/cell_designer_ros.hpp"

int main(int argc, char** argv) {
  ros::init(argc, argv, "cell_designer");
  // Held across the try: when the last NodeHandle goes, roscpp shuts down and its logging with
  // it, and the fatal line naming the bad parameter would not be printed.
  ros::NodeHandle keep_node;
  try {
    pmfbc_motion::CellDesignerRos designer(ros::NodeHandle(), ros::NodeHandle("~"));
    ros::spin();
  } catch (const std::exception& e) {
    ROS_FATAL("cell designer: %s", e.what());
    return 1;
  }
  return 0;
}
