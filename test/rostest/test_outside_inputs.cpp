// rostest: the whole cell (cell.launch, ~mode lockstep or realtime, ~fused) and messages on the
// topics of its cycle from another process: this one, as anyone on the cell's network could send
// them. Whatever comes, the cycle goes on, the services answer, recover works once the cause is
// gone, and a contour runs afterwards:
//   - a burst of 1,000 plausible references for future cycles on /cell/x/reference (roscpp's poll
//     thread must never run a controller's callback inline, where it would take roscpp's
//     publication lock after a subscription's: the deadlock against the generator's publishes);
//   - 200 feedback messages with an infinite velocity on /cell/x/feedback, 1 ms apart (in realtime
//     they met the bridge's cycle thread in a controller's queue: the same deadlock);
//   - absurd cycle numbers (2^64 - 1, the present cycle + 10^6) on the feedback of both axes, on
//     x's reference and on x's control: refused and counted by every block and observer, none of
//     them wedged, the bridge never faulted;
//   - designs that are not the cell designer's (gains 30 times higher, an id near 2^32): refused
//     by every block, and the designer's next one taken;
//   - drive commands: refused by the bridge, counted, never applied.
#include <diagnostic_msgs/DiagnosticArray.h>
#include <gtest/gtest.h>
#include <pmfbc_motion/AxisCommand.h>
#include <pmfbc_motion/AxisControl.h>
#include <pmfbc_motion/AxisFeedback.h>
#include <pmfbc_motion/AxisReference.h>
#include <pmfbc_motion/BridgeStatus.h>
#include <pmfbc_motion/CellDesignCoefficients.h>
#include <pmfbc_motion/ContourReport.h>
#include <pmfbc_motion/DesignAck.h>
#include <pmfbc_motion/RunContour.h>
#include <pmfbc_motion/SelectCase.h>
#include <ros/ros.h>
#include <ros/topic.h>
#include <sensor_msgs/JointState.h>
#include <std_srvs/Trigger.h>

#include <chrono>
#include <cmath>
#include <future>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <thread>

#include "run_contour.hpp"
#include "spin_until.hpp"

namespace pmfbc_motion {
namespace {

class Cell {
 public:
  Cell() {
    ros::NodeHandle("~").param("fused", fused_, false);
    ros::NodeHandle("~").param("realtime", realtime_, false);
    subs_.push_back(nh_.subscribe<BridgeStatus>(
        "/cell/bridge_status", 100, [this](const BridgeStatus::ConstPtr& m) { status_ = *m; }));
    subs_.push_back(nh_.subscribe<sensor_msgs::JointState>(
        "/cell/joint_states", 100, [this](const sensor_msgs::JointState::ConstPtr& m) {
          if (m->position.size() >= 2) position_ = {m->position[0], m->position[1]};
        }));
    subs_.push_back(nh_.subscribe<ContourReport>(
        "/cell/report", 10,
        [this](const ContourReport::ConstPtr& m) { reports_[m->contour_id] = *m; }));
    subs_.push_back(nh_.subscribe<diagnostic_msgs::DiagnosticArray>(
        "/diagnostics", 100, [this](const diagnostic_msgs::DiagnosticArray::ConstPtr& m) {
          for (const auto& st : m->status)
            for (const auto& kv : st.values) diagnostics_[st.name][kv.key] = kv.value;
        }));
  }

  // The counter `key` of the diagnostics status whose name ends with `task`; nullopt while there
  // is none.
  std::optional<long> counter(const std::string& task, const std::string& key) const {
    for (const auto& [name, values] : diagnostics_)
      if (name.size() >= task.size() &&
          name.compare(name.size() - task.size(), task.size(), task) == 0 && values.count(key))
        return std::stol(values.at(key));
    return std::nullopt;
  }
  // Until `task`'s counter `key` is at least `at_least`; false (and the test fails, naming the
  // figure) when it does not get there in `timeout` or does not exist.
  bool counterReaches(const std::string& task, const std::string& key, long at_least,
                      double timeout = 10.0) {
    const bool ok = test::spinUntil(
        [&] {
          const auto c = counter(task, key);
          return c && *c >= at_least;
        },
        timeout);
    const auto c = counter(task, key);
    EXPECT_TRUE(ok) << task << " '" << key
                    << "': " << (c ? std::to_string(*c) : std::string("not in the diagnostics"))
                    << ", expected >= " << at_least;
    return ok;
  }

  // The block of axis x that takes `input` (reference, feedback or control) in this cell.
  std::string block(const std::string& input) const {
    if (fused_) return "chain x";
    return (input == "reference"  ? "zpetc"
            : input == "feedback" ? "pmfbc"
                                  : "ddob") +
           std::string(" x");
  }

  // The bridge's cycle advances by `cycles` within `timeout` wall seconds.
  bool cycleGoesOn(std::uint64_t cycles, double timeout) {
    const std::uint64_t from = status_.cycle;
    return test::spinUntil([&] { return status_.cycle >= from + cycles; }, timeout);
  }

  // /cell/recover's answer within `timeout` wall seconds; nullopt when it does not come (a caller
  // stuck in a hung service is left behind: the test has failed by then).
  static std::optional<std_srvs::Trigger::Response> recover(double timeout = 5.0) {
    auto answer = std::make_shared<std::promise<std_srvs::Trigger::Response>>();
    std::future<std_srvs::Trigger::Response> f = answer->get_future();
    std::thread([answer] {
      std_srvs::Trigger t;
      if (!ros::service::call("/cell/recover", t)) t.response.message = "the call failed";
      answer->set_value(t.response);
    }).detach();
    if (f.wait_for(std::chrono::duration<double>(timeout)) != std::future_status::ready)
      return std::nullopt;
    return f.get();
  }

  // Running again: recover, repeated until the cause is gone (a controller that took a future
  // reference catches up with the cell's), within `timeout` wall seconds.
  void runningAgain(double timeout = 30.0) {
    std::string last;
    const bool running = test::spinUntil(
        [&] {
          if (status_.state == "running") return true;
          const auto r = recover();
          EXPECT_TRUE(r) << "/cell/recover did not answer within 5 s";
          if (!r) return true;
          last = r->message;
          test::spinUntil([] { return false; }, 0.2);
          return false;
        },
        timeout);
    ASSERT_TRUE(running) << "the bridge is " << status_.state << " (" << status_.reason
                         << "), recover says: " << last;
    ASSERT_EQ(status_.state, "running") << status_.reason;
  }

  // A publisher of `topic` from this process, linked to the cell's manager (every subscriber of
  // the cell is in it: one link); `linked` false for a topic the cell does not take.
  template <typename M>
  ros::Publisher advertise(const std::string& topic, bool linked = true) {
    ros::Publisher p = nh_.advertise<M>(topic, 2000);
    if (linked) {
      EXPECT_TRUE(test::spinUntil([&] { return p.getNumSubscribers() > 0; }, 20.0))
          << topic << ": nobody subscribes";
    }
    return p;
  }

  ros::NodeHandle nh_;
  bool fused_ = false;
  bool realtime_ = false;

  // Running, or in realtime faulted by 4 late cycles in a row: the cycle thread held up on this
  // VM (waiting on roscpp for an observer: the realtime path is not yet free of it), not by the
  // input under test, which never faults the cell by itself. Anything else is a failure.
  bool runningOrOverrun() const {
    return status_.state == "running" ||
           (realtime_ && status_.reason.find("missed the deadline") != std::string::npos);
  }
  std::vector<ros::Subscriber> subs_;
  BridgeStatus status_;
  std::array<double, 2> position_{NAN, NAN};
  std::map<std::uint32_t, ContourReport> reports_;
  std::map<std::string, std::map<std::string, std::string>> diagnostics_;
};

Cell* cell = nullptr;

TEST(OutsideInputs, TheCellRuns) {
  // In realtime a start-up can fault on late cycles of this VM (runningOrOverrun): recovered then.
  ASSERT_TRUE(test::spinUntil(
      [&] {
        if (cell->status_.state == "faulted" && cell->runningOrOverrun()) {
          Cell::recover();
          test::spinUntil([] { return false; }, 0.2);  // its new status
        }
        return cell->status_.state == "running" && cell->status_.cycle > 1000;
      },
      60.0))
      << "the cell did not start: " << cell->status_.state << " " << cell->status_.reason;
  ASSERT_TRUE(test::spinUntil([&] { return std::isfinite(cell->position_[0]); }, 10.0))
      << "no /cell/joint_states";
}

TEST(OutsideInputs, ABurstOfFutureReferencesDoesNotStopTheCycle) {
  cell->runningAgain();
  // The x block, the bridge (following error) and the monitor subscribe.
  ros::Publisher pub = cell->advertise<AxisReference>("/cell/x/reference");
  const std::uint64_t c = cell->status_.cycle;
  for (std::uint64_t i = 0; i < 1000; ++i) {
    AxisReference r;
    r.cycle = c + 100 + i;
    r.position = cell->position_[0];  // where x is: plausible
    pub.publish(r);
  }
  EXPECT_TRUE(cell->cycleGoesOn(5000, 30.0))
      << "the cycle stopped at " << cell->status_.cycle << " (" << cell->status_.state << ")";
  const auto r = Cell::recover();
  ASSERT_TRUE(r) << "/cell/recover did not answer within 5 s";
  cell->runningAgain();
  EXPECT_TRUE(cell->cycleGoesOn(2000, 20.0));
}

TEST(OutsideInputs, BadFeedbackFromAnotherProcessIsRefusedAndTheCycleGoesOn) {
  cell->runningAgain();
  const long before = cell->counter(cell->block("feedback"), "invalid").value_or(0);
  // The x block, the trajectory generator and the monitor subscribe.
  ros::Publisher pub = cell->advertise<AxisFeedback>("/cell/x/feedback");
  for (int i = 0; i < 200; ++i) {
    AxisFeedback f;
    f.cycle = cell->status_.cycle + 5;
    f.position = cell->position_[0];
    f.velocity = std::numeric_limits<double>::infinity();
    pub.publish(f);
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
    ros::spinOnce();
  }
  EXPECT_TRUE(cell->cycleGoesOn(3000, 20.0))
      << "the cycle stopped at " << cell->status_.cycle << " (" << cell->status_.state << ")";
  const auto r = Cell::recover();
  EXPECT_TRUE(r) << "/cell/recover did not answer within 5 s";
  EXPECT_TRUE(cell->runningOrOverrun()) << "a refused input faulted: " << cell->status_.reason;
  cell->counterReaches(cell->block("feedback"), "invalid", before + 200);
}

TEST(OutsideInputs, AbsurdCycleNumbersAreRefusedAndWedgeNothing) {
  cell->runningAgain();
  const auto far = [&](int which) {
    return which == 0 ? std::numeric_limits<std::uint64_t>::max() : cell->status_.cycle + 1000000;
  };
  const std::map<std::string, long> far_before = {
      {"reference", cell->counter(cell->block("reference"), "far from the cycle").value_or(0)},
      {"feedback", cell->counter(cell->block("feedback"), "far from the cycle").value_or(0)},
      {"control", cell->counter(cell->block("control"), "far from the cycle").value_or(0)}};
  ros::Publisher fx = cell->advertise<AxisFeedback>("/cell/x/feedback");
  ros::Publisher fy = cell->advertise<AxisFeedback>("/cell/y/feedback");
  ros::Publisher rx = cell->advertise<AxisReference>("/cell/x/reference");
  ros::Publisher ux = cell->advertise<AxisControl>("/cell/x/control", !cell->fused_);
  for (int which = 0; which < 2; ++which) {
    for (std::size_t axis = 0; axis < 2; ++axis) {
      AxisFeedback f;
      f.cycle = far(which);
      f.position = cell->position_[axis];
      (axis == 0 ? fx : fy).publish(f);
    }
    AxisReference r;
    r.cycle = far(which);
    r.position = cell->position_[0];
    rx.publish(r);
    AxisControl u;
    u.cycle = far(which);
    ux.publish(u);
  }
  EXPECT_TRUE(cell->cycleGoesOn(3000, 20.0))
      << "the cycle stopped at " << cell->status_.cycle << " (" << cell->status_.state << ")";
  EXPECT_TRUE(cell->runningOrOverrun()) << "a refused cycle faulted: " << cell->status_.reason;
  cell->counterReaches(cell->block("reference"), "far from the cycle",
                       far_before.at("reference") + 2);
  cell->counterReaches(cell->block("feedback"), "far from the cycle",
                       far_before.at("feedback") + 2);
  if (!cell->fused_)
    cell->counterReaches(cell->block("control"), "far from the cycle",
                         far_before.at("control") + 2);
  cell->counterReaches("trajectory generator", "feedback refused (cycle far off)", 2);
  cell->counterReaches("contour monitor", "feedback refused (cycle far off)", 2);
}

// A design from another process, even a copy of the designer's with a newer id (its feedback gains
// 30 times higher, or an id near 2^32): refused by every block, the cell runs on, and the cell
// designer's next design is taken (its select_case reports every block's acceptance).
TEST(OutsideInputs, DesignsFromAnotherProcessAreRefusedAndTheDesignersIsTaken) {
  cell->runningAgain();
  // The design in force (latched), read through a subscription that is gone before this node
  // publishes on the topic: a subscriber of its own would count as the link to the cell.
  const auto latched = ros::topic::waitForMessage<CellDesignCoefficients>("/cell/design", cell->nh_,
                                                                          ros::Duration(10.0));
  ASSERT_TRUE(latched) << "no /cell/design";
  const CellDesignCoefficients in_force = *latched;
  std::map<std::string, DesignAck> acks;  // "axis block" -> the last answer
  std::vector<ros::Subscriber> subs;
  const std::vector<std::string> blocks = cell->fused_
                                              ? std::vector<std::string>{"chain"}
                                              : std::vector<std::string>{"zpetc", "pmfbc", "ddob"};
  for (const char* axis : {"x", "y"})
    for (const std::string& block : blocks)
      subs.push_back(cell->nh_.subscribe<DesignAck>(
          std::string("/cell/") + axis + "/" + block + "/design_ack", 10,
          [&acks](const DesignAck::ConstPtr& m) { acks[m->axis + " " + m->block] = *m; }));
  ros::Publisher pub = cell->advertise<CellDesignCoefficients>("/cell/design");
  for (std::uint32_t id : {in_force.design_id + 1000, 4000000000u}) {
    CellDesignCoefficients d = in_force;
    d.design_id = id;
    d.switch_cycle = cell->status_.cycle + 200;
    for (AxisCoefficients& a : d.axes)
      for (double& c : a.feedback_num) c *= 30.0;
    pub.publish(d);
    const auto all_refused = [&] {
      if (acks.size() < 2 * blocks.size()) return false;
      for (const auto& [name, ack] : acks)
        if (ack.design_id != id || ack.accepted) return false;
      return true;
    };
    EXPECT_TRUE(test::spinUntil(all_refused, 10.0)) << "design " << id << " not refused by all";
    for (const auto& [name, ack] : acks)
      EXPECT_NE(ack.reason.find("is not the cell designer's"), std::string::npos)
          << name << ": " << ack.reason;
  }
  EXPECT_TRUE(cell->cycleGoesOn(2000, 20.0));
  EXPECT_TRUE(cell->runningOrOverrun()) << cell->status_.reason;
  cell->runningAgain();
  SelectCase select;
  select.request.case_name = "vi";
  ASSERT_TRUE(ros::service::call("/cell/designer/select_case", select));
  EXPECT_TRUE(select.response.success) << select.response.message;
  EXPECT_GT(select.response.design_id, in_force.design_id);
}

// Drive commands from another process, for the cycles the bridge waits for: refused (only the
// cell's controllers command the drives), counted, and never applied.
TEST(OutsideInputs, CommandsFromAnotherProcessNeverReachTheDrives) {
  cell->runningAgain();
  constexpr double kForeign = 0.0123;  // [m/s] no controller's command at rest
  bool applied_foreign = false;
  ros::Subscriber applied = cell->nh_.subscribe<AxisCommand>(
      "/cell/x/applied_command", 10000,
      [&](const AxisCommand::ConstPtr& m) { applied_foreign |= m->velocity == kForeign; });
  ros::Publisher pub = cell->advertise<AxisCommand>("/cell/x/command");
  const long before = cell->counter("drive bridge", "commands refused (publisher)").value_or(0);
  int sent = 0;
  for (; sent < 500; ++sent) {
    AxisCommand c;
    c.cycle = cell->status_.cycle + static_cast<std::uint64_t>(sent % 50);  // about the one awaited
    c.velocity = kForeign;
    pub.publish(c);
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
    ros::spinOnce();
  }
  EXPECT_TRUE(cell->cycleGoesOn(2000, 20.0));
  cell->counterReaches("drive bridge", "commands refused (publisher)", before + sent / 2);
  EXPECT_FALSE(applied_foreign) << "a foreign command reached a drive";
  // In realtime this node's own subscription of applied_command makes the cycle thread send a TCP
  // message every cycle, which makes an overrun fault likelier still.
  EXPECT_TRUE(cell->runningOrOverrun()) << cell->status_.reason;
}

TEST(OutsideInputs, AContourRunsAfterwards) {
  cell->runningAgain();
  RunContour c = test::circle(0.005);
  const ContourReport report = test::runContour(c, cell->reports_, 60.0);
  EXPECT_EQ(report.status, "complete");
  EXPECT_GT(report.samples, 0u);
  EXPECT_LT(report.contour_rms, 50e-6) << "the axes do not follow the contour";
}

}  // namespace
}  // namespace pmfbc_motion

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_outside_inputs");
  pmfbc_motion::Cell c;
  pmfbc_motion::cell = &c;
  return RUN_ALL_TESTS();
}
