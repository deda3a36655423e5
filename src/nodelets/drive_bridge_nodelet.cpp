// pmfbc_motion/DriveBridgeNodelet: the drive bridge in a nodelet manager (zero-copy with the
// controllers); see src/ros/drive_bridge_ros.hpp for its ROS API.
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>

#include <memory>

#include "../ros/drive_bridge_ros.hpp"

namespace pmfbc_motion {

class DriveBridgeNodelet : public nodelet::Nodelet {
 private:
  void onInit() override {
    try {
      bridge_ = std::make_unique<DriveBridgeRos>(getNodeHandle(), getPrivateNodeHandle());
    } catch (const std::exception& e) {
      NODELET_FATAL("%s: %s", getName().c_str(), e.what());
      throw;
    }
  }
  std::unique_ptr<DriveBridgeRos> bridge_;
};

}  // namespace pmfbc_motion

PLUGINLIB_EXPORT_CLASS(pmfbc_motion::DriveBridgeNodelet, nodelet::Nodelet)
