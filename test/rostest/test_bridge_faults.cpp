// rostest: the whole controller chain with the drive bridge and the simulated DYNA 1007 axes, in
// lockstep. This node is the reference source (a slow 5 mm circle that pauses while the bridge is
// not running, as the trajectory generator will) and the observer. Per scenario (~scenario) a fault
// is provoked at cycle 500; the bridge must be halted with zero commands and the reason published
// within the configured cycles, and recover only when the cause is gone. In scenario nan the x
// DDOB's command is remapped to command_raw and relayed here, with a NaN for cycle 500; in scenario
// oscillating the same relay sends +-1 m/s from cycle 500 on (what a design that makes the loop
// oscillate would command), alternating so that the following error stays small. In scenario
// thread_fails the bridge's cycle thread throws at cycle 500 (~inject/cycle_thread_throws_at).
// Scenario bad_inputs sends bad messages beside the good ones (a NaN, a repeated and an old
// reference; an old, a NaN, an absurd feedback and one with an absurd velocity alone; a design for
// x alone): each is rejected and counted in the blocks' diagnostics (a bad feedback by the PMFBC,
// so none reaches the DDOB, which takes the feedback from the PMFBC's output), the bridge never
// faults, and (scripts/test) the feedback stream is byte-identical to scenario none's. With
// ~blocks: [chain] (bridge_faults.test fused:=true) the same for the fused chain nodelets.
#include <diagnostic_msgs/DiagnosticArray.h>
#include <gtest/gtest.h>
#include <nodelet/NodeletUnload.h>
#include <pmfbc_motion/AxisCommand.h>
#include <pmfbc_motion/AxisFeedback.h>
#include <pmfbc_motion/AxisReference.h>
#include <pmfbc_motion/BridgeStatus.h>
#include <pmfbc_motion/CellDesignCoefficients.h>
#include <pmfbc_motion/DesignAck.h>
#include <ros/ros.h>
#include <std_msgs/Bool.h>
#include <std_srvs/Trigger.h>
#include <unistd.h>

#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <optional>

#include "spin_until.hpp"

namespace pmfbc_motion {
namespace {

constexpr std::size_t kPreview = 8;
constexpr std::uint64_t kFaultAt = 500;

double reference(std::size_t axis, std::uint64_t k) {
  const double t = 1e-3 * static_cast<double>(k);
  const double theta = 2.0 * (t - 0.2 * (1.0 - std::exp(-t / 0.2)));  // from rest to 2 rad/s
  return axis == 0 ? 0.005 * (1.0 - std::cos(theta)) : 0.005 * std::sin(theta);
}

class Observer {
 public:
  explicit Observer(std::string scenario) : scenario_(std::move(scenario)) {
    ros::NodeHandle("~").param("blocks", blocks_, {"zpetc", "pmfbc", "ddob"});
    std::vector<ros::Subscriber> applied;
    for (std::size_t i = 0; i < 2; ++i) {
      const std::string ns = std::string("/cell/") + (i == 0 ? "x" : "y");
      reference_pub_[i] = nh_.advertise<AxisReference>(ns + "/reference", 100);
      command_pub_[i] = nh_.advertise<AxisCommand>(ns + "/command", 100);
      applied.push_back(nh_.subscribe<AxisCommand>(
          ns + "/applied_command", 10000,
          [this, i](const AxisCommand::ConstPtr& m) { applied_[i][m->cycle] = m->velocity; }));
    }
    // The applied commands connected before the feedback: this node is the reference source, so
    // the cell moves only once it has the feedback, and by then every applied command reaches it
    // (connected later, the first hundreds of cycles could have gone by at ~20,000 cycles/s).
    applied_linked_ = spinUntil(
        [&] { return applied[0].getNumPublishers() > 0 && applied[1].getNumPublishers() > 0; },
        30.0);
    subs_.insert(subs_.end(), applied.begin(), applied.end());
    for (std::size_t i = 0; i < 2; ++i) {
      const std::string ns = std::string("/cell/") + (i == 0 ? "x" : "y");
      subs_.push_back(nh_.subscribe<AxisFeedback>(
          ns + "/feedback", 10000,
          [this, i](const AxisFeedback::ConstPtr& m) { onFeedback(i, *m); }, ros::VoidConstPtr(),
          ros::TransportHints().tcpNoDelay()));
    }
    if (scenario_ == "nan" || scenario_ == "oscillating") {
      subs_.push_back(nh_.subscribe<AxisCommand>(
          "/cell/x/command_raw", 100,
          [this](const AxisCommand::ConstPtr& m) {
            auto c = boost::make_shared<AxisCommand>(*m);
            if (scenario_ == "nan" && c->cycle == kFaultAt) c->velocity = std::nan("");
            // What a design that makes the loop oscillate commands: +-1 m/s, saturated and
            // rate-limited every cycle, in the order + - - + (the axis stays near the reference:
            // the following-error limit alone would not see it).
            if (scenario_ == "oscillating" && c->cycle >= kFaultAt)
              c->velocity = c->cycle % 4 == 0 || c->cycle % 4 == 3 ? 1.0 : -1.0;
            command_pub_[0].publish(c);
          },
          ros::VoidConstPtr(), ros::TransportHints().tcpNoDelay()));
    }
    subs_.push_back(nh_.subscribe<BridgeStatus>(
        "/cell/bridge_status", 100, [this](const BridgeStatus::ConstPtr& m) {
          status_ = *m;
          if (m->state != "running" && first_fault_.state.empty()) first_fault_ = *m;
        }));
    estop_pub_ = nh_.advertise<std_msgs::Bool>("/cell/estop", 1, true);
    if (scenario_ == "bad_inputs") {
      inject_feedback_pub_ = nh_.advertise<AxisFeedback>("/cell/x/feedback", 10);
      design_pub_ = nh_.advertise<CellDesignCoefficients>("/cell/design", 1);
      subs_.push_back(nh_.subscribe<CellDesignCoefficients>(
          "/cell/design", 2, [this](const CellDesignCoefficients::ConstPtr& m) {
            if (m->axes.size() == 2) design_ = *m;
          }));
      for (const char* axis : {"x", "y"})
        for (const std::string& block : blocks_)
          subs_.push_back(nh_.subscribe<DesignAck>(
              std::string("/cell/") + axis + "/" + block + "/design_ack", 10,
              [this](const DesignAck::ConstPtr& m) { acks_[m->axis + " " + m->block] = *m; }));
    }
    if (scenario_ == "bad_inputs" || scenario_ == "realtime")
      subs_.push_back(nh_.subscribe<diagnostic_msgs::DiagnosticArray>(
          "/diagnostics", 100, [this](const diagnostic_msgs::DiagnosticArray::ConstPtr& m) {
            for (const auto& st : m->status)
              for (const auto& kv : st.values) diagnostics_[st.name][kv.key] = kv.value;
          }));
  }

  // Scenario bad_inputs: what is sent beside the good messages, at the feedback of y's cycle k.
  void injectBad(std::uint64_t k) {
    const auto send_reference = [&](std::uint64_t cycle, double position) {
      auto r = boost::make_shared<AxisReference>();
      r->cycle = cycle;
      r->position = position;
      reference_pub_[0].publish(r);
    };
    const auto feedback = [&](std::uint64_t cycle, double position, double velocity) {
      injected_to_ = std::min(injected_to_, inject_feedback_pub_.getNumSubscribers());
      auto f = boost::make_shared<AxisFeedback>();
      f->cycle = cycle;
      f->position = position;
      f->velocity = velocity;
      inject_feedback_pub_.publish(f);
    };
    if (k == 1000) send_reference(k + kPreview, std::nan(""));                          // NaN
    if (k == 1200) send_reference(k + kPreview, reference(0, path_cycle_ + kPreview));  // again
    if (k == 1400) send_reference(k + kPreview - 300, 0.0);                             // old
    if (k == 1600) feedback(k - 300, positions_[0].at(k - 300), 0.0);                   // old
    if (k == 1800) feedback(k, std::nan(""), std::nan(""));                             // NaN
    if (k == 2000) feedback(k, 1e9, 1e9);                                               // absurd
    if (k == 2100) feedback(k, 0.0, 1e9);  // a valid position beside an absurd velocity
    if (k == 2200) {                       // a design for x alone, to switch at 2400
      CellDesignCoefficients d = design_;
      d.design_id += 100;
      d.switch_cycle = 2400;
      d.axes.resize(1);
      design_sent_ = !design_.axes.empty() && d.axes[0].axis == "x";
      design_pub_.publish(d);
    }
  }

  void onFeedback(std::size_t i, const AxisFeedback& f) {
    // This node's own bad feedback comes back on the topic too: not the bridge's.
    if (!(std::abs(f.position) < 1.0) || f.cycle < last_cycle_) return;
    // The path pauses while the bridge is halted or faulted (a status in hand saying so).
    const bool stopped = status_.state == "halted" || status_.state == "faulted";
    if (i == 0 && f.cycle > last_cycle_ && !stopped) ++path_cycle_;
    // Realtime: for the next cycle, as the trajectory generator runs ahead (~lead), so that the
    // reference is there before the feedback it is joined with; lockstep waits for it anyway.
    const std::uint64_t lead = scenario_ == "realtime" ? 1 : 0;
    auto r = boost::make_shared<AxisReference>();
    r->cycle = f.cycle + kPreview + lead;
    r->position = reference(i, path_cycle_ + kPreview + lead);
    reference_pub_[i].publish(r);
    positions_[i][f.cycle] = f.position;
    velocities_[i][f.cycle] = f.velocity;
    last_cycle_ = std::max(last_cycle_, f.cycle);
    // The fault is provoked here, at cycle 500 itself: lockstep waits for this node's references,
    // so the cell cannot run on while the request is under way.
    if (i == 1 && f.cycle == kFaultAt) provoke();
    if (i == 1 && scenario_ == "bad_inputs") injectBad(f.cycle);
  }

  void provoke() {
    if (scenario_ == "estop") {
      std_msgs::Bool b;
      b.data = true;
      estop_pub_.publish(b);
    } else if (scenario_ == "halt") {
      bool ok = false;
      halt_answer_ = trigger("/cell/halt", &ok);
      halt_ok_ = ok;
    } else if (scenario_ == "missing") {
      nodelet::NodeletUnload u;
      u.request.name = "/cell/y/ddob";
      unload_ok_ = ros::service::call("/cell/manager/unload_nodelet", u) && u.response.success;
    }
  }

  template <typename Done>
  bool spinUntil(Done done, double timeout) {
    return test::spinUntil(done, timeout);
  }

  // Until the feedback and the applied commands of cycle k are in (separate topics: no order).
  // Cycle k's applied commands and feedback of both axes are in (each on a topic of its own).
  bool reachCycle(std::uint64_t k, double timeout = 30.0) {
    return spinUntil(
        [&] {
          return last_cycle_ >= k && applied_[0].count(k) && applied_[1].count(k) &&
                 velocities_[0].count(k) && velocities_[1].count(k);
        },
        timeout);
  }

  std::string trigger(const std::string& service, bool* success) {
    std_srvs::Trigger t;
    if (!ros::service::call(service, t)) return "service call failed";
    *success = t.response.success;
    return t.response.message;
  }

  ros::NodeHandle nh_;
  std::string scenario_;
  std::vector<std::string> blocks_;  // the controller nodelets of an axis that answer designs
  std::array<ros::Publisher, 2> reference_pub_;
  std::array<ros::Publisher, 2> command_pub_;
  ros::Publisher estop_pub_;
  std::vector<ros::Subscriber> subs_;
  std::array<std::map<std::uint64_t, double>, 2> positions_;
  std::array<std::map<std::uint64_t, double>, 2> velocities_;
  std::array<std::map<std::uint64_t, double>, 2> applied_;
  bool applied_linked_ = false;  // both applied_command topics connected within 30 s
  std::uint64_t last_cycle_ = 0;
  std::uint64_t path_cycle_ = 0;  // advances only while the bridge runs
  std::string halt_answer_;
  bool halt_ok_ = false;
  bool unload_ok_ = false;
  BridgeStatus status_;
  BridgeStatus first_fault_;
  // Scenario bad_inputs.
  ros::Publisher inject_feedback_pub_, design_pub_;
  CellDesignCoefficients design_;
  bool design_sent_ = false;
  std::uint32_t injected_to_ = UINT32_MAX;  // the fewest subscribers a bad feedback reached
  std::map<std::string, DesignAck> acks_;   // "axis block" -> the last answer
  std::map<std::string, std::map<std::string, std::string>> diagnostics_;  // status -> key -> value
};

// The counter `key` of the diagnostics status whose name ends with `task` (e.g. "zpetc x"); empty
// when there is none (no comparison with a number then holds, but != and <).
std::optional<long> counter(Observer& o, const std::string& task, const std::string& key) {
  for (const auto& [name, values] : o.diagnostics_)
    if (name.size() >= task.size() &&
        name.compare(name.size() - task.size(), task.size(), task) == 0 && values.count(key))
      return std::stol(values.at(key));
  return std::nullopt;
}

std::string shown(const std::optional<long>& count) {
  return count ? std::to_string(*count) : "none";
}

// Zero applied commands after the fault cycle (the cycle the fault was detected in, or the last one
// processed when it came from outside), and the axes come to rest.
void expectSafe(Observer& o, std::uint64_t within) {
  o.spinUntil([&] { return !o.first_fault_.state.empty(); }, 20.0);
  ASSERT_FALSE(o.first_fault_.state.empty()) << "no fault was reported";
  const std::uint64_t f = o.first_fault_.fault_cycle;
  EXPECT_GE(f, kFaultAt - 1);
  EXPECT_LE(f, kFaultAt + within) << "the fault came late";
  ASSERT_TRUE(o.reachCycle(f + 400));
  for (std::size_t i = 0; i < 2; ++i) {
    for (std::uint64_t k = f + 1; k < f + 400; ++k) {
      ASSERT_TRUE(o.applied_[i].count(k)) << "applied command of cycle " << k << " missing";
      ASSERT_EQ(o.applied_[i].at(k), 0.0)
          << "axis " << i << " cycle " << k << ": a command while halted";
    }
    ASSERT_TRUE(o.velocities_[i].count(f + 399))
        << "axis " << i << ": no feedback of cycle " << f + 399;
    EXPECT_LT(std::abs(o.velocities_[i].at(f + 399)), 1e-9)
        << "axis " << i << " has not come to rest";
  }
}

TEST(BridgeFaults, FaultHaltsTheAxesAndRecoversOnlyWithoutTheCause) {
  ros::NodeHandle pnh("~");
  std::string scenario;
  ASSERT_TRUE(pnh.getParam("scenario", scenario));
  Observer o(scenario);
  ASSERT_TRUE(o.applied_linked_) << "no publisher of /cell/x/applied_command and "
                                    "/cell/y/applied_command within 30 s: the bridge is not up";
  if (scenario == "realtime") {
    // 10 s at 1 kHz: sane statistics only (the figures belong to the benchmark).
    ASSERT_TRUE(o.spinUntil([&] { return o.status_.cycle >= 10000; }, 30.0))
        << "realtime mode did not run";
    EXPECT_EQ(o.status_.mode, "realtime");
    EXPECT_GT(o.status_.period_mean, 0.95e-3);
    // A cycle that falls behind restarts the schedule rather than bursting, so on a busy machine
    // the mean period exceeds 1 ms by the lateness; sanity only (figures: make bench).
    EXPECT_LT(o.status_.period_mean, 1.15e-3);
    EXPECT_GE(o.status_.jitter_p999, o.status_.jitter_p99);
    EXPECT_GE(o.status_.jitter_max + 1e-6, o.status_.jitter_p999);
    EXPECT_LT(o.status_.jitter_p99, 5e-3);
    // The bridge's diagnostics carry the cycle thread's figures of its last status (taken there,
    // formatted on the timer's thread without the cycle's lock).
    const auto text = [&](const std::string& key) {
      for (const auto& [name, values] : o.diagnostics_)
        if (name.size() >= 12 && name.compare(name.size() - 12, 12, "drive bridge") == 0 &&
            values.count(key))
          return values.at(key);
      return std::string();
    };
    // A figure that is missing fails the check that reads it (NaN fails every comparison).
    const auto figure = [&](const std::string& key) {
      const std::string t = text(key);
      EXPECT_FALSE(t.empty()) << "the drive bridge's diagnostics have no '" << key << "'";
      return t.empty() ? std::numeric_limits<double>::quiet_NaN() : std::stod(t);
    };
    ASSERT_TRUE(o.spinUntil(
        [&] { return !text("cycle").empty() && std::stod(text("cycle")) >= 10000; }, 5.0))
        << "no drive bridge diagnostics of cycle 10000 or later";
    EXPECT_GT(figure("latency p50 [us]"), 0.0);
    EXPECT_GE(figure("latency p99.9 [us]"), figure("latency p50 [us]"));
    // Each axis's share: counted in the same cycles as the whole window, and each at most the
    // latest of the axes' commands, so none above the window's p50; in the diagnostics by name.
    ASSERT_EQ(o.status_.axis_latency_p50.size(), 2u);
    for (const double a : o.status_.axis_latency_p50) {
      EXPECT_GT(a, 0.0);
      EXPECT_LE(a, o.status_.latency_p50 + 1e-12);
    }
    const std::string by_axis = text("latency p50 by axis [us]");
    EXPECT_EQ(by_axis.rfind("x ", 0), 0u) << by_axis;
    EXPECT_NE(by_axis.find(", y "), std::string::npos) << by_axis;
    EXPECT_GE(figure("jitter p99.9 [us]"), figure("jitter p99 [us]"));
    EXPECT_GT(figure("period mean [us]"), 950.0);
    // Each block's late cycles (a paced input waiting longer than ~late_after for the others): in
    // 10 s of inline dispatch hardly any. Every PMFBC cycle was counted late while a reference
    // sent ahead (here one cycle) started the clock about a period before the feedback came.
    for (const char* axis : {"x", "y"}) {
      for (const std::string& block : o.blocks_) {
        const std::string task = block + " " + axis;
        ASSERT_TRUE(o.spinUntil([&] { return counter(o, task, "cycles done") >= 5000; }, 5.0))
            << "no diagnostics of " << task << " with 5000 cycles done";
        const std::optional<long> late = counter(o, task, "late");
        ASSERT_TRUE(late.has_value()) << task << ": no 'late' in its diagnostics";
        EXPECT_LE(*late, *counter(o, task, "cycles done") / 100) << task;
      }
    }
    // Granted where SCHED_FIFO is (root, as in make test): the bridge's default request of 0 us.
    int granted = 0;
    for (const auto& [name, values] : o.diagnostics_) {
      if (values.count("SCHED_FIFO") && values.at("SCHED_FIFO") == "True") {
        ++granted;
        EXPECT_EQ(values.at("CPU wake-up latency").rfind("at most 0 us", 0), 0u)
            << values.at("CPU wake-up latency");
      }
    }
    if (geteuid() == 0) {
      EXPECT_EQ(granted, 1) << "running as root, the bridge had no SCHED_FIFO";
    }
    RecordProperty("state", o.status_.state);
    RecordProperty("overruns", static_cast<int>(o.status_.overruns));
    std::printf(
        "realtime: state %s, overruns %lu, period mean %.1f us, jitter p99 %.0f us p99.9 %.0f us "
        "max %.0f us\n",
        o.status_.state.c_str(), static_cast<unsigned long>(o.status_.overruns),
        o.status_.period_mean * 1e6, o.status_.jitter_p99 * 1e6, o.status_.jitter_p999 * 1e6,
        o.status_.jitter_max * 1e6);
    return;
  }
  ASSERT_TRUE(o.reachCycle(kFaultAt - 10)) << "the cell did not run";
  // The status topic connects on its own: its latched message may come after the first cycles,
  // even after the fault provoked at cycle 500; it must not be an earlier fault.
  ASSERT_TRUE(o.spinUntil([&] { return !o.status_.state.empty(); }, 10.0)) << "no bridge status";
  if (o.status_.state != "running") {
    EXPECT_GE(o.status_.fault_cycle, kFaultAt - 1)
        << "faulted before the fault was provoked: " << o.status_.reason;
  }
  bool ok = false;

  if (scenario == "none") {
    ASSERT_TRUE(o.reachCycle(2999));
    EXPECT_EQ(o.status_.state, "running") << o.status_.reason;
    EXPECT_TRUE(o.first_fault_.state.empty()) << o.first_fault_.reason;
    double travelled = 0.0;
    for (const auto& [k, v] : o.velocities_[0]) travelled += std::abs(v) * 1e-3;
    EXPECT_GT(travelled, 1e-3) << "the axes followed the circle";
    return;
  } else if (scenario == "bad_inputs") {
    ASSERT_TRUE(o.reachCycle(2999));
    EXPECT_EQ(o.status_.state, "running") << o.status_.reason;
    EXPECT_TRUE(o.first_fault_.state.empty())
        << "a bad input faulted the bridge: " << o.first_fault_.reason;
    for (std::size_t i = 0; i < 2; ++i)
      for (const auto& [k, v] : o.applied_[i]) ASSERT_TRUE(std::isfinite(v)) << "cycle " << k;
    EXPECT_GE(o.injected_to_, 2u) << "the bad feedback reached the manager and this node";
    ASSERT_TRUE(o.design_sent_) << "no design to copy";
    // Every bad message counted where it was refused (the diagnostics come once a second).
    const auto counted = [&] {
      bool designs_refused = true;
      for (const std::string& block : o.blocks_)
        for (const char* axis : {" x", " y"})
          designs_refused = designs_refused && counter(o, block + axis, "rejected designs") >= 1;
      if (o.blocks_ == std::vector<std::string>{"chain"})  // every bad input reaches the chain
        return designs_refused && counter(o, "chain x", "invalid") >= 4 &&
               counter(o, "chain x", "stale") >= 2;
      return designs_refused && counter(o, "zpetc x", "invalid") >= 1 &&
             counter(o, "zpetc x", "stale") >= 2 && counter(o, "pmfbc x", "invalid") >= 3 &&
             counter(o, "pmfbc x", "stale") >= 1 &&
             counter(o, "ddob x", "invalid") == 0;  // the feedback reaches it through the PMFBC
    };
    const bool all_counted = o.spinUntil(counted, 10.0);
    std::string counts;  // as they were at the end of the wait
    for (const std::string& block : o.blocks_)
      counts += block + " x invalid " + shown(counter(o, block + " x", "invalid")) + " stale " +
                shown(counter(o, block + " x", "stale")) + "; ";
    EXPECT_TRUE(all_counted) << counts;
    // The design for x alone, from this node: refused by every block (not the cell designer's),
    // so the one in force stays everywhere.
    for (const char* axis : {"x", "y"})
      for (const std::string& block : o.blocks_) {
        const std::string b = std::string(axis) + " " + block;
        EXPECT_EQ(counter(o, block + " " + axis, "rejected designs"), 1) << b;
        ASSERT_TRUE(o.acks_.count(b)) << "no answer from " << b;
        EXPECT_FALSE(o.acks_[b].accepted) << b;
        EXPECT_NE(o.acks_[b].reason.find("it is not the cell designer's (/cell/designer) but " +
                                         ros::this_node::getName() + "'s"),
                  std::string::npos)
            << b << ": " << o.acks_[b].reason;
      }
    return;
  } else if (scenario == "estop") {
    expectSafe(o, 20);
    EXPECT_NE(o.first_fault_.reason.find("e-stop"), std::string::npos) << o.first_fault_.reason;
    EXPECT_NE(o.trigger("/cell/recover", &ok).find("e-stop is pressed"), std::string::npos);
    EXPECT_FALSE(ok) << "recover refused while the e-stop is pressed";
    std_msgs::Bool b;
    b.data = false;
    o.estop_pub_.publish(b);
    o.spinUntil([&] { return false; }, 0.3);
    o.trigger("/cell/recover", &ok);
    EXPECT_TRUE(ok);
  } else if (scenario == "halt") {
    expectSafe(o, 20);
    EXPECT_TRUE(o.halt_ok_) << o.halt_answer_;
    EXPECT_EQ(o.first_fault_.state, "halted");
    o.trigger("/cell/recover", &ok);
    EXPECT_TRUE(ok);
  } else if (scenario == "nan") {
    expectSafe(o, 1);
    EXPECT_NE(o.first_fault_.reason.find("axis x: non-finite command at cycle 500"),
              std::string::npos)
        << o.first_fault_.reason;
    o.trigger("/cell/recover", &ok);
    EXPECT_TRUE(ok) << "the cause (one NaN) is gone";
  } else if (scenario == "missing") {
    expectSafe(o, 50);
    EXPECT_TRUE(o.unload_ok_);
    EXPECT_NE(o.first_fault_.reason.find("no command from axis y"), std::string::npos)
        << o.first_fault_.reason;
    EXPECT_NE(o.trigger("/cell/recover", &ok).find("no command from axis y"), std::string::npos);
    EXPECT_FALSE(ok) << "recover refused while the y commands are missing";
    return;
  } else if (scenario == "frozen_encoder") {
    // Detected once the reference has moved the limit away from the frozen reading, which takes as
    // long as this slow circle needs (the limit grows with the command the controllers build up).
    // The command then grows until it keeps the limits busy, or the following error shows.
    expectSafe(o, 1000);
    EXPECT_TRUE(o.first_fault_.reason.find("axis x: following error") != std::string::npos ||
                o.first_fault_.reason.find("axis x: the command was limited") != std::string::npos)
        << o.first_fault_.reason;
    return;
  } else if (scenario == "oscillating") {
    // x's commands saturated from cycle 500 on: faulted once 101 of the last 1000 were limited.
    expectSafe(o, 110);
    EXPECT_NE(o.first_fault_.reason.find("axis x: the command was limited (velocity or "
                                         "acceleration) in 101 of the last 1000 cycles"),
              std::string::npos)
        << o.first_fault_.reason;
    return;
  } else if (scenario == "thread_fails") {
    // An exception on the cycle thread: faulted with the reason, the drives stopped, no more
    // cycles; the process lives (the services answer) and recover is refused.
    ASSERT_TRUE(o.spinUntil([&] { return !o.first_fault_.state.empty(); }, 20.0))
        << "no fault was reported";
    EXPECT_EQ(o.first_fault_.state, "faulted");
    EXPECT_NE(o.first_fault_.reason.find("cycle thread failed: injected at cycle 500"),
              std::string::npos)
        << o.first_fault_.reason;
    const std::uint64_t last = o.status_.cycle;
    o.spinUntil([&] { return false; }, 1.0);
    EXPECT_EQ(o.status_.cycle, last) << "cycles after the cycle thread failed";
    EXPECT_NE(o.trigger("/cell/recover", &ok).find("cycle thread has stopped"), std::string::npos);
    EXPECT_FALSE(ok);
    return;
  } else if (scenario == "drive_fault") {
    expectSafe(o, 2);
    EXPECT_NE(o.first_fault_.reason.find("axis y: drive fault"), std::string::npos)
        << o.first_fault_.reason;
    EXPECT_NE(o.trigger("/cell/recover", &ok).find("drive fault on axis y"), std::string::npos);
    EXPECT_FALSE(ok);
    return;
  } else {
    FAIL() << "unknown scenario " << scenario;
  }
  // Recovered: running again and the axes follow the reference again.
  const std::uint64_t back = o.last_cycle_;
  ASSERT_TRUE(o.reachCycle(back + 300));
  EXPECT_EQ(o.status_.state, "running") << o.status_.reason;
  bool moving = false;
  for (std::uint64_t k = back + 100; k < back + 300; ++k) moving |= o.applied_[0].at(k) != 0.0;
  EXPECT_TRUE(moving) << "commands reach the drives again after recover";
}

}  // namespace
}  // namespace pmfbc_motion

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_bridge_faults");
  return RUN_ALL_TESTS();
}
