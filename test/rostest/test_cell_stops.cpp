// rostest: the whole cell in lockstep (cell.launch) losing the nodes it runs on, while a contour
// runs. It never ends; it halts (zero commands to the drives) where the motion needs the lost
// node, and runs again once that is back:
//   - the trajectory generator unloaded mid-contour, three times (its callback thread had published
//     on publishers being destroyed: the manager aborted), loaded again each time;
//   - the cell designer killed (SIGKILL; it was a required node, and the launch ended with the
//     last commands on the drives): the contour goes on, scripts/supervise starts the designer
//     again, the new one designs the case in force again (the same coefficients) and goes on
//     from its id (a case it selects is accepted by every block).
#include <gtest/gtest.h>
#include <nodelet/NodeletLoad.h>
#include <nodelet/NodeletUnload.h>
#include <pmfbc_motion/AxisCommand.h>
#include <pmfbc_motion/BridgeStatus.h>
#include <pmfbc_motion/CellDesignCoefficients.h>
#include <pmfbc_motion/ContourReport.h>
#include <pmfbc_motion/RunContour.h>
#include <pmfbc_motion/SelectCase.h>
#include <ros/ros.h>
#include <signal.h>
#include <std_srvs/Trigger.h>

#include <map>
#include <string>

#include "process.hpp"
#include "run_contour.hpp"
#include "spin_until.hpp"

namespace pmfbc_motion {
namespace {

class CellStops : public ::testing::Test {
 protected:
  void SetUp() override {
    subs_.push_back(nh_.subscribe<BridgeStatus>(
        "/cell/bridge_status", 1000, [this](const BridgeStatus::ConstPtr& m) { status_ = *m; }));
    subs_.push_back(nh_.subscribe<AxisCommand>(
        "/cell/x/applied_command", 100000,
        [this](const AxisCommand::ConstPtr& m) { applied_[m->cycle] = m->velocity; }));
    subs_.push_back(nh_.subscribe<ContourReport>(
        "/cell/report", 10,
        [this](const ContourReport::ConstPtr& m) { reports_[m->contour_id] = *m; }));
    subs_.push_back(nh_.subscribe<CellDesignCoefficients>(
        "/cell/design", 10,
        [this](const CellDesignCoefficients::ConstPtr& m) { designs_[m->design_id] = *m; }));
    ASSERT_TRUE(test::spinUntil([&] { return status_.cycle > 1000; }, 60.0))
        << "the cell did not start";
  }

  // Recover until running (a block resyncs once the references are back), within `timeout`.
  void runningAgain(double timeout = 30.0) {
    std::string last;
    const bool running = test::spinUntil(
        [&] {
          if (status_.state == "running") return true;
          std_srvs::Trigger t;
          if (ros::service::call("/cell/recover", t)) last = t.response.message;
          test::spinUntil([] { return false; }, 0.3);
          return false;
        },
        timeout);
    ASSERT_TRUE(running) << status_.state << " (" << status_.reason << "); recover: " << last;
  }

  // A slow circle (60 mm/min): still running long after the test acts on the cell.
  void startSlowCircle() {
    RunContour slow = test::circle(0.03, 0.06 / 60.0);
    ASSERT_TRUE(ros::service::call("/cell/trajectory/run", slow));
    ASSERT_TRUE(slow.response.success) << slow.response.message;
    const std::uint64_t start = slow.response.start_cycle;
    ASSERT_TRUE(test::spinUntil([&] { return status_.cycle > start + 500; }, 30.0));
  }

  // Halted or faulted, naming `why`, within `timeout`; every command applied after it zero, and
  // the cycle goes on (the manager lives).
  void haltedSafely(const std::string& why, double timeout) {
    ASSERT_TRUE(test::spinUntil([&] { return status_.state != "running"; }, timeout))
        << "still running";
    EXPECT_NE(status_.reason.find(why), std::string::npos) << status_.reason;
    const std::uint64_t at = status_.fault_cycle;
    ASSERT_TRUE(test::spinUntil([&] { return status_.cycle > at + 300; }, 20.0))
        << "the cycle stopped at " << status_.cycle << ": the manager is gone?";
    ASSERT_TRUE(test::spinUntil([&] { return applied_.count(at + 200) > 0; }, 10.0));
    for (std::uint64_t k = at + 1; k <= at + 200; ++k) {
      if (applied_.count(k) == 0) continue;
      ASSERT_EQ(applied_.at(k), 0.0) << "cycle " << k << " while halted";
    }
  }

  void contourRuns() {
    RunContour line = test::line(0.005, 0.3);
    const ContourReport report = test::runContour(line, reports_, 60.0);
    EXPECT_EQ(report.status, "complete");
    EXPECT_LT(report.contour_rms, 50e-6);
  }

  ros::NodeHandle nh_;
  std::vector<ros::Subscriber> subs_;
  BridgeStatus status_;
  std::map<std::uint64_t, double> applied_;
  std::map<std::uint32_t, ContourReport> reports_;
  std::map<std::uint32_t, CellDesignCoefficients> designs_;
};

TEST_F(CellStops, TheGeneratorUnloadedMidContourHaltsTheCellWhichRunsWhenItIsBack) {
  for (int round = 0; round < 3; ++round) {
    SCOPED_TRACE("round " + std::to_string(round));
    runningAgain();
    startSlowCircle();
    nodelet::NodeletUnload unload;
    unload.request.name = "/cell/trajectory_generator";
    ASSERT_TRUE(ros::service::call("/cell/manager/unload_nodelet", unload));
    ASSERT_TRUE(unload.response.success);
    // Halted by the bridge (the generator gone) or faulted (the commands missing), whichever
    // comes first; both zero the drives.
    haltedSafely("", 10.0);
    EXPECT_TRUE(status_.reason.find("trajectory generator is gone") != std::string::npos ||
                status_.reason.find("no command") != std::string::npos)
        << status_.reason;
    nodelet::NodeletLoad load;
    load.request.name = "/cell/trajectory_generator";
    load.request.type = "pmfbc_motion/TrajectoryGeneratorNodelet";
    ASSERT_TRUE(ros::service::call("/cell/manager/load_nodelet", load));
    ASSERT_TRUE(load.response.success);
    runningAgain();
    contourRuns();
  }
}

TEST_F(CellStops, AKilledDesignerIsStartedAgainAndGoesOnFromTheDesignInForce) {
  runningAgain();
  // A case selected before the kill: the one the new designer must go on with.
  SelectCase select;
  select.request.case_name = "v";
  ASSERT_TRUE(ros::service::call("/cell/designer/select_case", select));
  ASSERT_TRUE(select.response.success) << select.response.message;
  const std::uint32_t in_force = select.response.design_id;
  ASSERT_TRUE(test::spinUntil([&] { return designs_.count(in_force) > 0; }, 10.0));
  const int pid = test::pidOf("-x cell_designer");
  ASSERT_GT(pid, 0) << "no cell_designer process";
  RunContour circle = test::circle(0.005);
  ASSERT_TRUE(ros::service::call("/cell/trajectory/run", circle));
  ASSERT_TRUE(circle.response.success) << circle.response.message;
  ASSERT_EQ(kill(pid, SIGKILL), 0);
  // The contour goes on: nothing in the loop needs the designer.
  ASSERT_TRUE(test::spinUntil([&] { return reports_.count(circle.response.contour_id) > 0; }, 60))
      << "no report of the contour run while the designer was killed";
  EXPECT_EQ(reports_[circle.response.contour_id].status, "complete") << status_.reason;
  EXPECT_EQ(status_.state, "running") << status_.reason;
  // Started again, a new process, with the design in force again (the same case).
  ASSERT_TRUE(test::spinUntil(
      [&] { return test::pidOf("-x cell_designer") > 0 && test::pidOf("-x cell_designer") != pid; },
      20.0))
      << "the designer was not started again";
  ASSERT_TRUE(test::spinUntil([&] { return designs_.rbegin()->first > in_force; }, 20.0))
      << "the new designer published no design after " << in_force;
  const CellDesignCoefficients& again = designs_.rbegin()->second;
  EXPECT_EQ(again.case_name, "v");
  EXPECT_GT(again.switch_cycle, designs_.at(in_force).switch_cycle) << "switched at once";
  ASSERT_EQ(again.axes.size(), designs_.at(in_force).axes.size());
  for (std::size_t i = 0; i < again.axes.size(); ++i)
    EXPECT_EQ(again.axes[i], designs_.at(in_force).axes[i]) << "axis " << i << ": not the same";
  // Its designs are newer than those in force: accepted by every block.
  ASSERT_TRUE(ros::service::waitForService("/cell/designer/select_case", ros::Duration(10.0)));
  select.request.case_name = "vi";
  ASSERT_TRUE(ros::service::call("/cell/designer/select_case", select));
  EXPECT_TRUE(select.response.success) << select.response.message;
  EXPECT_GT(select.response.design_id, in_force);
  contourRuns();
}

}  // namespace
}  // namespace pmfbc_motion

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_cell_stops");
  return RUN_ALL_TESTS();
}
