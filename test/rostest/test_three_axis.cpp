// rostest: the three-axis cell runs the paper's case (vi) (its alpha is negative: the Z axis's
// B^u(1) turns the product's sign), and a helical entry as LinuxCNC users write it: two turns down
// 2 mm, then a circle at the bottom. The programmed path carries the helices (their rise) to the
// monitor, whose report is complete, one sample per cycle, within a few micrometres.
#include <gtest/gtest.h>
#include <pmfbc_motion/ContourReport.h>
#include <pmfbc_motion/ProgrammedPath.h>
#include <pmfbc_motion/RunContour.h>
#include <ros/ros.h>

#include <map>

#include "run_contour.hpp"
#include "spin_until.hpp"

namespace pmfbc_motion {
namespace {

TEST(ThreeAxisCell, AHelicalEntryRunsThroughTheCell) {
  ros::NodeHandle nh;
  std::map<std::uint32_t, ContourReport> reports;
  ProgrammedPath path;
  ros::Subscriber report_sub = nh.subscribe<ContourReport>(
      "/cell/report", 10, [&](const ContourReport::ConstPtr& m) { reports[m->contour_id] = *m; });
  ros::Subscriber path_sub = nh.subscribe<ProgrammedPath>(
      "/cell/path", 10, [&](const ProgrammedPath::ConstPtr& m) { path = *m; });
  ASSERT_TRUE(ros::service::waitForService("/cell/trajectory/run", ros::Duration(60.0)));
  ASSERT_TRUE(test::spinUntil(
      [&] { return report_sub.getNumPublishers() > 0 && path_sub.getNumPublishers() > 0; }, 30.0));
  RunContour r;
  r.request.contour = "gcode";
  r.request.program =
      "G21 G90 G17\nG0 X10 Y0 Z1\nG1 Z0 F300\nG3 X10 Y0 Z-2 I-10 J0 P2 F1500\n"
      "G3 X10 Y0 I-10 J0\nG0 Z5\nM2\n";
  // Until the cell runs (the first requests may come before the bridge's first status).
  ASSERT_TRUE(test::spinUntil(
      [&] {
        RunContour probe = r;
        if (!ros::service::call("/cell/trajectory/run", probe)) return false;
        r = probe;
        return static_cast<bool>(probe.response.success);
      },
      60.0))
      << r.response.message;
  const std::uint32_t id = r.response.contour_id;
  ASSERT_TRUE(test::spinUntil([&] { return reports.count(id) > 0; }, 60.0)) << "no report";
  const ContourReport& report = reports.at(id);
  EXPECT_EQ(report.status, "complete");
  EXPECT_EQ(report.samples, r.response.end_cycle - r.response.start_cycle + 1 + 300)
      << "one sample per cycle and the settling cycles";
  EXPECT_LT(report.contour_rms, 5e-6) << "case (vi) on a helix";
  EXPECT_LT(report.tracking_rms, 5e-6);
  ASSERT_EQ(path.contour_id, id);
  int helices = 0;
  for (const PathSegment& s : path.segments)
    if (s.type == PathSegment::ARC && std::abs(s.rise + 0.001) < 1e-12) ++helices;
  EXPECT_EQ(helices, 2) << "two turns of 1 mm each";
}

}  // namespace
}  // namespace pmfbc_motion

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_three_axis");
  return RUN_ALL_TESTS();
}
