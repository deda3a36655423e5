// A parameter set out of range, to NaN, or to a value of another type (a string where a number is
// meant: typed_param.hpp) fails the nodelet's load, with a FATAL line on /rosout that names the
// parameter and says what it must be; nothing of the nodelet is left running. Checked for the
// controllers, the trajectory generator, the drive bridge and the contour monitor. The same
// controller with its parameters right then loads: the faults, not the test's setup, are what
// failed.
#include <gtest/gtest.h>
#include <nodelet/NodeletLoad.h>
#include <nodelet/NodeletUnload.h>
#include <ros/ros.h>
#include <rosgraph_msgs/Log.h>

#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "spin_until.hpp"

namespace pmfbc_motion {
namespace {

const char* const kManager = "/params/manager";

struct Fault {
  const char* nodelet;    // the name it is loaded as
  const char* parameter;  // set under it, beside axis: x
  XmlRpc::XmlRpcValue value;
  const char* line;  // what its FATAL line must contain, after the resolved parameter name
};

class NodeParams : public ::testing::Test {
 protected:
  void SetUp() override {
    log_sub_ = nh_.subscribe<rosgraph_msgs::Log>("/rosout", 100,
                                                 [this](const rosgraph_msgs::Log::ConstPtr& m) {
                                                   if (m->level == rosgraph_msgs::Log::FATAL)
                                                     fatal_.push_back(m->msg);
                                                 });
    ASSERT_TRUE(ros::service::waitForService(std::string(kManager) + "/load_nodelet", 20000));
    // The manager's /rosout reaches this node once a FATAL line of a probe does (a line logged
    // before the connection is up is lost): probes without an axis, until one's line comes.
    bool connected = false;
    for (int i = 0; i < 40 && !connected; ++i) {
      const std::string probe = "/params/probe_" + std::to_string(i);
      load(probe, "pmfbc_motion/PmfbcNodelet");
      connected = !fatalLine(probe + "/axis: required", 0.5).empty();
    }
    ASSERT_TRUE(connected) << "no FATAL line of the manager's reached /rosout";
  }
  // Loads `type` as `name`; true if it loaded. A nodelet whose onInit throws fails the manager's
  // service call itself (roscpp answers the exception as an error).
  static bool load(const std::string& name, const std::string& type) {
    nodelet::NodeletLoad load;
    load.request.name = name;
    load.request.type = type;
    return ros::service::call(std::string(kManager) + "/load_nodelet", load) &&
           load.response.success;
  }
  // `parameter` of the nodelet `name` set to `value` (beside what the caller set): its load fails,
  // with a FATAL line of the resolved parameter name followed by `line`.
  void expectRefused(const std::string& name, const std::string& type, const std::string& parameter,
                     XmlRpc::XmlRpcValue value, const std::string& line) {
    nh_.setParam(name + "/" + parameter, value);
    EXPECT_FALSE(load(name, type)) << name << " loaded";
    const std::string expected = name + "/" + parameter + line;
    EXPECT_NE(fatalLine(expected), "") << "no FATAL line with '" << expected << "'";
  }
  // The FATAL line that contains `text`, once it has come (or "" after `timeout` s).
  std::string fatalLine(const std::string& text, double timeout = 10.0) {
    std::string found;
    test::spinUntil(
        [&] {
          for (const std::string& m : fatal_)
            if (m.find(text) != std::string::npos) found = m;
          return !found.empty();
        },
        timeout);
    return found;
  }

  ros::NodeHandle nh_;
  ros::Subscriber log_sub_;
  std::vector<std::string> fatal_;
};

TEST_F(NodeParams, AControllerWithAParameterSetWrongFailsToLoadNamingTheParameter) {
  const std::vector<Fault> faults = {
      {"late_negative", "late_after", XmlRpc::XmlRpcValue(-1.0), ": must be > 0 [s]"},
      {"late_nan", "late_after", XmlRpc::XmlRpcValue(std::nan("")), ": must be > 0 [s]"},
      {"late_string", "late_after", XmlRpc::XmlRpcValue("0.5 ms"),
       ": must be a number, got '0.5 ms'"},
      {"state_negative", "state_rate", XmlRpc::XmlRpcValue(-1.0), ": must be >= 0 [Hz]"},
      {"state_string", "state_rate", XmlRpc::XmlRpcValue("nan"), ": must be a number, got 'nan'"},
      {"state_bool", "state_rate", XmlRpc::XmlRpcValue(true), ": must be a number, got '1'"},
      {"dispatch_number", "dispatch", XmlRpc::XmlRpcValue(1), ": must be a string, got '1'"},
  };
  for (const Fault& f : faults) {
    const std::string name = std::string("/params/") + f.nodelet;
    nh_.setParam(name + "/axis", "x");
    expectRefused(name, "pmfbc_motion/PmfbcNodelet", f.parameter, f.value, f.line);
  }
  // Without its axis, the same; without the machine config its designs are checked on, or with an
  // axis the config does not have, too.
  EXPECT_FALSE(load("/params/no_axis", "pmfbc_motion/DdobNodelet"));
  EXPECT_NE(fatalLine("/params/no_axis/axis: required"), "");
  nh_.setParam("/params/no_config/axis", "x");
  EXPECT_FALSE(load("/params/no_config", "pmfbc_motion/ZpetcNodelet"));
  EXPECT_NE(fatalLine("/params/no_config/config: required"), "");
  nh_.setParam("/params/axis_w/axis", "w");
  nh_.setParam("/params/axis_w/config", std::string(PMFBC_SOURCE_DIR) + "/config/dyna1007.yaml");
  EXPECT_FALSE(load("/params/axis_w", "pmfbc_motion/PmfbcNodelet"));
  EXPECT_NE(fatalLine("/params/axis_w/axis: 'w' is not an axis of"), "");
}

// The other nodes read through the same helper: the trajectory generator, with its machine config,
// given its lead as a word and as a fraction of a cycle too large once rounded.
TEST_F(NodeParams, TheTrajectoryGeneratorWithItsLeadSetWrongFailsToLoadNamingIt) {
  const std::string config = std::string(PMFBC_SOURCE_DIR) + "/config/dyna1007.yaml";
  const std::vector<std::pair<std::string, XmlRpc::XmlRpcValue>> leads = {
      {"lead_word", XmlRpc::XmlRpcValue("four")}, {"lead_rounded", XmlRpc::XmlRpcValue(7.6)}};
  const std::vector<std::string> lines = {": must be an integer, got 'four'",
                                          ": must be in [0, 7], got 8"};
  for (std::size_t i = 0; i < leads.size(); ++i) {
    const std::string name = "/params/" + leads[i].first;
    nh_.setParam(name + "/config", config);
    expectRefused(name, "pmfbc_motion/TrajectoryGeneratorNodelet", "lead", leads[i].second,
                  lines[i]);
  }
}

// The drive bridge and the contour monitor, with their machine config, each given a parameter of
// another type: a number as a word, an integer as a word, a string as a number.
TEST_F(NodeParams, TheBridgeAndTheMonitorWithAParameterOfAnotherTypeFailToLoadNamingIt) {
  struct Wrong {
    const char* nodelet;
    const char* type;
    const char* parameter;
    XmlRpc::XmlRpcValue value;
    const char* line;
  };
  const char* const bridge = "pmfbc_motion/DriveBridgeNodelet";
  const char* const monitor = "pmfbc_motion/ContourMonitorNodelet";
  const std::vector<Wrong> faults = {
      {"bridge_period", bridge, "period", XmlRpc::XmlRpcValue("1 ms"),
       ": must be a number, got '1 ms'"},
      {"bridge_hold", bridge, "overrun_hold", XmlRpc::XmlRpcValue("three"),
       ": must be an integer, got 'three'"},
      {"bridge_mode", bridge, "mode", XmlRpc::XmlRpcValue(1), ": must be a string, got '1'"},
      {"monitor_rate", monitor, "marker_rate", XmlRpc::XmlRpcValue("fast"),
       ": must be a number, got 'fast'"},
      {"monitor_frame", monitor, "frame_id", XmlRpc::XmlRpcValue(3), ": must be a string, got '3'"},
  };
  const std::string config = std::string(PMFBC_SOURCE_DIR) + "/config/dyna1007.yaml";
  for (const Wrong& f : faults) {
    const std::string name = std::string("/params/") + f.nodelet;
    nh_.setParam(name + "/config", config);
    expectRefused(name, f.type, f.parameter, f.value, f.line);
  }
}

TEST_F(NodeParams, TheSameControllerWithItsParametersRightLoads) {
  const std::string name = "/params/right";
  nh_.setParam(name + "/axis", "x");
  nh_.setParam(name + "/config", std::string(PMFBC_SOURCE_DIR) + "/config/dyna1007.yaml");
  nh_.setParam(name + "/late_after", 1e-3);
  nh_.setParam(name + "/state_rate", 20);  // an integer, for a rate in Hz: taken as a number
  ASSERT_TRUE(load(name, "pmfbc_motion/PmfbcNodelet"));
  test::spinUntil([] { return false; }, 0.5);
  for (const std::string& m : fatal_) EXPECT_EQ(m.find(name), std::string::npos) << m;
  nodelet::NodeletUnload unload;
  unload.request.name = name;
  ASSERT_TRUE(ros::service::call(std::string(kManager) + "/unload_nodelet", unload));
  EXPECT_TRUE(unload.response.success);
}

}  // namespace
}  // namespace pmfbc_motion

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_node_params");
  ros::NodeHandle nh;
  return RUN_ALL_TESTS();
}
