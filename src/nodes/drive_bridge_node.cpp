// The drive bridge as a node of its own (see src/ros/drive_bridge_ros.hpp for its ROS API); the
// cycle loop runs in its own thread, callbacks on the spinner.
#include <ros/ros.h>

#include "../ros/drive_bridge_ros.hpp"

int main(int argc, char** argv) {
  ros::init(argc, argv, "drive_bridge");
  // Held across the try: when the last NodeHandle goes, roscpp shuts down and its logging with
  // it, and the fatal line naming the bad parameter would not be printed.
  ros::NodeHandle keep_node;
  try {
    pmfbc_motion::DriveBridgeRos bridge(ros::NodeHandle(), ros::NodeHandle("~"));
    ros::AsyncSpinner spinner(2);
    spinner.start();
    ros::waitForShutdown();
  } catch (const std::exception& e) {
    ROS_FATAL("drive bridge: %s", e.what());
    return 1;
  }
  return 0;
}
