// rostest: two whole cells in one ROS graph (two_cells.test: cell.launch cell:=mill1 and
// cell:=mill2, in lockstep, side by side). Each has its own manager, designer, controllers,
// bridge, generator and monitor; nothing of one may reach the other:
//   - each cell's names, sim clock (/mill1/clock, /mill2/clock; nothing on /clock) and tf frames
//     (mill1/machine -> mill1/tool under world) are its own;
//   - the same circle run on both at once gives both the report of one cell alone (lockstep
//     repeats exactly), each with one sample per cycle of its own contour;
//   - a case selected on one cell changes only that cell's design; a halt of one leaves the other
//     running a contour;
//   - no block of either cell refused a design or a far-off cycle, or saw an invalid input.
#include <diagnostic_msgs/DiagnosticArray.h>
#include <gtest/gtest.h>
#include <pmfbc_motion/AxisFeedback.h>
#include <pmfbc_motion/BridgeStatus.h>
#include <pmfbc_motion/CellDesignCoefficients.h>
#include <pmfbc_motion/ContourReport.h>
#include <pmfbc_motion/RunContour.h>
#include <pmfbc_motion/SelectCase.h>
#include <ros/master.h>
#include <ros/ros.h>
#include <std_srvs/Trigger.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include <cmath>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "run_contour.hpp"
#include "spin_until.hpp"

namespace pmfbc_motion {
namespace {

// One cell's reports, designs, cycle and bridge state, as seen from outside.
class CellView {
 public:
  explicit CellView(const std::string& ns) : ns_(ns) {
    subs_.push_back(nh_.subscribe<ContourReport>(
        ns + "/report", 10,
        [this](const ContourReport::ConstPtr& m) { reports_[m->contour_id] = *m; }));
    subs_.push_back(nh_.subscribe<CellDesignCoefficients>(
        ns + "/design", 10,
        [this](const CellDesignCoefficients::ConstPtr& m) { designs_[m->design_id] = *m; }));
    subs_.push_back(nh_.subscribe<AxisFeedback>(
        ns + "/x/feedback", 1000, [this](const AxisFeedback::ConstPtr& m) { cycle_ = m->cycle; }));
    subs_.push_back(nh_.subscribe<BridgeStatus>(
        ns + "/bridge_status", 10, [this](const BridgeStatus::ConstPtr& m) { status_ = *m; }));
  }

  bool started() const { return cycle_ > 100 && !designs_.empty() && !status_.state.empty(); }

  // Starts a 30 mm circle at 5 m/min; its contour id, 0 when refused (a test failure).
  std::uint32_t startCircle() {
    RunContour r = test::circle(0.03);
    EXPECT_TRUE(ros::service::call(ns_ + "/trajectory/run", r)) << ns_;
    EXPECT_TRUE(r.response.success) << ns_ << ": " << r.response.message;
    planned_[r.response.contour_id] = r.response.end_cycle - r.response.start_cycle + 1 + 300;
    return r.response.success ? r.response.contour_id : 0;
  }

  void select(const std::string& name) {
    SelectCase s;
    s.request.case_name = name;
    ASSERT_TRUE(ros::service::call(ns_ + "/designer/select_case", s)) << ns_;
    ASSERT_TRUE(s.response.success) << s.response.message;
    const std::uint32_t id = s.response.design_id;
    ASSERT_TRUE(test::spinUntil(
        [&] {
          return designs_.count(id) &&
                 cycle_ > designs_[id].switch_cycle + designs_[id].blend_cycles + 50;
        },
        60.0))
        << ns_ << ": case " << name << " never came into force";
  }

  bool trigger(const std::string& service) {
    std_srvs::Trigger t;
    return ros::service::call(ns_ + "/" + service, t) && t.response.success;
  }

  std::string ns_;
  ros::NodeHandle nh_;
  std::vector<ros::Subscriber> subs_;
  std::map<std::uint32_t, ContourReport> reports_;
  std::map<std::uint32_t, std::uint64_t> planned_;  // samples per contour
  std::map<std::uint32_t, CellDesignCoefficients> designs_;
  std::uint64_t cycle_ = 0;
  BridgeStatus status_;
};

class TwoCells : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_TRUE(test::spinUntil([&] { return mill1_.started() && mill2_.started(); }, 60.0))
        << "the two cells did not start";
  }
  // Both reports of contours `a` (mill1) and `b` (mill2), or a failure.
  void awaitBoth(std::uint32_t a, std::uint32_t b) {
    ASSERT_TRUE(test::spinUntil(
        [&] { return mill1_.reports_.count(a) > 0 && mill2_.reports_.count(b) > 0; }, 180.0))
        << "reports of mill1 contour " << a << " and mill2 contour " << b;
  }

  CellView mill1_{"/mill1"};
  CellView mill2_{"/mill2"};
};

TEST_F(TwoCells, EachCellHasItsOwnNamesClockAndFrames) {
  ros::master::V_TopicInfo topics;
  ASSERT_TRUE(ros::master::getTopics(topics));
  std::set<std::string> published;
  for (const auto& t : topics) published.insert(t.name);
  for (const char* name :
       {"/mill1/clock", "/mill2/clock", "/mill1/x/feedback", "/mill2/y/command", "/mill1/design",
        "/mill2/design", "/mill1/report", "/mill2/bridge_status"})
    EXPECT_TRUE(published.count(name)) << name << " is not published";
  EXPECT_FALSE(published.count("/clock")) << "a cell publishes the shared /clock";
  EXPECT_FALSE(published.count("/cell/design")) << "a name under the default /cell";
  for (const char* service : {"/mill1/trajectory/run", "/mill2/trajectory/run", "/mill1/recover",
                              "/mill2/designer/select_case", "/mill1/identify"})
    EXPECT_TRUE(ros::service::exists(service, false)) << service;

  // tf: each cell's tool under its own machine frame, both machine frames under world, and no
  // other frame.
  tf2_ros::Buffer buffer;
  tf2_ros::TransformListener listener(buffer);
  const auto linked = [&](const char* parent, const char* child) {
    return buffer.canTransform(parent, child, ros::Time(0));
  };
  EXPECT_TRUE(test::spinUntil(
      [&] {
        return linked("world", "mill1/tool") && linked("world", "mill2/tool") &&
               linked("mill1/machine", "mill1/tool") && linked("mill2/machine", "mill2/tool");
      },
      10.0))
      << buffer.allFramesAsString();
  std::vector<std::string> frames;
  buffer._getFrameStrings(frames);
  EXPECT_EQ(std::set<std::string>(frames.begin(), frames.end()),
            (std::set<std::string>{"world", "mill1/machine", "mill1/tool", "mill2/machine",
                                   "mill2/tool"}));
}

TEST_F(TwoCells, TheSameCircleOnBothAtOnceGivesBothTheReportOfOneCellAlone) {
  const std::uint32_t a = mill1_.startCircle();
  const std::uint32_t b = mill2_.startCircle();
  awaitBoth(a, b);
  const ContourReport& r1 = mill1_.reports_[a];
  const ContourReport& r2 = mill2_.reports_[b];
  const std::vector<std::pair<const ContourReport*, std::uint64_t>> both = {
      {&r1, mill1_.planned_[a]}, {&r2, mill2_.planned_[b]}};
  for (const auto& [r, planned] : both) {
    EXPECT_EQ(r->status, "complete");
    EXPECT_EQ(r->case_name, "vi");
    EXPECT_EQ(r->samples, planned) << "one sample per cycle of its own contour";
  }
  // Case (vi) on the 5 m/min circle (make run's report: 0.0013 mm contour, 0.0014 mm tracking
  // RMS); in lockstep a freshly started cell repeats it, whatever the other cell does.
  EXPECT_NEAR(r1.contour_rms, 1.3e-6, 0.2e-6);
  EXPECT_NEAR(r1.contour_rms, r2.contour_rms, 1e-3 * r1.contour_rms);
  EXPECT_NEAR(r1.tracking_rms, r2.tracking_rms, 1e-3 * r1.tracking_rms);
  EXPECT_NEAR(r1.roundness, r2.roundness, 1e-3 * r1.roundness);
  std::printf("two cells: mill1 %.5f / %.5f mm, mill2 %.5f / %.5f mm (contour / tracking RMS)\n",
              r1.contour_rms * 1e3, r1.tracking_rms * 1e3, r2.contour_rms * 1e3,
              r2.tracking_rms * 1e3);
}

TEST_F(TwoCells, ACaseOrAHaltOnOneCellLeavesTheOtherAlone) {
  const std::uint32_t mill2_design = mill2_.designs_.rbegin()->first;
  mill1_.select("i");
  EXPECT_EQ(mill2_.designs_.rbegin()->first, mill2_design) << "mill2 got a new design";
  EXPECT_EQ(mill2_.designs_.rbegin()->second.case_name, "vi");

  std::uint32_t a = mill1_.startCircle();
  std::uint32_t b = mill2_.startCircle();
  awaitBoth(a, b);
  EXPECT_EQ(mill1_.reports_[a].case_name, "i");
  EXPECT_EQ(mill2_.reports_[b].case_name, "vi");
  EXPECT_GT(mill1_.reports_[a].contour_rms, 50e-6) << "case (i): the paper's 0.13 mm";
  EXPECT_LT(mill2_.reports_[b].contour_rms, 5e-6) << "case (vi): about 1 um";

  // mill1 halted: mill2 runs a whole circle meanwhile.
  ASSERT_TRUE(mill1_.trigger("halt"));
  ASSERT_TRUE(test::spinUntil([&] { return mill1_.status_.state == "halted"; }, 10.0));
  b = mill2_.startCircle();
  ASSERT_TRUE(test::spinUntil([&] { return mill2_.reports_.count(b) > 0; }, 180.0));
  EXPECT_EQ(mill2_.reports_[b].status, "complete");
  EXPECT_EQ(mill2_.status_.state, "running");
  EXPECT_EQ(mill1_.status_.state, "halted");
  ASSERT_TRUE(mill1_.trigger("recover"));
  ASSERT_TRUE(test::spinUntil([&] { return mill1_.status_.state == "running"; }, 10.0));
  for (const CellView* c : {&mill1_, &mill2_}) {
    EXPECT_EQ(c->status_.missing_commands, 0u) << c->ns_;
    EXPECT_EQ(c->status_.reason, "") << c->ns_;
  }
}

// Every block of both cells (diagnostics hardware ids mill1/x ... mill2/y): nothing refused.
TEST_F(TwoCells, NoBlockOfEitherCellSawTheOthersMessages) {
  std::map<std::string, std::map<std::string, std::string>> blocks;  // hardware id + name -> values
  ros::NodeHandle nh;
  ros::Subscriber diag = nh.subscribe<diagnostic_msgs::DiagnosticArray>(
      "/diagnostics", 100, [&](const diagnostic_msgs::DiagnosticArray::ConstPtr& m) {
        for (const auto& st : m->status) {
          const std::string& id = st.hardware_id;  // a block's: <cell>/<axis>
          if (id.rfind("mill", 0) != 0 || id.find('/') == std::string::npos ||
              id.find("drives") != std::string::npos)
            continue;
          for (const auto& kv : st.values)
            blocks[st.hardware_id + " " + st.name][kv.key] = kv.value;
        }
      });
  std::size_t with_counts = 0;
  ASSERT_TRUE(test::spinUntil(
      [&] {
        with_counts = 0;
        for (const auto& [name, values] : blocks) with_counts += values.count("rejected designs");
        return with_counts >= 12;  // 2 cells x 2 axes x 3 blocks
      },
      15.0))
      << "diagnostics of " << with_counts << " blocks";
  std::set<std::string> ids;
  for (const auto& [name, values] : blocks) {
    if (!values.count("rejected designs")) continue;
    ids.insert(name.substr(0, name.find(' ')));
    for (const char* key : {"rejected designs", "far from the cycle", "invalid"}) {
      ASSERT_TRUE(values.count(key)) << name << ": no '" << key << "'";
      EXPECT_EQ(values.at(key), "0") << name << ": " << key;
    }
  }
  EXPECT_EQ(ids, (std::set<std::string>{"mill1/x", "mill1/y", "mill2/x", "mill2/y"}));
}

}  // namespace
}  // namespace pmfbc_motion

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_two_cells");
  ros::NodeHandle nh;
  return RUN_ALL_TESTS();
}
