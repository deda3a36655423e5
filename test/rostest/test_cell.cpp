// rostest: the whole cell on the paper's 5 m/min circle through ROS, in lockstep. Selects cases
// (i), (v), (vi) and the pid_ff baseline on the running cell (/cell/designer/select_case), runs
// the circle for each (/cell/trajectory/run) and checks the monitor's reports against the paper's
// orderings: case (vi) tracks below 1/100 of case (i)'s RMS error, case (v) contours below 1/3 of
// case (i)'s, the baseline within its expected figures and above case (vi), case (vii) below
// half of its contour and tracking error; every
// report is complete and finite with one sample per cycle; the per-cycle errors and the rviz
// markers are published with finite values in the machine frame.
#include <diagnostic_msgs/DiagnosticArray.h>
#include <gtest/gtest.h>
#include <pmfbc_motion/AxisFeedback.h>
#include <pmfbc_motion/CellDesignCoefficients.h>
#include <pmfbc_motion/ContourError.h>
#include <pmfbc_motion/ContourReport.h>
#include <pmfbc_motion/RunContour.h>
#include <pmfbc_motion/SelectCase.h>
#include <ros/ros.h>
#include <visualization_msgs/MarkerArray.h>

#include <atomic>
#include <cmath>
#include <map>
#include <thread>
#include <vector>

#include "run_contour.hpp"
#include "spin_until.hpp"

namespace pmfbc_motion {
namespace {

class Cell {
 public:
  Cell() {
    subs_.push_back(nh_.subscribe<ContourReport>(
        "/cell/report", 10,
        [this](const ContourReport::ConstPtr& m) { reports_[m->contour_id] = *m; }));
    subs_.push_back(nh_.subscribe<CellDesignCoefficients>(
        "/cell/design", 10,
        [this](const CellDesignCoefficients::ConstPtr& m) { designs_[m->design_id] = *m; }));
    subs_.push_back(nh_.subscribe<AxisFeedback>(
        "/cell/x/feedback", 1000, [this](const AxisFeedback::ConstPtr& m) { cycle_ = m->cycle; }));
    subs_.push_back(nh_.subscribe<ContourError>(
        "/cell/contour_error", 100000, [this](const ContourError::ConstPtr& m) {
          ++errors_[m->contour_id];
          if (!std::isfinite(m->contour_error) || !std::isfinite(m->tracking_error) ||
              m->tracking_error_axis.size() != 2)
            ++bad_errors_;
        }));
    subs_.push_back(nh_.subscribe<visualization_msgs::MarkerArray>(
        "/cell/contour_markers", 10,
        [this](const visualization_msgs::MarkerArray::ConstPtr& m) { markers_ = *m; }));
    subs_.push_back(nh_.subscribe<diagnostic_msgs::DiagnosticArray>(
        "/diagnostics", 100, [this](const diagnostic_msgs::DiagnosticArray::ConstPtr& m) {
          for (const auto& st : m->status)
            for (const auto& kv : st.values) diagnostics_[st.name][kv.key] = kv.value;
        }));
  }

  template <typename Done>
  bool spinUntil(Done done, double timeout = 60.0) {
    return test::spinUntil(done, timeout);
  }

  // Selects the case and waits until every block runs it (past its switch cycle and blend).
  void select(const std::string& name) {
    SelectCase s;
    s.request.case_name = name;
    ASSERT_TRUE(ros::service::call("/cell/designer/select_case", s));
    ASSERT_TRUE(s.response.success) << s.response.message;
    const std::uint32_t id = s.response.design_id;
    ASSERT_TRUE(spinUntil([&] {
      return designs_.count(id) &&
             cycle_ > designs_[id].switch_cycle + designs_[id].blend_cycles + 50;
    })) << "case "
        << name << " never came into force";
  }

  ContourReport circle(std::uint64_t* planned_samples) {
    RunContour r = test::circle(0.03);
    const ContourReport report = test::runContour(r, reports_, 120.0);
    *planned_samples = r.response.end_cycle - r.response.start_cycle + 1 + 300;
    return report;
  }

  ros::NodeHandle nh_;
  std::vector<ros::Subscriber> subs_;
  std::map<std::uint32_t, ContourReport> reports_;
  std::map<std::uint32_t, CellDesignCoefficients> designs_;
  std::uint64_t cycle_ = 0;
  std::map<std::uint32_t, std::uint64_t> errors_;  // per contour
  std::uint64_t bad_errors_ = 0;
  visualization_msgs::MarkerArray markers_;
  std::map<std::string, std::map<std::string, std::string>> diagnostics_;  // status -> key -> value
};

void expectComplete(const ContourReport& r, const std::string& case_name, std::uint64_t samples) {
  EXPECT_EQ(r.status, "complete");
  EXPECT_EQ(r.case_name, case_name);
  EXPECT_EQ(r.name, "circle");
  EXPECT_TRUE(r.circle);
  EXPECT_EQ(r.samples, samples) << "one sample per cycle, first reference to settle";
  EXPECT_NEAR(r.feed, 5.0 / 60.0, 1e-12);
  for (double v : {r.contour_rms, r.contour_max, r.tracking_rms, r.tracking_max, r.roundness,
                   r.circular_deviation}) {
    EXPECT_TRUE(std::isfinite(v));
    EXPECT_GT(v, 0.0);
  }
  EXPECT_LE(r.contour_rms, r.contour_max);
  ASSERT_EQ(r.tracking_rms_axis.size(), 2u);
}

TEST(Cell, ThePapersOrderingsOnTheFastCircleThroughTheRosStack) {
  Cell c;
  ASSERT_TRUE(c.spinUntil([&] { return c.cycle_ > 100 && !c.designs_.empty(); }))
      << "the cell did not start";
  std::uint64_t n = 0;
  const ContourReport i = c.circle(&n);
  expectComplete(i, "i", n);
  // DESIGN.md's independent simulation of case (i): 0.14 mm RMS contour, 0.43 mm roundness,
  // 1.1 mm RMS tracking (paper: 0.13, 0.41, 1.02).
  EXPECT_NEAR(i.contour_rms, 0.14e-3, 0.015e-3);
  EXPECT_NEAR(i.roundness, 0.43e-3, 0.04e-3);
  EXPECT_NEAR(i.tracking_rms, 1.1e-3, 0.1e-3);

  // Markers of case (i)'s whole circle, in the machine frame with finite points. The markers are
  // a snapshot at 20 Hz on a connection of their own: one taken during the circle may arrive
  // after the report (it did in CI, with 200 of its points, behind this node's flood of
  // feedback and errors), so wait for the snapshot with every sample of the report. The circle
  // has fewer cycles than max_marker_points, so no sample is decimated away.
  const auto actual_points = [&]() -> std::size_t {
    for (const auto& m : c.markers_.markers)
      if (m.ns == "actual") return m.points.size();
    return 0;
  };
  c.markers_ = visualization_msgs::MarkerArray();
  c.spinUntil([&] { return actual_points() >= i.samples; }, 10.0);
  ASSERT_GE(c.markers_.markers.size(), 4u) << "no markers";
  std::map<std::string, const visualization_msgs::Marker*> by_ns;
  for (const auto& m : c.markers_.markers) by_ns[m.ns] = &m;
  for (const char* ns : {"programmed", "actual", "error_magnified", "tool"}) {
    ASSERT_TRUE(by_ns.count(ns)) << "marker " << ns;
    EXPECT_EQ(by_ns[ns]->header.frame_id, "machine") << ns;
    for (const auto& p : by_ns[ns]->points)
      ASSERT_TRUE(std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z)) << ns;
  }
  EXPECT_EQ(by_ns["actual"]->points.size(), i.samples) << "one point per measured cycle";
  EXPECT_EQ(by_ns["actual"]->colors.size(), by_ns["actual"]->points.size());
  EXPECT_EQ(by_ns["error_magnified"]->points.size(), by_ns["actual"]->points.size());
  EXPECT_GT(by_ns["programmed"]->points.size(), 180u);

  c.select("v");
  const ContourReport v = c.circle(&n);
  expectComplete(v, "v", n);
  c.select("vi");
  const ContourReport vi = c.circle(&n);
  expectComplete(vi, "vi", n);
  EXPECT_LT(v.contour_rms, i.contour_rms / 3.0) << "DDOB: contour error below a third of (i)'s";
  EXPECT_LT(vi.tracking_rms, i.tracking_rms / 100.0) << "ZPETC: tracking below 1/100 of (i)'s";
  EXPECT_LT(vi.contour_rms, v.contour_rms);
  // The conventional baseline, LinuxCNC's pid with feedforward tuned at Ms <= 2 (pid_ff), through
  // the same blocks: its design carries the feedforward; about 2.4 um RMS contour and 2.7 um RMS
  // tracking (pmfbc_design --tune-pid's simulation: 1.5 and 2.2 um RMS tracking on x and y);
  // case (vi), less robust (Ms 2.5-2.7), contours and tracks below it.
  c.select("pid_ff");
  const std::uint32_t pid_design = c.designs_.rbegin()->first;
  ASSERT_EQ(c.designs_[pid_design].case_name, "pid_ff");
  for (const AxisCoefficients& a : c.designs_[pid_design].axes) {
    EXPECT_EQ(a.feedforward_num.size(), 3u) << a.axis << ": FF1 and FF2 as an FIR";
    EXPECT_EQ(a.feedback_den.size(), 2u) << a.axis << ": the integral";
  }
  const ContourReport pid = c.circle(&n);
  expectComplete(pid, "pid_ff", n);
  EXPECT_NEAR(pid.contour_rms, 2.4e-6, 0.6e-6);
  EXPECT_NEAR(pid.tracking_rms, 2.7e-6, 0.6e-6);
  EXPECT_LT(vi.contour_rms, pid.contour_rms);
  EXPECT_LT(vi.tracking_rms, pid.tracking_rms);
  // Case (vii), beyond the paper at Ms <= 2 (test_pid_ff checks its margins): below half the
  // baseline's contour and tracking error (run here after the other cases: 0.89 um RMS contour;
  // from a launch of its own, as in scripts/accuracy, 0.70 um, a third of the baseline's).
  c.select("vii");
  const ContourReport vii = c.circle(&n);
  expectComplete(vii, "vii", n);
  EXPECT_LT(vii.contour_rms, pid.contour_rms / 2.0);
  EXPECT_LT(vii.tracking_rms, pid.tracking_rms / 2.0);
  std::printf(
      "cell: case i %.4f/%.4f mm, v %.4f/%.4f mm, vi %.4f/%.4f mm, pid_ff %.4f/%.4f mm, vii "
      "%.4f/%.4f mm (contour/tracking RMS)\n",
      i.contour_rms * 1e3, i.tracking_rms * 1e3, v.contour_rms * 1e3, v.tracking_rms * 1e3,
      vi.contour_rms * 1e3, vi.tracking_rms * 1e3, pid.contour_rms * 1e3, pid.tracking_rms * 1e3,
      vii.contour_rms * 1e3, vii.tracking_rms * 1e3);
  // Every measured cycle on contour_error (the first contour's first messages may go out before
  // this node's subscription has connected). The report comes on a connection of its own, so the
  // last contour's last errors may still be on their way when it is in: wait for them first.
  c.spinUntil(
      [&] {
        return c.errors_[v.contour_id] >= v.samples && c.errors_[vi.contour_id] >= vi.samples &&
               c.errors_[pid.contour_id] >= pid.samples && c.errors_[vii.contour_id] >= vii.samples;
      },
      10.0);
  for (const ContourReport* r : {&v, &vi, &pid, &vii})
    EXPECT_EQ(c.errors_[r->contour_id], r->samples) << "contour_error of contour " << r->contour_id;
  EXPECT_EQ(c.bad_errors_, 0u);
}

// In lockstep the bridge holds every new design's switch cycle (reserve_switch) until every block
// has answered it, so no block ever switches late, however busy the machine: ten switches with
// both cores kept busy meanwhile.
TEST(Cell, DesignsSwitchOnTimeWithTheMachineBusy) {
  Cell c;
  ASSERT_TRUE(c.spinUntil([&] { return c.cycle_ > 100 && !c.designs_.empty(); }));
  std::atomic<bool> busy{true};
  std::vector<std::thread> hogs;
  for (int t = 0; t < 2; ++t)
    hogs.emplace_back([&busy] {
      volatile std::uint64_t n = 0;
      while (busy) ++n;
    });
  for (int n = 0; n < 10; ++n) c.select(n % 2 == 0 ? "v" : "vi");
  busy = false;
  for (std::thread& h : hogs) h.join();
  // Every block's diagnostics (the block nodelets, or the fused chains) in the last design.
  int blocks = 0, behind = 0;
  ASSERT_TRUE(c.spinUntil(
      [&] {
        blocks = behind = 0;
        for (const auto& [name, values] : c.diagnostics_) {
          if (!values.count("late design switches")) continue;
          ++blocks;
          if (std::stoul(values.at("design id")) != c.designs_.rbegin()->first) ++behind;
        }
        return blocks >= 2 && behind == 0;
      },
      10.0))
      << blocks << " blocks' diagnostics, " << behind << " not in the last design";
  for (const auto& [name, values] : c.diagnostics_) {
    if (values.count("late design switches") == 0) continue;
    EXPECT_EQ(values.at("late design switches"), "0") << name;
  }
}

// A program of 1,000 arcs (a wave of 1 mm semicircles, 20 rows of 50): the monitor measures the
// contour error against every segment of the path each cycle, and still measures every cycle of
// the program: the report has exactly one sample per cycle and the monitor lost none. (With a
// linear scan of the path per cycle it fell behind the lockstep cell and lost about a quarter.)
// Only the report and the diagnostics are watched here: a subscriber to a per-cycle topic would
// slow the lockstep cell down to the monitor's pace.
TEST(Cell, AProgramOfAThousandArcsIsMeasuredEveryCycle) {
  ros::NodeHandle nh;
  std::map<std::uint32_t, ContourReport> reports;
  std::map<std::string, std::string> monitor;
  ros::Subscriber report_sub = nh.subscribe<ContourReport>(
      "/cell/report", 10, [&](const ContourReport::ConstPtr& m) { reports[m->contour_id] = *m; });
  ros::Subscriber diag_sub = nh.subscribe<diagnostic_msgs::DiagnosticArray>(
      "/diagnostics", 100, [&](const diagnostic_msgs::DiagnosticArray::ConstPtr& m) {
        for (const auto& st : m->status)
          if (st.name.size() >= 15 &&
              st.name.compare(st.name.size() - 15, 15, "contour monitor") == 0)
            for (const auto& kv : st.values) monitor[kv.key] = kv.value;
      });
  std::string program = "G21 G17 G91 F3000\n";
  for (int row = 0; row < 20; ++row) {
    const int d = row % 2 == 0 ? 1 : -1;
    for (int k = 0; k < 50; ++k)
      program += std::string(k % 2 == 0 ? "G2" : "G3") + " X" + std::to_string(2 * d) + " I" +
                 std::to_string(d) + " J0\n";
    if (row < 19) program += "G1 Y2\n";
  }
  RunContour r;
  r.request.contour = "gcode";
  r.request.program = program;
  ASSERT_TRUE(
      test::spinUntil([&] { return ros::service::exists("/cell/trajectory/run", false); }, 30.0));
  const ContourReport report = test::runContour(r, reports, 240.0);
  EXPECT_EQ(report.status, "complete");
  EXPECT_EQ(report.name, "gcode");
  const std::uint64_t cycles = r.response.end_cycle - r.response.start_cycle + 1;
  EXPECT_EQ(report.samples, cycles + 300) << "one sample per cycle of the program's " << cycles;
  EXPECT_LT(report.contour_rms, 5e-6);
  ASSERT_TRUE(test::spinUntil(
      [&] { return monitor.count("reports") && monitor.at("reports") != "0"; }, 5.0))
      << "no monitor diagnostics";
  EXPECT_EQ(monitor.at("samples lost"), "0");
}

}  // namespace
}  // namespace pmfbc_motion

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_cell");
  return RUN_ALL_TESTS();
}
