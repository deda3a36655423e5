// rostest: a controller nodelet (y's DDOB, or y's fused chain with fused:=true) unloaded
// mid-contour. The bridge must fault with the missing axis named and zero every command, the
// trajectory generator abort the contour, and /cell/recover be refused while the command is
// missing. With the nodelet loaded again (it takes the latched design), recover works and the next
// contour runs to a complete report. Then the bridge nodelet is unloaded and loaded again: its
// cycle numbering starts at 0 again and every controller, the generator and the monitor follow it;
// the axes stay at rest (every command of the new numbering's first cycles is exactly zero) and the
// same contour runs as before.
#include <gtest/gtest.h>
#include <nodelet/NodeletLoad.h>
#include <nodelet/NodeletUnload.h>
#include <pmfbc_motion/AxisCommand.h>
#include <pmfbc_motion/BridgeStatus.h>
#include <pmfbc_motion/ContourReport.h>
#include <pmfbc_motion/RunContour.h>
#include <pmfbc_motion/TrajectoryEvent.h>
#include <ros/ros.h>
#include <std_srvs/Trigger.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "run_contour.hpp"
#include "spin_until.hpp"

namespace pmfbc_motion {
namespace {

// Runs the 20 mm line at 5 m/min and `angle` [rad]; its report, or an empty one after a failure.
ContourReport runLine(const std::map<std::uint32_t, ContourReport>& reports, double angle) {
  RunContour line = test::line(0.02, angle);
  return test::runContour(line, reports, 60);
}

TEST(CellFaults, AControllerUnloadedMidContourHaltsSafelyAndTheCellRecoversWhenItIsBack) {
  ros::NodeHandle nh;
  BridgeStatus status;
  BridgeStatus first_fault;
  std::map<std::uint32_t, ContourReport> reports;
  std::vector<TrajectoryEvent> events;
  std::map<std::uint64_t, double> applied_y;
  std::vector<ros::Subscriber> subs;
  subs.push_back(
      nh.subscribe<BridgeStatus>("/cell/bridge_status", 100, [&](const BridgeStatus::ConstPtr& m) {
        status = *m;
        if (m->state == "faulted" && first_fault.state.empty()) first_fault = *m;
      }));
  subs.push_back(nh.subscribe<ContourReport>(
      "/cell/report", 10, [&](const ContourReport::ConstPtr& m) { reports[m->contour_id] = *m; }));
  subs.push_back(nh.subscribe<TrajectoryEvent>(
      "/cell/trajectory/events", 10,
      [&](const TrajectoryEvent::ConstPtr& m) { events.push_back(*m); }));
  subs.push_back(nh.subscribe<AxisCommand>(
      "/cell/y/applied_command", 100000,
      [&](const AxisCommand::ConstPtr& m) { applied_y[m->cycle] = m->velocity; }));
  ASSERT_TRUE(test::spinUntil([&] { return status.state == "running" && status.cycle > 100; }, 60))
      << "the cell did not start";

  // 60 mm/min, 189,000 cycles: still running when the unload lands, however fast the cell runs
  // (at 0.6 m/min a cell at ~34,000 cycles/s would be through it in 0.6 s).
  RunContour slow;
  slow.request.contour = "circle";
  slow.request.feed = 0.06 / 60.0;
  slow.request.radius = 0.03;
  ASSERT_TRUE(ros::service::call("/cell/trajectory/run", slow));
  ASSERT_TRUE(slow.response.success) << slow.response.message;
  ASSERT_TRUE(test::spinUntil([&] { return status.cycle > slow.response.start_cycle + 1000; }, 60));

  // y's DDOB, or with the fused chain (cell_faults.test fused:=true) y's whole chain.
  std::string controller;
  std::string controller_type;
  ros::NodeHandle("~").param<std::string>("controller", controller, "/cell/y/ddob");
  ros::NodeHandle("~").param<std::string>("controller_type", controller_type,
                                          "pmfbc_motion/DdobNodelet");
  nodelet::NodeletUnload unload;
  unload.request.name = controller;
  ASSERT_TRUE(ros::service::call("/cell/manager/unload_nodelet", unload));
  ASSERT_TRUE(unload.response.success);
  ASSERT_TRUE(test::spinUntil([&] { return !first_fault.state.empty(); }, 30)) << "no fault";
  EXPECT_NE(first_fault.reason.find("no command from axis y"), std::string::npos)
      << first_fault.reason;
  const auto aborted = [&] {
    for (const TrajectoryEvent& e : events)
      if (e.event == TrajectoryEvent::ABORTED && e.contour_id == slow.response.contour_id)
        return true;
    return false;
  };
  ASSERT_TRUE(test::spinUntil(aborted, 10)) << "the contour was not aborted";
  // Zero commands to y after the fault while the nodelet is gone.
  const std::uint64_t f = first_fault.fault_cycle;
  ASSERT_TRUE(test::spinUntil([&] { return applied_y.count(f + 50) > 0; }, 30));
  for (std::uint64_t k = f + 1; k <= f + 50; ++k)
    if (applied_y.count(k)) {
      ASSERT_EQ(applied_y[k], 0.0) << "cycle " << k;
    }
  std_srvs::Trigger recover;
  ASSERT_TRUE(ros::service::call("/cell/recover", recover));
  EXPECT_FALSE(recover.response.success) << "recover while the command is missing";

  nodelet::NodeletLoad load;
  load.request.name = controller;
  load.request.type = controller_type;
  ASSERT_TRUE(ros::service::call("/cell/manager/load_nodelet", load));
  ASSERT_TRUE(load.response.success);
  ASSERT_TRUE(test::spinUntil(
      [&] {
        std_srvs::Trigger t;
        return ros::service::call("/cell/recover", t) && t.response.success;
      },
      30))
      << "recover refused after the nodelet is back: " << status.reason;
  ASSERT_TRUE(test::spinUntil([&] { return status.state == "running"; }, 10)) << status.reason;

  const ContourReport r = runLine(reports, 0.0);
  EXPECT_EQ(r.status, "complete");
  EXPECT_LT(r.contour_max, 0.05e-3) << "the next contour runs normally";
  EXPECT_EQ(status.state, "running") << status.reason;
}

TEST(CellFaults, ARestartedBridgeStartsANewCycleNumberingThatTheCellFollowsBumplessly) {
  ros::NodeHandle nh;
  BridgeStatus status;
  std::map<std::uint32_t, ContourReport> reports;
  bool restarted = false;
  std::map<std::uint64_t, double> command;  // the largest |command| of both axes, per cycle
  std::vector<ros::Subscriber> subs;
  std::uint64_t old_cycle = 0;
  bool renumbered = false;  // a status of the new numbering came
  ros::WallTime loaded;     // when the new bridge was asked for
  subs.push_back(
      nh.subscribe<BridgeStatus>("/cell/bridge_status", 100, [&](const BridgeStatus::ConstPtr& m) {
        status = *m;
        if (!restarted) return;
        // The new numbering: a cycle below the old one's, or (when this node's link to the new
        // publisher came late, past that cycle) a cycle 0 younger than the request to load.
        const double since_cycle0 = m->cycle_rate > 0.0 ? m->cycle / m->cycle_rate : 1e9;
        if (m->cycle < old_cycle || since_cycle0 <= (ros::WallTime::now() - loaded).toSec())
          renumbered = true;
      }));
  subs.push_back(nh.subscribe<ContourReport>(
      "/cell/report", 10, [&](const ContourReport::ConstPtr& m) { reports[m->contour_id] = *m; }));
  for (const char* axis : {"x", "y"})
    subs.push_back(nh.subscribe<AxisCommand>(
        // The controllers' output (their publishers stay while the bridge is away).
        std::string("/cell/") + axis + "/command", 100000, [&](const AxisCommand::ConstPtr& m) {
          if (!restarted || m->cycle >= old_cycle) return;  // not of the old numbering
          auto [it, fresh] = command.emplace(m->cycle, 0.0);
          (void)fresh;
          it->second = std::max(it->second, std::abs(m->velocity));
        }));
  ASSERT_TRUE(test::spinUntil([&] { return status.state == "running" && status.cycle > 0; }, 60))
      << "the cell is not running: " << status.reason;
  const ContourReport before = runLine(reports, 0.5);
  ASSERT_EQ(before.status, "complete");
  old_cycle = status.cycle;

  nodelet::NodeletUnload unload;
  unload.request.name = "/cell/bridge";
  ASSERT_TRUE(ros::service::call("/cell/manager/unload_nodelet", unload));
  ASSERT_TRUE(unload.response.success);
  test::spinUntil([] { return false; }, 0.5);  // the old bridge's last messages, still in flight
  restarted = true;
  loaded = ros::WallTime::now();
  nodelet::NodeletLoad load;
  load.request.name = "/cell/bridge";
  load.request.type = "pmfbc_motion/DriveBridgeNodelet";
  ASSERT_TRUE(ros::service::call("/cell/manager/load_nodelet", load));
  ASSERT_TRUE(load.response.success);
  ASSERT_TRUE(test::spinUntil([&] { return renumbered && command.count(1000); }, 60))
      << "the cell did not run on after the bridge restarted: cycle " << status.cycle << ", "
      << status.state << " " << status.reason << "; old numbering ended at " << old_cycle
      << ", a status of the new one seen: " << renumbered
      << ", commands of the new one: " << command.size();
  EXPECT_EQ(status.state, "running") << status.reason;
  for (std::uint64_t k = 0; k <= 1000; ++k) {
    ASSERT_TRUE(command.count(k)) << "no command for cycle " << k << " of the new numbering";
    ASSERT_EQ(command[k], 0.0) << "the axes at rest must get zero commands, cycle " << k;
  }
  const ContourReport after = runLine(reports, 0.5);
  EXPECT_EQ(after.status, "complete");
  EXPECT_EQ(after.samples, before.samples);
  // The same line as before the restart, from another start point: its micrometre figures differ
  // with where the 1 um encoder quantisation falls, so they are checked for size, not equality.
  EXPECT_LT(after.contour_max, 0.05e-3) << "the contour after the restart runs normally";
  EXPECT_LT(after.tracking_rms, 5e-6);
  EXPECT_LT(before.tracking_rms, 5e-6);
}

}  // namespace
}  // namespace pmfbc_motion

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_cell_faults");
  return RUN_ALL_TESTS();
}
