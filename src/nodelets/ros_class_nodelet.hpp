// A nodelet that holds one ROS-facing class (constructed from its node handles): the shell of
// every pmfbc_motion nodelet. A configuration error fails the load with the reason.
#pragma once

#include <nodelet/nodelet.h>

#include <memory>

namespace pmfbc_motion {

template <typename Impl>
class RosClassNodelet : public nodelet::Nodelet {
private:
  void onInit() override {
    try {
      impl_ = std::make_unique<Impl>(getNodeHandle(), getPrivateNodeHandle());
    } catch (const std::exception& e) {
      NODELET_FATAL("%s: %s", getName().c_str(), e.what());
      throw;
    }
  }
  std::unique_ptr<Impl> impl_;
};

}  // namespace pmfbc_motion
