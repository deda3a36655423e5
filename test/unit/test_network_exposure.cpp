// What the drive bridge says about the cell's exposure on the network: nothing when the node and
// the master are on loopback (ROS_IP=127.0.0.1, as the scripts set it), otherwise which of them.
#include <gtest/gtest.h>

#include "../../src/ros/network_exposure.hpp"

namespace pmfbc_motion {
namespace {

TEST(NetworkExposure, LoopbackNodeAndMasterAreNotExposed) {
  EXPECT_EQ(networkExposure("127.0.0.1", "http://127.0.0.1:11311"), "");
  EXPECT_EQ(networkExposure("localhost", "http://localhost:11311/"), "");
  EXPECT_EQ(networkExposure("127.0.1.1", "http://[::1]:11311"), "");
}

TEST(NetworkExposure, AnyOtherHostIsNamed) {
  EXPECT_EQ(networkExposure("cellpc", "http://127.0.0.1:11311"),
            "this node advertises itself as 'cellpc'");
  EXPECT_EQ(networkExposure("127.0.0.1", "http://192.0.2.7:11311"), "the master is at '192.0.2.7'");
  EXPECT_EQ(networkExposure("192.0.2.2", "http://shopfloor:11311"),
            "this node advertises itself as '192.0.2.2' and the master is at 'shopfloor'");
  EXPECT_NE(networkExposure("128.0.0.1", "http://127.0.0.1:11311"), "");
  EXPECT_NE(networkExposure("", "http://127.0.0.1:11311"), "") << "an empty host is not loopback";
}

}  // namespace
}  // namespace pmfbc_motion
