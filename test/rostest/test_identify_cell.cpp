// rostest: /cell/identify on the simulated cell in lockstep (friction on, 1 um encoder). Both axes
// identified through the drive bridge within 10 % of their true plants (eq. 5-6) up to 1000 rad/s,
// the plants file written loads as a design tool plants file (and scripts/identify_plot.py draws
// the measured and identified responses from the data beside it), the excitation never leaves its
// travel limit, and afterwards the cell runs the 5 m/min circle normally. Bad requests (unknown
// axis, zero amplitude, a travel limit too tight for the excitation) are refused with the reason
// and move nothing.
#include <gtest/gtest.h>
#include <pmfbc_motion/AxisFeedback.h>
#include <pmfbc_motion/BridgeStatus.h>
#include <pmfbc_motion/ContourReport.h>
#include <pmfbc_motion/Identify.h>
#include <pmfbc_motion/RunContour.h>
#include <ros/callback_queue.h>
#include <ros/ros.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <mutex>

#include "pmfbc_motion/config/machine_config.hpp"
#include "pmfbc_motion/identify/fit.hpp"
#include "spin_until.hpp"

namespace pmfbc_motion {
namespace {

TEST(IdentifyCell, BothAxesThroughTheBridgeWithinTenPercentAndTheCellRunsOn) {
  ros::NodeHandle nh;
  BridgeStatus status;
  std::map<std::uint32_t, ContourReport> reports;
  std::array<double, 2> start{NAN, NAN}, excursion{0.0, 0.0};
  bool exciting = false;  // a bridge status "exciting" came
  std::vector<ros::Subscriber> subs;
  subs.push_back(
      nh.subscribe<BridgeStatus>("/cell/bridge_status", 100, [&](const BridgeStatus::ConstPtr& m) {
        status = *m;
        exciting |= m->state == "exciting";
      }));
  subs.push_back(nh.subscribe<ContourReport>(
      "/cell/report", 10, [&](const ContourReport::ConstPtr& m) { reports[m->contour_id] = *m; }));
  // The feedback on a queue and thread of its own: it must be taken in while the (blocking)
  // identify call runs, or the bridge's outgoing queue to this node would overflow.
  ros::NodeHandle fb_nh;
  ros::CallbackQueue fb_queue;
  fb_nh.setCallbackQueue(&fb_queue);
  std::mutex fb_mutex;
  std::uint64_t fb_cycle = 0;
  std::vector<ros::Subscriber> fb_subs;  // destroyed before the queue they use
  for (std::size_t i = 0; i < 2; ++i)
    fb_subs.push_back(fb_nh.subscribe<AxisFeedback>(
        std::string("/cell/") + (i == 0 ? "x" : "y") + "/feedback", 100000,
        [&, i](const AxisFeedback::ConstPtr& m) {
          std::lock_guard<std::mutex> lock(fb_mutex);
          if (std::isnan(start[i])) start[i] = m->position;
          excursion[i] = std::max(excursion[i], std::abs(m->position - start[i]));
          fb_cycle = m->cycle;
        }));
  ros::AsyncSpinner fb_spinner(1, &fb_queue);
  fb_spinner.start();
  ASSERT_TRUE(test::spinUntil([&] { return status.state == "running" && status.cycle > 100; }, 60))
      << "the cell did not start";
  ASSERT_TRUE(ros::service::waitForService("/cell/identify", 30.0));

  const auto request = [](double amplitude, double travel, std::vector<std::string> axes) {
    Identify s;
    s.request.axes = std::move(axes);
    s.request.bias = 0.03;
    s.request.amplitude = amplitude;
    s.request.max_travel = travel;
    return s;
  };
  Identify bad = request(0.02, 0.3, {"q"});
  ASSERT_TRUE(ros::service::call("/cell/identify", bad));
  EXPECT_FALSE(bad.response.success);
  EXPECT_NE(bad.response.message.find("unknown axis 'q'"), std::string::npos)
      << bad.response.message;
  bad = request(0.0, 0.3, {});
  ASSERT_TRUE(ros::service::call("/cell/identify", bad));
  EXPECT_NE(bad.response.message.find("amplitude must be"), std::string::npos)
      << bad.response.message;
  bad = request(0.02, 0.05, {});
  ASSERT_TRUE(ros::service::call("/cell/identify", bad));
  EXPECT_NE(bad.response.message.find("more than max_travel"), std::string::npos)
      << bad.response.message;
  test::spinUntil([] { return false; }, 0.5);  // the statuses of the cycles since
  EXPECT_FALSE(exciting) << "a refused request moved nothing";

  const std::string file = "/tmp/pmfbc_identified_" + std::to_string(getpid()) + ".yaml";
  Identify id = request(0.02, 0.3, {});
  id.request.plants_file = file;
  {
    std::lock_guard<std::mutex> lock(fb_mutex);
    std::fill(start.begin(), start.end(), NAN);
    std::fill(excursion.begin(), excursion.end(), 0.0);
  }
  ASSERT_TRUE(ros::service::call("/cell/identify", id));
  ASSERT_TRUE(id.response.success) << id.response.message;
  std::printf("identify: %s\n", id.response.message.c_str());
  ASSERT_TRUE(test::spinUntil([&] { return exciting; }, 10)) << "no status said exciting";
  ASSERT_TRUE(test::spinUntil(
      [&] {
        std::lock_guard<std::mutex> lock(fb_mutex);
        return fb_cycle + 10 >= status.cycle;
      },
      10))
      << "the feedback did not catch up";
  {
    std::lock_guard<std::mutex> lock(fb_mutex);
    for (double x : excursion) EXPECT_LE(x, 0.3) << "the excitation left its travel limit";
    EXPECT_GT(excursion[0], 0.05) << "x moved";
    EXPECT_GT(excursion[1], 0.05) << "y moved";
  }

  std::string config;
  ASSERT_TRUE(ros::NodeHandle("~").getParam("config", config));
  const MachineModel truth = loadMachineConfig(config).machine;
  const MachineModel found = loadPlantsFile(file);
  ASSERT_EQ(found.axis_names, truth.axis_names);
  for (std::size_t i = 0; i < 2; ++i) {
    const double err = frequencyResponseError(found.plants[i], truth.plants[i], 1000.0);
    EXPECT_LT(err, 0.10) << truth.axis_names[i];
    std::printf("identify %s through the bridge: within %.2f %% of the true plant\n",
                truth.axis_names[i].c_str(), err * 100);
  }

  // The responses drawn from the data written beside the plants file.
  const std::string png = file + ".png";
  const std::string plot = std::string("/usr/bin/python3 ") + PMFBC_SOURCE_DIR +
                           "/scripts/identify_plot.py " + file + " " + png + " " + config;
  ASSERT_EQ(std::system(plot.c_str()), 0) << plot;
  std::ifstream image(png, std::ios::binary | std::ios::ate);
  EXPECT_GT(static_cast<long>(image.tellg()), 10000L) << png;

  ASSERT_TRUE(test::spinUntil([&] { return status.state == "running"; }, 10)) << status.reason;
  RunContour c;
  c.request.contour = "circle";
  c.request.feed = 5.0 / 60.0;
  c.request.radius = 0.03;
  ASSERT_TRUE(ros::service::call("/cell/trajectory/run", c));
  ASSERT_TRUE(c.response.success) << c.response.message;
  ASSERT_TRUE(test::spinUntil([&] { return reports.count(c.response.contour_id) > 0; }, 60));
  EXPECT_EQ(reports[c.response.contour_id].status, "complete");
  EXPECT_LT(reports[c.response.contour_id].contour_max, 0.05e-3) << "the cell runs on normally";
}

}  // namespace
}  // namespace pmfbc_motion

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_identify_cell");
  return RUN_ALL_TESTS();
}
