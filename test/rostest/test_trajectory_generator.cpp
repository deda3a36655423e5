// rostest: the trajectory generator in the simulated cell, in lockstep. The 5 m/min circle's
// references equal the core Trajectory sample for sample, one per cycle, max_preview ahead of the
// feedback; the programmed path is latched; a second contour, bad arguments and malformed G-code
// are refused with the reason; the feed override stretches a contour; a halt aborts the contour,
// contours are refused while halted, and after recover the next one runs.
#include <gtest/gtest.h>
#include <nav_msgs/Path.h>
#include <pmfbc_motion/AxisFeedback.h>
#include <pmfbc_motion/AxisReference.h>
#include <pmfbc_motion/BridgeStatus.h>
#include <pmfbc_motion/Excite.h>
#include <pmfbc_motion/PartProgramEvent.h>
#include <pmfbc_motion/ProgramProgress.h>
#include <pmfbc_motion/ProgrammedPath.h>
#include <pmfbc_motion/RunContour.h>
#include <pmfbc_motion/TrajectoryEvent.h>
#include <ros/ros.h>
#include <std_msgs/Float64.h>
#include <std_srvs/Trigger.h>
#include <sys/stat.h>

#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <map>
#include <sstream>

#include "pmfbc_motion/config/trajectory_config.hpp"
#include "pmfbc_motion/path/contours.hpp"
#include "pmfbc_motion/path/trajectory.hpp"
#include "pmfbc_motion/program/part_program.hpp"
#include "run_contour.hpp"
#include "spin_until.hpp"

namespace pmfbc_motion {
namespace {

constexpr std::uint64_t kPreview = 8;
constexpr std::uint64_t kLead = 1;  // the generator's ~lead: references up to k + 8 + 1
constexpr double kFeed = 5.0 / 60.0;

class Cell {
 public:
  Cell() {
    for (std::size_t i = 0; i < 2; ++i) {
      const std::string ns = std::string("/cell/") + (i == 0 ? "x" : "y");
      subs_.push_back(nh_.subscribe<AxisReference>(
          ns + "/reference", 100000,
          [this, i](const AxisReference::ConstPtr& m) {
            if (references_[i].count(m->cycle) && references_[i][m->cycle] != m->position)
              ++conflicting_;
            references_[i][m->cycle] = m->position;
          },
          ros::VoidConstPtr(), ros::TransportHints().tcpNoDelay()));
      subs_.push_back(nh_.subscribe<AxisFeedback>(
          ns + "/feedback", 100000,
          [this, i](const AxisFeedback::ConstPtr& m) {
            feedback_[i][m->cycle] = m->position;
            if (i == 0) last_cycle_ = std::max(last_cycle_, m->cycle);
          },
          ros::VoidConstPtr(), ros::TransportHints().tcpNoDelay()));
    }
    subs_.push_back(nh_.subscribe<TrajectoryEvent>(
        "/cell/trajectory/events", 100,
        [this](const TrajectoryEvent::ConstPtr& m) { events_.push_back(*m); }));
    subs_.push_back(nh_.subscribe<ProgrammedPath>("/cell/path", 1000,
                                                  [this](const ProgrammedPath::ConstPtr& m) {
                                                    path_ = *m;
                                                    paths_.push_back(*m);
                                                  }));
    subs_.push_back(nh_.subscribe<nav_msgs::Path>(
        "/cell/path_display", 10, [this](const nav_msgs::Path::ConstPtr& m) { display_ = *m; }));
    subs_.push_back(nh_.subscribe<BridgeStatus>(
        "/cell/bridge_status", 10, [this](const BridgeStatus::ConstPtr& m) { status_ = *m; }));
    override_pub_ = nh_.advertise<std_msgs::Float64>("/cell/feed_override", 10, true);
  }

  template <typename Done>
  bool spinUntil(Done done, double timeout = 60.0) {
    return test::spinUntil(done, timeout);
  }

  // `r` through /cell/trajectory/run, with its answer.
  static RunContour call(RunContour r) {
    EXPECT_TRUE(ros::service::call("/cell/trajectory/run", r)) << "service call failed";
    return r;
  }

  RunContour run(const std::string& contour, double feed = kFeed) {
    RunContour r;
    r.request.contour = contour;
    r.request.feed = feed;
    r.request.radius = 0.03;
    r.request.length = 0.02;
    r.request.angle = M_PI / 4.0;
    return call(r);
  }

  RunContour gcode(const std::string& program) {
    RunContour r;
    r.request.contour = "gcode";
    r.request.program = program;
    return call(r);
  }

  // Until the feedback of cycle k and the references of k + max_preview of both axes are in
  // (separate topics: no order between them).
  bool reach(std::uint64_t k, double timeout = 60.0) {
    return spinUntil(
        [&] {
          for (std::size_t i = 0; i < 2; ++i)
            if (!feedback_[i].count(k) || !references_[i].count(k + kPreview + kLead)) return false;
          return true;
        },
        timeout);
  }

  // Every subscription has a link to its publisher (the TCP connection is being made: what is
  // published from here on reaches this node, or its latched last message does).
  bool linked() const { return unlinked().empty(); }
  std::string unlinked() const {
    std::string topics;
    for (const ros::Subscriber& s : subs_)
      if (s.getNumPublishers() < 1) topics += " " + s.getTopic();
    return topics;
  }

  // Until the event `event` of contour `id` has come.
  const TrajectoryEvent* waitFor(const std::string& event, std::uint32_t id,
                                 double timeout = 60.0) {
    const auto find = [&]() -> const TrajectoryEvent* {
      for (const TrajectoryEvent& e : events_)
        if (e.event == event && e.contour_id == id) return &e;
      return nullptr;
    };
    spinUntil([&] { return find() != nullptr; }, timeout);
    return find();
  }

  void setOverride(double scale) {
    std_msgs::Float64 m;
    m.data = scale;
    override_pub_.publish(m);
  }

  std::string trigger(const std::string& service) {
    std_srvs::Trigger t;
    EXPECT_TRUE(ros::service::call(service, t));
    return t.response.message;
  }

  ros::NodeHandle nh_;
  std::vector<ros::Subscriber> subs_;
  ros::Publisher override_pub_;
  std::array<std::map<std::uint64_t, double>, 2> references_;
  std::array<std::map<std::uint64_t, double>, 2> feedback_;
  std::uint64_t last_cycle_ = 0;
  int conflicting_ = 0;
  std::vector<TrajectoryEvent> events_;
  ProgrammedPath path_;
  std::vector<ProgrammedPath> paths_;  // every part
  nav_msgs::Path display_;
  BridgeStatus status_;
};

Cell* cell = nullptr;

TEST(TrajectoryGenerator, TheCircleIsTheCoreTrajectoryOneReferencePerCycleAhead) {
  Cell& c = *cell;
  // Running, this node's reference subscription connected (it compares from the cycle before
  // the contour's first), and every subscription linked to its publisher: the events topic
  // latches only the last event, so a link made after the contour's done would never see its
  // started (a CI run failed so).
  ASSERT_TRUE(c.spinUntil([&] {
    return c.status_.state == "running" && c.last_cycle_ > 50 && !c.references_[0].empty() &&
           !c.references_[1].empty() && c.linked();
  })) << "the cell did not start, or a subscription has no publisher: "
      << c.unlinked();
  const RunContour r = c.run("circle");
  ASSERT_TRUE(r.response.success) << r.response.message;

  const TrajectoryEvent* done = c.waitFor(TrajectoryEvent::DONE, r.response.contour_id);
  ASSERT_NE(done, nullptr) << "no done event";
  EXPECT_EQ(done->cycle, r.response.end_cycle) << "done on the planned cycle at 100 %";
  const std::uint64_t s = r.response.start_cycle;
  const std::uint64_t e = r.response.end_cycle;
  ASSERT_TRUE(c.reach(e + 300));

  // The same trajectory from the core, from where the axes were held.
  ros::NodeHandle pnh("~");
  std::string config;
  ASSERT_TRUE(pnh.getParam("config", config));
  const TrajectoryConfig cfg = loadTrajectoryConfig(config);
  const Eigen::Vector3d here(c.references_[0].at(s - 1), c.references_[1].at(s - 1), 0.0);
  const Trajectory tr({circleFrom(here, 0.03, 0.0, true)}, {kFeed}, cfg.limits, 1e-3);
  EXPECT_EQ(e - s + 1, tr.cycles());
  for (std::uint64_t k = s; k <= e + 100; ++k) {
    for (std::size_t i = 0; i < 2; ++i) {
      ASSERT_TRUE(c.references_[i].count(k)) << "no reference for cycle " << k;
      ASSERT_EQ(c.references_[i].at(k),
                tr.at(static_cast<std::int64_t>(k - s))[static_cast<Eigen::Index>(i)])
          << "axis " << i << " cycle " << k;
    }
  }
  // One reference per cycle, max_preview ahead: cycle k + 8 came for every feedback cycle k.
  // (From the first reference this node got: its subscription may connect after the first ones.)
  const std::uint64_t first = c.references_[0].begin()->first;
  for (const auto& [k, p] : c.feedback_[0]) {
    if (k + kPreview < first) continue;
    if (k > e + 300) break;
    ASSERT_TRUE(c.references_[0].count(k + kPreview)) << k;
  }
  EXPECT_EQ(c.conflicting_, 0) << "a cycle answered twice with different references";
  // The axes followed the circle (case vi: a few um).
  double worst = 0.0;
  for (std::uint64_t k = s; k <= e + 300; ++k) {
    const Eigen::Vector3d a(c.feedback_[0].at(k), c.feedback_[1].at(k), 0.0);
    worst = std::max(worst, tr.distance(a));
  }
  EXPECT_LT(worst, 20e-6) << "largest contour error of the feedback";
  // The programmed path, latched: exact geometry and a display path.
  ASSERT_TRUE(c.spinUntil([&] { return c.path_.contour_id == r.response.contour_id; }, 5.0));
  ASSERT_EQ(c.path_.segments.size(), 1u);
  EXPECT_EQ(c.path_.segments[0].type, PathSegment::ARC);
  EXPECT_NEAR(c.path_.segments[0].sweep, 2.0 * M_PI, 1e-12);
  EXPECT_EQ(c.path_.start_cycle, s);
  EXPECT_EQ(c.path_.end_cycle, e);
  EXPECT_EQ(c.path_.frame_id, "machine");
  ASSERT_TRUE(c.spinUntil([&] { return !c.display_.poses.empty(); }, 5.0));
  EXPECT_GT(c.display_.poses.size(), 180u);
  for (const auto& pose : c.display_.poses) {
    const Eigen::Vector3d p(pose.pose.position.x, pose.pose.position.y, pose.pose.position.z);
    ASSERT_LT(tr.distance(p), 1e-12);
  }
  const TrajectoryEvent* started = c.waitFor(TrajectoryEvent::STARTED, r.response.contour_id, 1.0);
  ASSERT_NE(started, nullptr);
  EXPECT_EQ(started->cycle, s);
}

TEST(TrajectoryGenerator, BadRequestsAreRefusedWithTheReasonAndNothingRuns) {
  Cell& c = *cell;
  const auto refused = [&](RunContour r, const std::string& part) {
    EXPECT_FALSE(r.response.success) << "accepted: " << part;
    EXPECT_NE(r.response.message.find(part), std::string::npos) << r.response.message;
  };
  refused(c.call(test::circle(0.0, kFeed)), "radius must be finite and > 0");
  refused(c.run("line", 0.0), "feed must be finite and > 0");
  refused(c.run("line", std::nan("")), "feed");
  refused(c.run("spiral"), "unknown 'spiral'");
  // LinuxCNC's interpreter's own words, with the line.
  refused(c.gcode("G1 X10 F100\nG1 Q5\n"), "gcode line 2: Q word with no G5");
  refused(c.gcode("G1 X10 F0\n"), "gcode line 1: Cannot do g1 with zero feed rate");
  refused(c.gcode("G1 X10 F100\nG2 X20 Y5 I5 J0\n"),
          "gcode line 2: Radius to end of arc differs from radius to start");
  refused(c.gcode("G1 X1 F100\nG1 Z5\n"),
          "gcode line 2: the program moves Z, which this cell (axes X Y) does not have");
  refused(c.gcode("(nothing)\n"), "no moves");
  // The soft travel limits (config/dyna1007.yaml: [-0.5, 0.5] m on both axes), with the line.
  const RunContour far = c.gcode("G1 X10 F100\nG1 X1000000000 Y1000000000 F1000000000\n");
  refused(far, "line 2: the path reaches X 1e+06 m, outside the travel [-0.5, 0.5] m");
  refused(c.call(test::circle(0.6, kFeed)), "the circle reaches X");
  RunContour nan_center = test::circle(0.01, kFeed);
  nan_center.request.center = {std::nan(""), std::nan("")};
  refused(c.call(nan_center), "center: must be finite");
  // Program files: only regular files of ~program_dirs, never blocking (a FIFO had held the
  // service for 205 s), never quoted (/etc/shadow's first line had been echoed).
  const auto file = [&](const std::string& name) {
    RunContour f;
    f.request.contour = "gcode";
    f.request.file = name;
    return c.call(f);
  };
  refused(file("/nonexistent/part.ngc"), "cannot read it: No such file or directory");
  const RunContour shadow = file("/etc/shadow");
  refused(shadow, "program '/etc/shadow' is not in a directory programs are read from");
  EXPECT_EQ(shadow.response.message.find("root"), std::string::npos) << "quotes the file";
  std::filesystem::create_directories("/tmp/pmfbc_programs_test");
  const std::string fifo = "/tmp/pmfbc_programs_test/fifo.ngc";
  std::filesystem::remove(fifo);
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  refused(file(fifo), "is not a regular file");
  refused(file("/tmp/pmfbc_programs_test"), "is not in a directory programs are read from");
  c.spinUntil([] { return false; }, 0.2);
  for (const TrajectoryEvent& e : c.events_) EXPECT_NE(e.contour_id, 0u);
  EXPECT_EQ(c.events_.back().event, TrajectoryEvent::DONE) << "nothing started";
}

// A part program's commands with no machine here are published as the references reach them; M0
// holds the axes at rest until /cell/trajectory/resume; a Z move on this 2-axis cell runs with
// ignore_axes: Z; subroutine files are found beside the program.
TEST(TrajectoryGenerator, AProgramsEventsPauseAndResume) {
  Cell& c = *cell;
  std::vector<PartProgramEvent> events;
  std::vector<ProgramProgress> progress;
  ros::Subscriber sub = c.nh_.subscribe<PartProgramEvent>(
      "/cell/trajectory/program_events", 100,
      [&](const PartProgramEvent::ConstPtr& m) { events.push_back(*m); });
  ros::Subscriber progress_sub = c.nh_.subscribe<ProgramProgress>(
      "/cell/trajectory/progress", 10000,
      [&](const ProgramProgress::ConstPtr& m) { progress.push_back(*m); });
  ASSERT_TRUE(c.spinUntil(
      [&] { return sub.getNumPublishers() > 0 && progress_sub.getNumPublishers() > 0; }, 10.0));
  // The names as clients compare them (a msg string constant takes the rest of its line), and
  // the core's names the generator publishes.
  EXPECT_EQ(PartProgramEvent::DWELL, "dwell");
  EXPECT_EQ(PartProgramEvent::PAUSE, "pause");
  EXPECT_EQ(PartProgramEvent::OPTIONAL_PAUSE, "optional_pause");
  EXPECT_EQ(PartProgramEvent::RESUMED, "resumed");
  EXPECT_EQ(PartProgramEvent::END, "end");
  EXPECT_EQ(PartProgramEvent::DWELL, ProgramEvent::kDwell);
  EXPECT_EQ(PartProgramEvent::PAUSE, ProgramEvent::kPause);
  EXPECT_EQ(PartProgramEvent::OPTIONAL_PAUSE, ProgramEvent::kOptionalPause);
  EXPECT_EQ(PartProgramEvent::END, ProgramEvent::kEnd);
  EXPECT_NE(c.trigger("/cell/trajectory/resume").find("no program runs"), std::string::npos);
  const auto find = [&](const std::string& kind) -> const PartProgramEvent* {
    for (const PartProgramEvent& e : events)
      if (e.kind == kind) return &e;
    return nullptr;
  };
  RunContour r;
  r.request.contour = "gcode";
  r.request.program = "G21 G91 S1000 M3\nG1 X5 F3000\nG0 Z5\nM0\nG1 X5\nG4 P0.2\nM5\nM2\n";
  r = c.call(r);
  EXPECT_FALSE(r.response.success) << "Z on a 2-axis cell";
  r.request.ignore_axes = "Z";
  r = c.call(r);
  ASSERT_TRUE(r.response.success) << r.response.message;
  const std::uint32_t id = r.response.contour_id;
  ASSERT_TRUE(c.spinUntil([&] { return find(PartProgramEvent::PAUSE) != nullptr; }));
  const PartProgramEvent& pause = *find(PartProgramEvent::PAUSE);
  EXPECT_EQ(pause.line, 4u);
  EXPECT_EQ(pause.contour_id, id);
  ASSERT_NE(find("spindle"), nullptr);
  EXPECT_EQ(find("spindle")->line, 1u);
  // Held: 2,000 cycles later the references still stand where the first move ended.
  const std::uint64_t k = pause.cycle;
  ASSERT_TRUE(c.reach(k + 2000));
  for (std::uint64_t i = k; i < k + 2000; ++i)
    ASSERT_EQ(c.references_[0].at(i), c.references_[0].at(k)) << "cycle " << i;
  EXPECT_EQ(c.events_.back().event, TrajectoryEvent::STARTED) << "not done while paused";
  const std::string resumed = c.trigger("/cell/trajectory/resume");
  EXPECT_NE(resumed.find("resumed after line 4"), std::string::npos) << resumed;
  const TrajectoryEvent* done = c.waitFor(TrajectoryEvent::DONE, id);
  ASSERT_NE(done, nullptr);
  // Program events come on a topic of their own: in order among themselves, not with `done`.
  ASSERT_TRUE(c.spinUntil([&] { return find(PartProgramEvent::RESUMED) != nullptr; }, 5.0));
  ASSERT_TRUE(c.spinUntil([&] { return find(PartProgramEvent::DWELL) != nullptr; }, 5.0));
  EXPECT_EQ(find(PartProgramEvent::DWELL)->seconds, 0.2);
  ASSERT_TRUE(c.spinUntil([&] { return find(PartProgramEvent::END) != nullptr; }, 5.0));
  EXPECT_EQ(find(PartProgramEvent::END)->line, 8u);
  EXPECT_GT(done->cycle, r.response.end_cycle + 2000) << "the pause took its time";
  // Progress every 100 cycles: the line in execution, the share done rising to 1, the time left
  // falling to 0, paused while held.
  ASSERT_TRUE(c.spinUntil([&] { return !progress.empty() && progress.back().done == 1.0; }, 5.0));
  bool saw_paused = false, saw_line5 = false;
  for (std::size_t i = 0; i < progress.size(); ++i) {
    const ProgramProgress& p = progress[i];
    ASSERT_EQ(p.contour_id, id);
    saw_paused = saw_paused || (p.paused && p.segment == 1);
    saw_line5 = saw_line5 || (p.line == 5 && !p.paused);
    if (i == 0) continue;
    EXPECT_GE(p.done, progress[i - 1].done) << i;
    EXPECT_LE(p.time_left, progress[i - 1].time_left + 1e-12) << i;
    EXPECT_GT(p.elapsed, progress[i - 1].elapsed) << i;
  }
  EXPECT_TRUE(saw_paused);
  EXPECT_TRUE(saw_line5) << "the second move, line 5";
  EXPECT_EQ(progress.back().time_left, 0.0);
  EXPECT_EQ(progress.back().segment, progress.back().segments);

  // A subroutine in a file of its own, beside the program.
  std::filesystem::create_directories("/tmp/pmfbc_programs_test");
  std::ofstream("/tmp/pmfbc_programs_test/square.ngc")
      << "o<square> sub\nG91 G1 X#1 F3000\nG1 Y#1\nG1 X-#1\nG1 Y-#1\nG90\no<square> endsub\nM2\n";
  std::ofstream("/tmp/pmfbc_programs_test/squares.ngc")
      << "G21\no<square> call [5]\no<square> call [2]\nM2\n";
  RunContour f;
  f.request.contour = "gcode";
  f.request.file = "/tmp/pmfbc_programs_test/squares.ngc";
  f = c.call(f);
  ASSERT_TRUE(f.response.success) << f.response.message;
  EXPECT_NE(f.response.message.find("8 segments, 28 mm"), std::string::npos) << f.response.message;
  ASSERT_NE(c.waitFor(TrajectoryEvent::DONE, f.response.contour_id), nullptr);
  ASSERT_TRUE(c.spinUntil(
      [&] { return !progress.empty() && progress.back().contour_id == f.response.contour_id; },
      5.0));
  bool in_square = false;
  for (const ProgramProgress& p : progress)
    in_square = in_square || (p.contour_id == f.response.contour_id && p.file == "square.ngc" &&
                              p.line >= 2 && p.line <= 5);
  EXPECT_TRUE(in_square) << "progress names the subroutine's file and its lines";
}

// The bridge's excitation (open loop, for identification) is refused while a contour runs (it had
// aborted the contour), and its max_travel is bounded by the travel (600,000 samples with a
// max_travel of 1e9 m had moved an axis 77 m).
TEST(TrajectoryGenerator, AnExcitationIsRefusedDuringAContourAndBoundedByTheTravel) {
  Cell& c = *cell;
  Excite e;
  e.request.axis = "x";
  e.request.velocity.assign(100, 0.001);
  e.request.max_travel = 0.01;
  e.request.max_following_error = 0.005;
  e.request.gain = 1.0;
  const RunContour r = c.run("circle", 0.06 / 60.0);  // 60 mm/min: minutes of cycles
  ASSERT_TRUE(r.response.success) << r.response.message;
  ASSERT_NE(c.waitFor(TrajectoryEvent::STARTED, r.response.contour_id), nullptr);
  ASSERT_TRUE(ros::service::call("/cell/excite", e));
  EXPECT_FALSE(e.response.success);
  EXPECT_NE(e.response.message.find("a contour is running (contour " +
                                    std::to_string(r.response.contour_id)),
            std::string::npos)
      << e.response.message;
  EXPECT_EQ(c.events_.back().event, TrajectoryEvent::STARTED) << "the contour was aborted";
  c.trigger("/cell/halt");  // aborts it
  ASSERT_NE(c.waitFor(TrajectoryEvent::ABORTED, r.response.contour_id), nullptr);
  c.trigger("/cell/recover");
  ASSERT_TRUE(c.spinUntil([&] { return c.status_.state == "running"; }, 10.0));
  e.request.max_travel = 1e9;
  ASSERT_TRUE(ros::service::call("/cell/excite", e));
  EXPECT_TRUE(e.response.success) << e.response.message;
  EXPECT_NE(e.response.message.find("max_travel bounded: axis x at "), std::string::npos)
      << e.response.message;
  EXPECT_NE(e.response.message.find("to its travel [-0.5000, 0.5000] m"), std::string::npos)
      << e.response.message;
  // 100 samples, then halted ("excitation of axis x done"): recovered for the next tests.
  ASSERT_TRUE(c.spinUntil([&] { return c.status_.state == "halted"; }, 20.0)) << c.status_.state;
  c.trigger("/cell/recover");
  ASSERT_TRUE(c.spinUntil([&] { return c.status_.state == "running"; }, 10.0));
}

// A program of the package's programs/, by its bare name: the paper's circle.
TEST(TrajectoryGenerator, AProgramFileRunsByItsName) {
  Cell& c = *cell;
  RunContour r;
  r.request.contour = "gcode";
  r.request.file = "circle_30mm.ngc";
  ASSERT_TRUE(ros::service::call("/cell/trajectory/run", r));
  ASSERT_TRUE(r.response.success) << r.response.message;
  EXPECT_NE(r.response.message.find("188.496 mm"), std::string::npos) << r.response.message;
  EXPECT_FALSE(r.response.streamed) << "one plan";
  EXPECT_NE(c.waitFor(TrajectoryEvent::DONE, r.response.contour_id), nullptr);
}

TEST(TrajectoryGenerator, TheFeedOverrideStretchesTheContourAndBadValuesAreIgnored) {
  Cell& c = *cell;
  c.setOverride(0.5);
  c.spinUntil([] { return false; }, 0.3);
  c.setOverride(2.0);  // above max_override: rejected, 0.5 stays
  c.spinUntil([] { return false; }, 0.3);
  const RunContour r = c.gcode("G91 G1 X20 F5000\n");  // 20 mm at 5 m/min, incremental
  ASSERT_TRUE(r.response.success) << r.response.message;
  const TrajectoryEvent* done = c.waitFor(TrajectoryEvent::DONE, r.response.contour_id);
  ASSERT_NE(done, nullptr);
  // At 50 % from the start: the length over half the feed plus the ramps to half the feed
  // (2 sqrt(v / j), since v j < a^2 there), DESIGN.md's a = 1 m/s^2 and j = 20 m/s^3.
  const double v = 0.5 * kFeed;
  const double expected = (0.02 / v + 2.0 * std::sqrt(v / 20.0)) / 1e-3;
  const double ran = static_cast<double>(done->cycle - r.response.start_cycle);
  EXPECT_NEAR(ran, expected, 1.0) << "planned at 100 %: "
                                  << r.response.end_cycle - r.response.start_cycle;
  c.setOverride(1.0);
  c.spinUntil([] { return false; }, 0.3);
}

TEST(TrajectoryGenerator, AHaltAbortsTheContourRefusesNewOnesAndRecoverRunsTheNext) {
  Cell& c = *cell;
  // A very slow circle (60 mm/min, 189,000 cycles: ~6 s of lockstep at ~30,000 cycles/s), so that
  // it still runs when the halt lands however far this node lags behind the cell. (At 0.6 m/min,
  // 19,000 cycles, a cell at 34,000 cycles/s had finished it before the halt came.)
  const RunContour r = c.run("circle", 0.06 / 60.0);
  ASSERT_TRUE(r.response.success) << r.response.message;
  const RunContour again = c.run("line");
  EXPECT_FALSE(again.response.success);
  EXPECT_NE(again.response.message.find("is running"), std::string::npos) << again.response.message;
  ASSERT_TRUE(c.spinUntil([&] { return c.last_cycle_ > r.response.start_cycle + 500; }));
  c.trigger("/cell/halt");
  const TrajectoryEvent* aborted = c.waitFor(TrajectoryEvent::ABORTED, r.response.contour_id);
  ASSERT_NE(aborted, nullptr) << "no abort";
  EXPECT_NE(aborted->message.find("halted"), std::string::npos) << aborted->message;
  const RunContour refused = c.run("line");
  EXPECT_FALSE(refused.response.success);
  EXPECT_NE(refused.response.message.find("the bridge is halted"), std::string::npos)
      << refused.response.message;
  // While halted the references follow the axes: r(k + 8 + lead) = a(k).
  const std::uint64_t k0 = c.last_cycle_ + 50;
  ASSERT_TRUE(c.reach(k0 + 100));
  for (std::uint64_t k = k0; k < k0 + 100; ++k)
    for (std::size_t i = 0; i < 2; ++i)
      ASSERT_EQ(c.references_[i].at(k + kPreview + kLead), c.feedback_[i].at(k)) << "cycle " << k;
  c.trigger("/cell/recover");
  ASSERT_TRUE(c.spinUntil([&] { return c.status_.state == "running"; }, 10.0)) << c.status_.reason;
  const RunContour next = c.run("line");
  ASSERT_TRUE(next.response.success) << next.response.message;
  ASSERT_NE(c.waitFor(TrajectoryEvent::DONE, next.response.contour_id), nullptr);
  EXPECT_EQ(c.status_.state, "running") << c.status_.reason;
}

// A program of 9,000 chords (3 plans of 4,000 segments) read and planned as it runs: its path in
// parts, its references in lockstep exactly those of the program planned whole; an error in a
// later part of the program stops the axes at the end of what was planned and aborts the contour
// with the line.
std::string spiralChords(int n, int bad_line = 0) {
  std::ostringstream p;
  p << std::fixed << std::setprecision(4) << "G21 G90 G17 G64 P0.01 Q0.001\nG1 F5000 X0 Y0\n";
  for (int i = 1; i <= n; ++i) {
    const double a = 0.1 * i / 10.0;
    const double r = 10.0 + 0.001 * i;
    if (i + 2 == bad_line)
      p << "G1 X1 Y1 Q\n";
    else
      p << "X" << r * std::cos(a) - 10.0 << " Y" << r * std::sin(a) << "\n";
  }
  p << "M2\n";
  return p.str();
}

TEST(TrajectoryGenerator, ALongProgramIsReadAndPlannedAsItRuns) {
  Cell& c = *cell;
  const std::string program = spiralChords(9000);
  const RunContour r = c.gcode(program);
  ASSERT_TRUE(r.response.success) << r.response.message;
  EXPECT_TRUE(r.response.streamed) << r.response.message;
  const std::uint32_t id = r.response.contour_id;
  const TrajectoryEvent* done = c.waitFor(TrajectoryEvent::DONE, id, 120.0);
  ASSERT_NE(done, nullptr);
  ASSERT_TRUE(c.reach(done->cycle));

  // The path in parts, one after the other, the last without more.
  std::size_t segments = 0;
  std::size_t parts = 0;
  bool last_more = true;
  for (const ProgrammedPath& p : c.paths_) {
    if (p.contour_id != id) continue;
    EXPECT_EQ(p.first_segment, segments) << "part " << parts;
    segments += p.segments.size();
    last_more = p.more;
    ++parts;
  }
  EXPECT_GE(parts, 3u);
  EXPECT_FALSE(last_more);

  // The references: the program planned whole, from where it started.
  ros::NodeHandle pnh("~");
  std::string config;
  ASSERT_TRUE(pnh.getParam("config", config));
  const TrajectoryConfig cfg = loadTrajectoryConfig(config);
  const std::uint64_t k0 = r.response.start_cycle;
  ProgramOptions options;
  options.start = Eigen::Vector3d(c.references_[0].at(k0), c.references_[1].at(k0), 0.0);
  options.axes = 2;
  options.path_mode = cfg.path_mode;
  options.rapid_feed = cfg.rapid_feed;
  InterpreterOptions interpreter;
  interpreter.interpreter = PMFBC_RS274;
  const PartProgram whole = interpretProgram(program, options, interpreter);
  EXPECT_EQ(segments, whole.moves.size());
  const ProgramPath wp = programPath(whole);
  const Trajectory tr(wp.segments, wp.feeds, cfg.limits, cfg.sample_time, wp.dwells, wp.modes);
  EXPECT_EQ(done->cycle - k0 + 1, tr.cycles());
  double worst = 0.0;
  for (std::uint64_t k = k0; k <= done->cycle; ++k) {
    const Eigen::Vector3d at = tr.at(static_cast<std::int64_t>(k - k0));
    for (std::size_t i = 0; i < 2; ++i)
      worst = std::max(worst, std::abs(c.references_[i].at(k) - at[static_cast<Eigen::Index>(i)]));
  }
  EXPECT_LT(worst, 1e-9) << "against the program planned whole";

  // An error at line 7000: the first plans run, then the axes stop and the contour is aborted.
  const RunContour bad = c.gcode(spiralChords(9000, 7000));
  ASSERT_TRUE(bad.response.success) << bad.response.message;
  const TrajectoryEvent* aborted =
      c.waitFor(TrajectoryEvent::ABORTED, bad.response.contour_id, 120.0);
  ASSERT_NE(aborted, nullptr);
  EXPECT_NE(aborted->message.find("line 7000"), std::string::npos) << aborted->message;
  ASSERT_TRUE(c.reach(aborted->cycle + 50));
  for (std::size_t i = 0; i < 2; ++i)
    for (std::uint64_t k = aborted->cycle; k <= aborted->cycle + 50; ++k)
      EXPECT_EQ(c.references_[i].at(k), c.references_[i].at(aborted->cycle)) << "at rest, " << k;
}

}  // namespace
}  // namespace pmfbc_motion

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_trajectory_generator");
  pmfbc_motion::Cell c;
  pmfbc_motion::cell = &c;
  return RUN_ALL_TESTS();
}
