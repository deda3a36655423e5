// The cell designer as a node (see src/ros/cell_designer_ros.hpp for its ROS API).
#include <ros/ros.h>

#include <memory>

#include "../ros/cell_designer_ros.hpp"

int main(int argc, char** argv) {
  ros::init(argc, argv, "cell_designer");
  // Held across the try: when the last NodeHandle goes, roscpp shuts down and its logging with
  // it, and the fatal line naming the bad parameter would not be printed.
  ros::NodeHandle keep_node;
  std::unique_ptr<pmfbc_motion::CellDesignerRos> designer;
  try {
    designer =
        std::make_unique<pmfbc_motion::CellDesignerRos>(ros::NodeHandle(), ros::NodeHandle("~"));
  } catch (const std::exception& e) {
    // 2: it cannot start (scripts/supervise then ends, and the launch with it); a designer that
    // had started and died is started again.
    ROS_FATAL("cell designer: %s", e.what());
    return 2;
  }
  ros::spin();
  return 0;
}
