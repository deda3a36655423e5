// The per-axis controller nodelets pmfbc_motion/{Zpetc,Pmfbc,Ddob}Nodelet: thin shells around the
// ROS classes, which the plain nodes share. A configuration error fails the load with the reason.
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>

#include <memory>

#include "../ros/ddob_ros.hpp"
#include "../ros/pmfbc_ros.hpp"
#include "../ros/zpetc_ros.hpp"

namespace pmfbc_motion {

template <typename Impl>
class BlockNodelet : public nodelet::Nodelet {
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

class ZpetcNodelet : public BlockNodelet<ZpetcRos> {};
class PmfbcNodelet : public BlockNodelet<PmfbcRos> {};
class DdobNodelet : public BlockNodelet<DdobRos> {};

}  // namespace pmfbc_motion

PLUGINLIB_EXPORT_CLASS(pmfbc_motion::ZpetcNodelet, nodelet::Nodelet)
PLUGINLIB_EXPORT_CLASS(pmfbc_motion::PmfbcNodelet, nodelet::Nodelet)
PLUGINLIB_EXPORT_CLASS(pmfbc_motion::DdobNodelet, nodelet::Nodelet)
