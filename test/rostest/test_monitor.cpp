// rostest: the contour monitor alone, fed by this node in the same process with messages
// published as pointers (so every message reaches it at once, in the order published, as from the
// nodelets of one manager). A straight programmed
// line and feedback a fixed distance beside it: the contour error is that distance exactly. The
// report covers exactly the contour's cycles plus settle_cycles when its done event comes late
// (as over a subscription that connected late); a done event later than the monitor waits for is
// counted; a non-finite feedback is not measured and is counted; an aborted contour is reported
// as aborted with what was measured; a malformed path is refused and counted. The counters are
// read from /diagnostics.
#include <diagnostic_msgs/DiagnosticArray.h>
#include <gtest/gtest.h>
#include <pmfbc_motion/AxisFeedback.h>
#include <pmfbc_motion/AxisReference.h>
#include <pmfbc_motion/ContourError.h>
#include <pmfbc_motion/ContourReport.h>
#include <pmfbc_motion/ProgrammedPath.h>
#include <pmfbc_motion/TrajectoryEvent.h>
#include <ros/ros.h>

#include <cmath>
#include <limits>
#include <map>
#include <memory>

#include "../../src/ros/contour_monitor_ros.hpp"
#include "spin_until.hpp"

namespace pmfbc_motion {
namespace {

constexpr std::uint64_t kSettle = 20;
constexpr double kOffset = 2e-6;  // [m] the feedback's distance beside the line
constexpr double kStep = 1e-5;    // [m] the reference's advance per cycle along X

class MonitorHarness {
 public:
  MonitorHarness() : nh_("/cell"), pnh_("/cell/monitor") {
    std::string config;
    EXPECT_TRUE(ros::NodeHandle("~").getParam("config", config));
    pnh_.setParam("config", config);
    pnh_.setParam("settle_cycles", static_cast<int>(kSettle));
    pnh_.setParam("marker_rate", 0.0);
    // Publishers first: the monitor's subscriptions then connect in-process at once.
    for (const char* axis : {"x", "y"}) {
      reference_pub_.push_back(nh_.advertise<AxisReference>(std::string(axis) + "/reference", 1));
      feedback_pub_.push_back(nh_.advertise<AxisFeedback>(std::string(axis) + "/feedback", 1));
    }
    path_pub_ = nh_.advertise<ProgrammedPath>("path", 1, true);
    event_pub_ = nh_.advertise<TrajectoryEvent>("trajectory/events", 10, true);
    monitor_ = std::make_unique<ContourMonitorRos>(nh_, pnh_);
    subs_.push_back(nh_.subscribe<ContourReport>(
        "report", 10, [this](const ContourReport::ConstPtr& m) { reports_[m->contour_id] = *m; }));
    subs_.push_back(nh_.subscribe<ContourError>("contour_error", 100000,
                                                [this](const ContourError::ConstPtr& m) {
                                                  ++errors_[m->contour_id];
                                                  if (std::abs(m->contour_error - kOffset) > 1e-12)
                                                    ++wrong_errors_;
                                                }));
    subs_.push_back(ros::NodeHandle().subscribe<diagnostic_msgs::DiagnosticArray>(
        "/diagnostics", 100, [this](const diagnostic_msgs::DiagnosticArray::ConstPtr& m) {
          for (const auto& s : m->status)
            if (s.name.find("contour monitor") != std::string::npos)
              for (const auto& kv : s.values) diagnostics_[kv.key] = kv.value;
        }));
  }

  // A line along X from x0 to x1 of contour `id`, planned from `start` to end at `end`.
  static boost::shared_ptr<ProgrammedPath> line(std::uint32_t id, std::uint64_t start,
                                                std::uint64_t end, double x0, double x1,
                                                double tolerance = 0.0) {
    auto p = boost::make_shared<ProgrammedPath>();
    p->contour_id = id;
    p->name = "line";
    p->frame_id = "machine";
    p->start_cycle = start;
    p->end_cycle = end;
    p->feed = kStep / 1e-3;
    PathSegment s;
    s.type = PathSegment::LINE;
    s.start.x = x0;
    s.end.x = x1;
    s.feed = p->feed;
    s.tolerance = tolerance;
    p->segments.push_back(s);
    p->length = x1 - x0;
    return p;
  }

  // The line extends past every reference of the test.
  void path(std::uint32_t id, std::uint64_t start, std::uint64_t end, double tolerance = 0.0) {
    path_pub_.publish(line(id, start, end, -1.0, 1.0, tolerance));
  }

  void event(const std::string& what, std::uint32_t id, std::uint64_t cycle) {
    auto e = boost::make_shared<TrajectoryEvent>();
    e->event = what;
    e->contour_id = id;
    e->name = "line";
    e->cycle = cycle;
    event_pub_.publish(e);
  }

  // Reference and feedback of cycles first..last; the feedback kOffset beside the line (Y).
  void cycles(std::uint64_t first, std::uint64_t last, std::uint64_t nan_cycle = UINT64_MAX) {
    for (std::uint64_t k = first; k <= last; ++k) {
      const double x = kStep * static_cast<double>(k % 50000);
      for (std::size_t i = 0; i < 2; ++i) {
        auto r = boost::make_shared<AxisReference>();
        r->cycle = k;
        r->position = i == 0 ? x : 0.0;
        reference_pub_[i].publish(r);
      }
      for (std::size_t i = 0; i < 2; ++i) {
        auto f = boost::make_shared<AxisFeedback>();
        f->cycle = k;
        f->position = i == 0 ? x : kOffset;
        if (k == nan_cycle && i == 1) f->position = std::numeric_limits<double>::quiet_NaN();
        feedback_pub_[i].publish(f);
      }
    }
  }

  // Part `first` of a program's path (one line along X from x0 to x1), `more` to follow.
  void part(std::uint32_t id, std::uint32_t first, double x0, double x1, bool more) {
    auto p = line(id, 8000, 8099, x0, x1);
    p->first_segment = first;
    p->more = more;
    path_pub_.publish(p);
  }

  const ContourReport* report(std::uint32_t id, double timeout = 10.0) {
    test::spinUntil([&] { return reports_.count(id) > 0; }, timeout);
    return reports_.count(id) ? &reports_[id] : nullptr;
  }

  std::string diagnostic(const std::string& key, const std::string& expected) {
    test::spinUntil([&] { return diagnostics_[key] == expected; }, 5.0);
    return diagnostics_[key];
  }

  ros::NodeHandle nh_, pnh_;
  std::vector<ros::Publisher> reference_pub_, feedback_pub_;
  ros::Publisher path_pub_, event_pub_;
  std::unique_ptr<ContourMonitorRos> monitor_;
  std::vector<ros::Subscriber> subs_;
  std::map<std::uint32_t, ContourReport> reports_;
  std::map<std::uint32_t, std::uint64_t> errors_;
  std::uint64_t wrong_errors_ = 0;
  std::map<std::string, std::string> diagnostics_;
};

MonitorHarness* harness = nullptr;

TEST(Monitor, ALateDoneEventStillGivesTheReportOfExactlyTheContoursCycles) {
  MonitorHarness& h = *harness;
  h.cycles(0, 99);
  h.path(1, 100, 199);
  // The axes run 200 cycles past the end and its settling before the done event comes in.
  h.cycles(100, 199 + kSettle + 200);
  h.event(TrajectoryEvent::DONE, 1, 199);
  const ContourReport* r = h.report(1);
  ASSERT_NE(r, nullptr) << "no report";
  EXPECT_EQ(r->status, "complete");
  EXPECT_EQ(r->start_cycle, 100u);
  EXPECT_EQ(r->end_cycle, 199u + kSettle);
  EXPECT_EQ(r->samples, 100u + kSettle);
  EXPECT_NEAR(r->contour_rms, kOffset, 1e-12) << "the distance beside the line";
  EXPECT_NEAR(r->contour_max, kOffset, 1e-12);
  EXPECT_NEAR(r->beyond_tolerance_max, kOffset, 1e-12) << "no tolerance: the contour error";
  EXPECT_NEAR(r->tracking_rms, kOffset, 1e-12);
  EXPECT_FALSE(r->circle);
  ASSERT_TRUE(test::spinUntil([&] { return h.errors_[1] == r->samples; }, 5.0))
      << "contour_error of every measured cycle: " << h.errors_[1];
  EXPECT_EQ(h.wrong_errors_, 0u);
  EXPECT_EQ(h.diagnostic("late done events", "0"), "0");
}

TEST(Monitor, ANonFiniteFeedbackIsNotMeasuredAndIsCounted) {
  MonitorHarness& h = *harness;
  h.path(2, 1000, 1099);
  h.cycles(1000, 1050);
  h.event(TrajectoryEvent::DONE, 2, 1099);
  h.cycles(1051, 1099 + kSettle + 5, 1060);
  const ContourReport* r = h.report(2);
  ASSERT_NE(r, nullptr) << "no report";
  EXPECT_EQ(r->status, "complete");
  EXPECT_EQ(r->samples, 100u + kSettle - 1) << "cycle 1060 not measured";
  EXPECT_NEAR(r->contour_rms, kOffset, 1e-12);
  EXPECT_TRUE(std::isfinite(r->tracking_rms));
  EXPECT_EQ(h.diagnostic("non-finite samples", "1"), "1");
}

TEST(Monitor, AnAbortedContourIsReportedAsAbortedWithWhatWasMeasured) {
  MonitorHarness& h = *harness;
  h.path(3, 2000, 2999);
  h.cycles(2000, 2049);
  h.event(TrajectoryEvent::ABORTED, 3, 2049);
  const ContourReport* r = h.report(3);
  ASSERT_NE(r, nullptr) << "no report";
  EXPECT_EQ(r->status, "aborted");
  EXPECT_EQ(r->samples, 50u);
  EXPECT_EQ(r->end_cycle, 2049u);
}

TEST(Monitor, ADoneEventLaterThanTheMonitorWaitsIsCounted) {
  MonitorHarness& h = *harness;
  h.path(4, 3000, 3099);
  h.cycles(3000, 3099 + kSettle + 1100);  // more than the ring holds back
  h.event(TrajectoryEvent::DONE, 4, 3099);
  const ContourReport* r = h.report(4);
  ASSERT_NE(r, nullptr) << "no report";
  EXPECT_EQ(r->status, "complete");
  EXPECT_GT(r->samples, 100u + kSettle) << "the extra samples are in, and said so";
  EXPECT_LE(r->samples, 100u + kSettle + 1100);
  EXPECT_EQ(h.diagnostic("late done events", "1"), "1");
}

TEST(Monitor, AMalformedPathIsRefusedAndCounted) {
  MonitorHarness& h = *harness;
  auto p = boost::make_shared<ProgrammedPath>();
  p->contour_id = 5;
  p->name = "circle";
  p->start_cycle = 5000;
  p->end_cycle = 5099;
  PathSegment s;
  s.type = PathSegment::ARC;
  s.start.x = 0.01;
  s.center.x = 0.0;
  s.end.x = 0.02;  // not on the arc's circle
  s.sweep = 1.0;
  s.feed = 0.01;
  p->segments.push_back(s);
  h.path_pub_.publish(p);
  h.cycles(5000, 5099 + kSettle + 5);
  h.event(TrajectoryEvent::DONE, 5, 5099);
  EXPECT_EQ(h.diagnostic("paths rejected", "1"), "1");
  EXPECT_EQ(h.report(5, 1.0), nullptr) << "no report of a refused path";
}

// A segment's G64 P is a band about it: the report says how far the axes went beyond it; a
// negative tolerance refuses the path.
TEST(Monitor, HowFarBeyondTheSegmentsToleranceIsReported) {
  MonitorHarness& h = *harness;
  h.path(6, 6000, 6099, 1.5e-6);
  h.cycles(6000, 6099 + kSettle + 5);
  h.event(TrajectoryEvent::DONE, 6, 6099);
  const ContourReport* r = h.report(6);
  ASSERT_NE(r, nullptr) << "no report";
  EXPECT_NEAR(r->contour_max, kOffset, 1e-12);
  EXPECT_NEAR(r->beyond_tolerance_max, kOffset - 1.5e-6, 1e-12);
  h.path(7, 7000, 7099, -1e-6);
  h.cycles(7000, 7099 + kSettle + 5);
  h.event(TrajectoryEvent::DONE, 7, 7099);
  EXPECT_EQ(h.diagnostic("paths rejected", "2"), "2");
  EXPECT_EQ(h.report(7, 1.0), nullptr) << "no report of a refused path";
}

// A long program's path comes in parts as it is planned: each part is measured against with the
// ones before it; a part that does not follow the path measured is refused and counted.
TEST(Monitor, APathInPartsIsMeasuredAgainstEveryPart) {
  MonitorHarness& h = *harness;
  h.part(8, 0, -1.0, kStep * 8030, true);
  h.cycles(8000, 8019);
  h.part(8, 1, kStep * 8030, kStep * 8060, true);
  h.part(8, 5, 0.0, 1.0, true);  // not the next part: refused
  h.cycles(8020, 8039);
  h.part(8, 2, kStep * 8060, 1.0, false);
  h.cycles(8040, 8099 + kSettle + 5);
  h.event(TrajectoryEvent::DONE, 8, 8099);
  const ContourReport* r = h.report(8);
  ASSERT_NE(r, nullptr) << "no report";
  EXPECT_EQ(r->status, "complete");
  EXPECT_EQ(r->samples, 100u + kSettle);
  EXPECT_NEAR(r->contour_max, kOffset, 1e-12) << "beside every part, not beyond the first's end";
  EXPECT_EQ(h.diagnostic("paths rejected", "3"), "3");
}

}  // namespace
}  // namespace pmfbc_motion

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_monitor");
  ros::NodeHandle nh;
  pmfbc_motion::MonitorHarness h;
  pmfbc_motion::harness = &h;
  return RUN_ALL_TESTS();
}
