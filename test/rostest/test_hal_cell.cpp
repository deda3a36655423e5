// rostest: the whole ROS stack closed through LinuxCNC HAL (hal.test). (1) A line through the HAL
// loop: the positions the bridge recorded equal, sample for sample, the core library's simulation
// of the same loop (case vi designed on z^-1·V, the HAL plant's V, the transport delay of one
// sample), for a line during which the ROS side met every deadline (asserted; up to ten lines).
// (2) A drive-fault pin raised in HAL faults the stack with the axis named; recover is refused
// while it is up, and works once it is down. (3) The bridge unloaded mid-contour stops the axes in
// order (zero, disabled, no watchdog fault), and loaded again runs. (4) The ROS side frozen
// mid-contour: the component's watchdog stops the axes exactly watchdog-periods + 1 periods after
// the last command; the bridge is then faulted with the component's reason, and runs again after
// /cell/recover. (5) SIGTERM to the manager: the bridge stops the axes before the process ends.
#include <gtest/gtest.h>
#include <nodelet/NodeletLoad.h>
#include <nodelet/NodeletUnload.h>
#include <pmfbc_motion/BridgeStatus.h>
#include <pmfbc_motion/ContourReport.h>
#include <pmfbc_motion/RunContour.h>
#include <ros/ros.h>
#include <signal.h>
#include <std_srvs/Trigger.h>
#include <sys/ipc.h>
#include <sys/shm.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>

#include "pmfbc_motion/config/machine_config.hpp"
#include "pmfbc_motion/config/trajectory_config.hpp"
#include "pmfbc_motion/control/axis_controller.hpp"
#include "pmfbc_motion/hal/exchange.h"
#include "pmfbc_motion/path/contours.hpp"
#include "pmfbc_motion/path/trajectory.hpp"
#include "pmfbc_motion/plant/linear_axis.hpp"
#include "process.hpp"
#include "spin_until.hpp"

namespace pmfbc_motion {
namespace {

constexpr std::size_t kPreview = 8;
constexpr int kAttempts = 10;  // lines tried for one during which every deadline was met

// halcmd's answer (as root, HAL's uspace user and home, as scripts/hal_machine runs it).
std::string halcmd(const std::string& args) {
  const std::string cmd = "HOME=/tmp/pmfbc_hal_home RTAPI_UID=65534 halcmd -s " + args + " 2>&1";
  std::string out;
  if (FILE* p = popen(cmd.c_str(), "r")) {
    char buf[256];
    while (std::fgets(buf, sizeof(buf), p)) out += buf;
    pclose(p);
  }
  while (!out.empty() && (out.back() == '\n' || out.back() == ' ')) out.pop_back();
  return out;
}

// The component's shared memory, read-only.
const pmfbc_hal_exchange* exchange() {
  static const pmfbc_hal_exchange* x = [] {
    const int id = shmget(PMFBC_HAL_KEY, 0, 0);
    void* p = id < 0 ? reinterpret_cast<void*>(-1) : shmat(id, nullptr, SHM_RDONLY);
    return p == reinterpret_cast<void*>(-1) ? nullptr : static_cast<const pmfbc_hal_exchange*>(p);
  }();
  return x;
}

class HalCell : public ::testing::Test {
 protected:
  void SetUp() override {
    subs_.push_back(nh_.subscribe<BridgeStatus>(
        "/cell/bridge_status", 10000, [this](const BridgeStatus::ConstPtr& m) { status_ = *m; }));
    subs_.push_back(nh_.subscribe<ContourReport>(
        "/cell/report", 10,
        [this](const ContourReport::ConstPtr& m) { reports_[m->contour_id] = *m; }));
    ros::NodeHandle("~").getParam("config", config_);
    ros::NodeHandle("~").getParam("record", record_);
    ros::NodeHandle("~").getParam("watchdog_periods", watchdog_);
  }

  bool running(double timeout = 60) {
    return test::spinUntil(
        [&] { return status_.state == "running" && status_.mode == "hal" && status_.cycle > 600; },
        timeout);
  }

  RunContour line(double length, double feed, double angle = 0.5) {
    RunContour r;
    r.request.contour = "line";
    r.request.length = length;
    r.request.angle = angle;
    r.request.feed = feed;
    EXPECT_TRUE(ros::service::call("/cell/trajectory/run", r));
    EXPECT_TRUE(r.response.success) << r.response.message;
    return r;
  }

  // The cell running a line, 50 cycles into it: the component's memory and the manager's pid.
  void midLine(const pmfbc_hal_exchange** x, int* manager) {
    ASSERT_TRUE(running());
    *x = exchange();
    ASSERT_NE(*x, nullptr);
    *manager = test::pidOf("-f 'nodelet manager __name:=manager'");
    ASSERT_GT(*manager, 0) << "no nodelet manager process";
    const RunContour r = line(0.05, 0.02);
    ASSERT_TRUE(test::spinUntil([&] { return status_.cycle > r.response.start_cycle + 50; }, 30));
  }

  bool trigger(const std::string& service, std::string* message = nullptr) {
    std_srvs::Trigger t;
    EXPECT_TRUE(ros::service::call(service, t));
    if (message) *message = t.response.message;
    return t.response.success;
  }

  ros::NodeHandle nh_;
  std::vector<ros::Subscriber> subs_;
  BridgeStatus status_;
  std::map<std::uint32_t, ContourReport> reports_;
  std::string config_, record_;
  int watchdog_ = 20;
};

// The bridge's record: per cycle and axis (cycle, position, velocity).
std::map<std::int64_t, std::array<double, 2>> readRecord(const std::string& file) {
  std::map<std::int64_t, std::array<double, 2>> recorded;
  std::ifstream in(file, std::ios::binary);
  std::uint64_t cycle = 0;
  double position = 0.0, velocity = 0.0;
  std::size_t axis = 0;
  while (in.read(reinterpret_cast<char*>(&cycle), sizeof(cycle)) &&
         in.read(reinterpret_cast<char*>(&position), sizeof(position)) &&
         in.read(reinterpret_cast<char*>(&velocity), sizeof(velocity))) {
    recorded[static_cast<std::int64_t>(cycle)][axis] = position;
    axis = 1 - axis;
  }
  return recorded;
}

// The comparison holds only for a line during which the ROS side met every deadline: this VM
// sometimes stalls a process for more than the 8 ms deadline, and a held command is another loop.
// Such a line is run again (back and forth), up to kAttempts times in all: about one line in two
// saw a stall here.
TEST_F(HalCell, TheLoopThroughHalIsTheCoreSimulationSampleForSample) {
  ASSERT_TRUE(running()) << "the cell did not run through HAL: " << status_.state << " "
                         << status_.reason;
  ASSERT_NE(exchange(), nullptr) << "no pmfbc_bridge shared memory";
  const MachineConfig cfg = loadMachineConfig(config_);
  ASSERT_EQ(cfg.machine.transport_delay, 1u);
  const CellDesign d = designCell(cfg.machine, cfg.caseSpec("vi"));
  const double ts = cfg.machine.sample_time;
  bool compared_clean = false;
  for (int attempt = 0; attempt < kAttempts && !compared_clean; ++attempt) {
    const double angle = attempt % 2 == 0 ? 0.5 : 0.5 + M_PI;
    const std::string late_before = halcmd("getp pmfbc-bridge.0.late-commands");
    const std::uint64_t overruns_before = status_.overruns;
    const RunContour r = line(0.01, 0.05, angle);
    ASSERT_TRUE(r.response.success) << r.response.message;
    const std::int64_t s = static_cast<std::int64_t>(r.response.start_cycle);
    const std::int64_t e = static_cast<std::int64_t>(r.response.end_cycle);
    ASSERT_TRUE(test::spinUntil([&] { return reports_.count(r.response.contour_id) > 0; }, 120));
    const ContourReport report = reports_[r.response.contour_id];
    EXPECT_EQ(report.status, "complete");
    ASSERT_TRUE(
        test::spinUntil([&] { return static_cast<std::int64_t>(status_.cycle) > e + 320; }, 30));
    const std::string late_after = halcmd("getp pmfbc-bridge.0.late-commands");
    if (status_.overruns != overruns_before || late_after != late_before) {
      std::printf(
          "hal: line %d: the ROS side missed %lu deadlines (component late commands %s -> "
          "%s): not the simulated loop, again\n",
          attempt + 1, static_cast<unsigned long>(status_.overruns - overruns_before),
          late_before.c_str(), late_after.c_str());
      continue;
    }
    std::map<std::int64_t, std::array<double, 2>> recorded = readRecord(record_);
    ASSERT_TRUE(recorded.count(s - 100)) << "cycle " << s - 100 << " not recorded in " << record_;
    // The core: the same design, the same line from where the axes rest, LinearAxis on z^-1·V.
    const Eigen::Vector3d start(recorded[s - 100][0], recorded[s - 100][1], 0.0);
    const Trajectory tr({lineFrom(start, 0.01, angle)}, {0.05},
                        loadTrajectoryConfig(config_).limits, ts);
    ASSERT_EQ(static_cast<std::int64_t>(tr.cycles()), e - s + 1);
    std::vector<LinearAxis> axes;
    std::vector<AxisController> ctrl;
    for (std::size_t i = 0; i < 2; ++i) {
      axes.emplace_back(loopPlant(cfg.machine, i), start[static_cast<Eigen::Index>(i)]);
      ctrl.emplace_back(runtimeDesign(d.axes[i]), kPreview);
      ctrl.back().prime(start[static_cast<Eigen::Index>(i)]);
    }
    double worst = 0.0, moved = 0.0;
    std::int64_t compared = 0;
    for (std::int64_t k = s - 100; k <= e + 300; ++k) {
      ASSERT_TRUE(recorded.count(k)) << "cycle " << k << " not recorded";
      const Eigen::Vector3d ahead = tr.at(std::max<std::int64_t>(0, k + kPreview - s));
      for (std::size_t i = 0; i < 2; ++i) {
        const double p = axes[i].position();
        worst = std::max(worst, std::abs(recorded[k][i] - p));
        moved = std::max(moved, std::abs(p - start[static_cast<Eigen::Index>(i)]));
        const double v = axes[i].velocityPerSample() / ts;  // as the HAL plant's velocity-fb
        const double u = ctrl[i].step(ahead[static_cast<Eigen::Index>(i)], p, v * ts) / ts;
        axes[i].apply(u * ts);
      }
      ++compared;
    }
    std::printf(
        "hal: line %d, %ld cycles through HAL against the core simulation: largest "
        "position difference %.3g m (the axes moved %.1f mm); contour max %.2f um, "
        "tracking RMS %.2f um\n",
        attempt + 1, static_cast<long>(compared), worst, moved * 1e3, report.contour_max * 1e6,
        report.tracking_rms * 1e6);
    EXPECT_GT(moved, 0.008) << "the line moved the axes (10 mm at 0.5 rad: 8.8 mm in X)";
    EXPECT_LT(worst, 1e-9) << "the HAL loop is not the simulated loop";
    compared_clean = true;
  }
  EXPECT_TRUE(compared_clean) << "the ROS side missed a deadline during each of " << kAttempts
                              << " lines";
}

TEST_F(HalCell, ADriveFaultPinFaultsTheStackNamingTheAxis) {
  ASSERT_TRUE(running());
  ASSERT_EQ(halcmd("sets x-drive-fault 1"), "");
  ASSERT_TRUE(test::spinUntil([&] { return status_.state == "faulted"; }, 10));
  EXPECT_NE(status_.reason.find("axis x"), std::string::npos) << status_.reason;
  EXPECT_NE(status_.reason.find("drive fault"), std::string::npos) << status_.reason;
  EXPECT_EQ(halcmd("getp pmfbc-bridge.0.fault-reason"), "2");
  EXPECT_EQ(halcmd("getp pmfbc-bridge.0.axis.0.enable"), "FALSE");
  EXPECT_EQ(halcmd("getp pmfbc-bridge.0.axis.1.velocity-cmd"), "0");
  std::string why;
  EXPECT_FALSE(trigger("/cell/recover", &why)) << "recovered with the drive-fault pin up";
  EXPECT_NE(why.find("axis x"), std::string::npos) << why;
  ASSERT_EQ(halcmd("sets x-drive-fault 0"), "");
  EXPECT_TRUE(trigger("/cell/recover", &why)) << why;
  ASSERT_TRUE(test::spinUntil([&] { return status_.state == "running"; }, 10)) << status_.reason;
  // The component enables with the first command after the recover: a servo period or two.
  EXPECT_TRUE(
      test::spinUntil([] { return halcmd("getp pmfbc-bridge.0.axis.0.enable") == "TRUE"; }, 2.0));
  EXPECT_EQ(halcmd("getp pmfbc-bridge.0.fault"), "FALSE");
}

// The bridge unloaded mid-contour stops the axes in order: its last command zeroes every velocity
// and drops every enable within two servo periods, and the component knows it for a stop
// (bridge-stopped), not a lost bridge (no watchdog fault, however long nothing comes). The bridge
// loaded again runs at once and the next line runs.
TEST_F(HalCell, AnUnloadedBridgeStopsTheAxesInOrderAndALoadedOneRunsAgain) {
  ASSERT_TRUE(running());
  const pmfbc_hal_exchange* x = exchange();
  ASSERT_NE(x, nullptr);
  const RunContour r = line(0.05, 0.02);
  ASSERT_TRUE(test::spinUntil([&] { return status_.cycle > r.response.start_cycle + 50; }, 30));
  ASSERT_EQ(halcmd("getp pmfbc-bridge.0.axis.0.enable"), "TRUE");
  nodelet::NodeletUnload unload;
  unload.request.name = "/cell/bridge";
  ASSERT_TRUE(ros::service::call("/cell/manager/unload_nodelet", unload));
  ASSERT_TRUE(unload.response.success);
  ASSERT_TRUE(
      test::spinUntil([] { return halcmd("getp pmfbc-bridge.0.bridge-stopped") == "TRUE"; }, 2.0))
      << "the component did not take the bridge's stop";
  // Five times the watchdog's 20 periods of 10 ms: still a stop, not a fault.
  test::spinUntil([] { return false; }, 1.0);
  EXPECT_EQ(x->fault_code, static_cast<unsigned>(PMFBC_HAL_OK)) << "the watchdog tripped";
  EXPECT_EQ(halcmd("getp pmfbc-bridge.0.fault"), "FALSE");
  EXPECT_EQ(halcmd("getp pmfbc-bridge.0.ros-connected"), "FALSE");
  for (const char* a : {"0", "1"}) {
    EXPECT_EQ(halcmd(std::string("getp pmfbc-bridge.0.axis.") + a + ".velocity-cmd"), "0");
    EXPECT_EQ(halcmd(std::string("getp pmfbc-bridge.0.axis.") + a + ".enable"), "FALSE");
  }

  nodelet::NodeletLoad load;
  load.request.name = "/cell/bridge";
  load.request.type = "pmfbc_motion/DriveBridgeNodelet";
  ASSERT_TRUE(ros::service::call("/cell/manager/load_nodelet", load));
  ASSERT_TRUE(load.response.success);
  // The new bridge's numbering (the last status so far is the old one's), running.
  ASSERT_TRUE(test::spinUntil([&] { return status_.cycle < 1000; }, 30)) << status_.cycle;
  ASSERT_TRUE(running()) << status_.state << " " << status_.reason;
  EXPECT_TRUE(
      test::spinUntil([] { return halcmd("getp pmfbc-bridge.0.axis.0.enable") == "TRUE"; }, 2.0));
  EXPECT_EQ(halcmd("getp pmfbc-bridge.0.bridge-stopped"), "FALSE");
  const RunContour again = line(0.01, 0.05);
  ASSERT_TRUE(test::spinUntil([&] { return reports_.count(again.response.contour_id) > 0; }, 120));
  EXPECT_EQ(reports_[again.response.contour_id].status, "complete");
}

// The ROS side frozen mid-contour (the manager stopped, SIGSTOP: a hung or crashed process): the
// component's watchdog zeroes every command, drops enable and raises its fault exactly
// watchdog-periods + 1 periods after the last command; the manager going on finds the bridge
// faulted with the component's reason, and after /cell/recover the next line runs.
TEST_F(HalCell, TheWatchdogStopsTheAxesWhenTheRosSideFreezesAndRecoverRunsAgain) {
  const pmfbc_hal_exchange* x = nullptr;
  int manager = 0;
  ASSERT_NO_FATAL_FAILURE(midLine(&x, &manager));
  ASSERT_EQ(kill(manager, SIGSTOP), 0);
  // 20 periods of 10 ms, and some.
  const bool tripped = test::spinUntil([&] { return x->fault_code == PMFBC_HAL_WATCHDOG; }, 5);
  const std::string enable = halcmd("getp pmfbc-bridge.0.axis.0.enable");
  const std::string command = halcmd("getp pmfbc-bridge.0.axis.1.velocity-cmd");
  const std::string reason = halcmd("getp pmfbc-bridge.0.fault-reason");
  // Read while the manager is stopped: once it goes on, it writes commands again.
  const unsigned long long periods = x->fault_cycle - x->applied_cycle;
  ASSERT_EQ(kill(manager, SIGCONT), 0);
  ASSERT_TRUE(tripped) << "the watchdog did not trip: fault " << x->fault_code;
  EXPECT_EQ(periods, static_cast<unsigned long long>(watchdog_ + 1))
      << "the watchdog trips the period after watchdog-periods periods without a command";
  EXPECT_EQ(reason, "1");
  EXPECT_EQ(enable, "FALSE");
  EXPECT_EQ(command, "0");
  ASSERT_TRUE(test::spinUntil([&] { return status_.state == "faulted"; }, 30))
      << status_.state << " " << status_.reason;
  EXPECT_NE(status_.reason.find("watchdog"), std::string::npos) << status_.reason;
  std::string why;
  EXPECT_TRUE(trigger("/cell/recover", &why)) << why;
  ASSERT_TRUE(test::spinUntil([&] { return status_.state == "running"; }, 10)) << status_.reason;
  EXPECT_EQ(x->fault_code, static_cast<unsigned>(PMFBC_HAL_OK));
  // Two seconds for the process woken from SIGSTOP to catch up (its threads' backlog).
  const std::uint64_t back = status_.cycle;
  ASSERT_TRUE(test::spinUntil([&] { return status_.cycle > back + 200; }, 10));
  const RunContour again = line(0.01, 0.05);
  ASSERT_TRUE(test::spinUntil([&] { return reports_.count(again.response.contour_id) > 0; }, 120));
  EXPECT_EQ(reports_[again.response.contour_id].status, "complete");
  // Normally 1 um; a missed deadline (a held command) on this VM can add tens of um.
  EXPECT_LT(reports_[again.response.contour_id].contour_max, 50e-6) << "runs normally again";
}

// SIGTERM to the manager mid-contour (what systemd, kill, or roslaunch's second step sends): an
// orderly shutdown, in which the bridge stops the axes before the process ends. (The last test:
// the cell is gone afterwards; hal.test does not require the manager.)
TEST_F(HalCell, SigtermStopsTheAxesInOrderBeforeTheProcessEnds) {
  const pmfbc_hal_exchange* x = nullptr;
  int manager = 0;
  ASSERT_NO_FATAL_FAILURE(midLine(&x, &manager));
  ASSERT_EQ(halcmd("getp pmfbc-bridge.0.axis.0.enable"), "TRUE");
  ASSERT_EQ(kill(manager, SIGTERM), 0);
  ASSERT_TRUE(test::spinUntil([&] { return kill(manager, 0) != 0; }, 20.0))
      << "the manager did not end";
  EXPECT_EQ(halcmd("getp pmfbc-bridge.0.bridge-stopped"), "TRUE") << "not stopped by the bridge";
  EXPECT_EQ(x->fault_code, static_cast<unsigned>(PMFBC_HAL_OK)) << "the watchdog stopped them";
  for (const char* a : {"0", "1"}) {
    EXPECT_EQ(halcmd(std::string("getp pmfbc-bridge.0.axis.") + a + ".velocity-cmd"), "0");
    EXPECT_EQ(halcmd(std::string("getp pmfbc-bridge.0.axis.") + a + ".enable"), "FALSE");
  }
}

}  // namespace
}  // namespace pmfbc_motion

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_hal_cell");
  return RUN_ALL_TESTS();
}
