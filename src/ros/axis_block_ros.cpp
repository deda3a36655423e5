#include "axis_block_ros.hpp"

#include <ros/names.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "cell_names.hpp"
#include "design_conversion.hpp"
#include "pmfbc_motion/config/machine_config.hpp"
#include "pmfbc_motion/design/design_error.hpp"
#include "pmfbc_motion/drive/monotonic_clock.hpp"
#include "typed_param.hpp"

namespace pmfbc_motion {
namespace {

std::string join(const std::vector<std::string>& names) {
  std::string out;
  for (const std::string& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

}  // namespace

BlockDispatch::BlockDispatch(const ros::NodeHandle& pnh)
    : queue_(pnh.getCallbackQueue() != nullptr ? pnh.getCallbackQueue()
                                               : ros::getGlobalCallbackQueue()) {
  std::string dispatch;
  typedParam(pnh, "dispatch", dispatch, "inline");  // as the launch files
  if (dispatch != "manager" && dispatch != "inline")
    throw std::invalid_argument(pnh.resolveName("dispatch") + ": must be manager or inline, got '" +
                                dispatch + "'");
  inline_ = dispatch == "inline";
}

ros::NodeHandle BlockDispatch::dispatched(ros::NodeHandle nh) {
  if (inline_) nh.setCallbackQueue(&queue_);
  return nh;
}

void BlockDispatch::post(std::function<void()> work) {
  if (inline_)
    queue_.post(std::move(work), kPosted);
  else
    work();  // the manager's queue runs the block's callbacks one at a time already
}

void BlockDispatch::stopPosted() {
  queue_.removeByID(kPosted);
}

AxisBlockRos::AxisBlockRos(ros::NodeHandle nh, ros::NodeHandle pnh, const std::string& block)
    : BlockDispatch(pnh),
      nh_(dispatched(nh)),
      pnh_(dispatched(pnh)),
      block_(block),
      timer_nh_(nh),
      updater_(nh, pnh) {
  if (!pnh_.getParam("axis", axis_) || axis_.empty())
    throw std::invalid_argument(pnh_.resolveName("axis") + ": required (the axis name, e.g. x)");
  typedParam(pnh_, "state_rate", state_rate_, 50.0);
  if (!(state_rate_ >= 0.0) || !std::isfinite(state_rate_))
    throw std::invalid_argument(pnh_.resolveName("state_rate") + ": must be >= 0 [Hz]");
  typedParam(pnh_, "late_after", late_after_, 5e-4);
  if (!(late_after_ > 0.0) || !std::isfinite(late_after_))
    throw std::invalid_argument(pnh_.resolveName("late_after") + ": must be > 0 [s]");
  // The machine's models, on which every design this block is sent is checked before it runs.
  std::string config;
  typedParam(pnh_, "config", config, "");
  if (config.empty())
    throw std::invalid_argument(pnh_.resolveName("config") +
                                ": required (the machine config, whose models every design is "
                                "checked on)");
  const MachineConfig cfg = loadMachineConfig(config);
  const auto axis = std::find(cfg.machine.axis_names.begin(), cfg.machine.axis_names.end(), axis_);
  if (axis == cfg.machine.axis_names.end())
    throw std::invalid_argument(pnh_.resolveName("axis") + ": '" + axis_ + "' is not an axis of " +
                                config);
  plant_ = loopPlant(cfg.machine, static_cast<std::size_t>(axis - cfg.machine.axis_names.begin()));
  design_limits_ = cfg.design_limits;
  typedParam(pnh_, "designer", designer_, ros::names::append(cellOfAxis(nh_), "designer"));
  designer_ = ros::names::resolve(designer_);
  updater_.setHardwareID(hardwareId(cellOfAxis(nh_)) + "/" + axis_);
  updater_.add(block_ + " " + axis_, this, &AxisBlockRos::diagnose);
}

void AxisBlockRos::start() {
  std::string topic;
  typedParam(pnh_, "design_topic", topic, ros::names::append(cellOfAxis(nh_), "design"));
  // Latched, one topic per block (all blocks of a manager share a process, and a latched topic
  // keeps one message per process): a late listener sees every block's last answer. Advertised
  // before the design subscription, whose callback answers on it.
  ack_pub_ = nh_.advertise<DesignAck>(block_ + "/design_ack", 20, true);
  acknowledge(0, false, "no design yet");  // latched: the designer learns the block is there
  // With the message's event: its publisher's name, from the connection header.
  ros::SubscribeOptions design;
  design.initByFullCallbackType<const ros::MessageEvent<const CellDesignCoefficients>&>(
      topic, 2, [this](const ros::MessageEvent<const CellDesignCoefficients>& event) {
        onDesign(event.getConstMessage(), event.getPublisherName());
      });
  design_sub_ = nh_.subscribe(design);
  diag_timer_ =
      timer_nh_.createWallTimer(ros::WallDuration(1.0), [this](const ros::WallTimerEvent&) {
        // The counters as of now, or, if the queue is busy on another thread, as that thread
        // copies them after its callback (the report then shows the last copy, <= 1 s old).
        post([this] { takeCounters(); });
        updater_.force_update();
      });
}

AxisBlockRos::~AxisBlockRos() {
  stopDiagnostics();
}

void AxisBlockRos::stopDiagnostics() {
  diag_timer_.stop();
  stopPosted();
}

void AxisBlockRos::onDesign(const CellDesignCoefficients::ConstPtr& msg,
                            const std::string& publisher) {
  const AxisCoefficients* mine = findAxis(*msg, axis_);
  std::vector<std::string> names;  // the design's axes, sorted
  for (const AxisCoefficients& a : msg->axes) names.push_back(a.axis);
  std::sort(names.begin(), names.end());
  try {
    // Anyone on the cell's network can publish a design; only the cell designer's are taken (a
    // name, not a proof: ROS 1 has no authentication), and those only when they pass its checks.
    if (publisher != designer_)
      throw DesignError("it is not the cell designer's (" + designer_ + ") but " + publisher +
                        "'s");
    if (mine == nullptr) throw DesignError("it has no axis '" + axis_ + "'");
    // Every block of the cell runs a design of the same axes, or they would not be matched.
    if (!design_axes_.empty() && names != design_axes_)
      throw DesignError("its axes (" + join(names) + ") are not those of the design in force (" +
                        join(design_axes_) + ")");
    if (msg->design_id <= design_id_ && design_id_ != 0)
      throw DesignError("its id is not newer than the design in force (" +
                        std::to_string(design_id_) + ")");
    const AxisRuntimeDesign design = fromMessage(*mine, msg->sample_time);
    const std::string unfit = checkAxisDesign(design, plant_, msg->max_preview, design_limits_);
    if (!unfit.empty()) throw DesignError("axis " + axis_ + ": " + unfit);
    prepare(design, msg->max_preview);
  } catch (const std::exception& e) {
    ++counts_.rejected_designs;
    ROS_ERROR("%s %s: rejected design %u (%s): %s; design %u stays in force", block_.c_str(),
              axis_.c_str(), msg->design_id, msg->case_name.c_str(), e.what(), design_id_);
    acknowledge(msg->design_id, false, e.what());
    return;
  }
  design_axes_ = std::move(names);
  pending_ = true;
  pending_id_ = msg->design_id;
  switch_cycle_ = msg->switch_cycle;
  pending_sample_time_ = msg->sample_time;
  pending_blend_ = msg->blend_cycles;
  if (design_id_ == 0) beginCycle(switch_cycle_);  // nothing runs yet: in force at once
  ROS_INFO("%s %s: design %u (%s) accepted, switching at cycle %lu", block_.c_str(), axis_.c_str(),
           msg->design_id, msg->case_name.c_str(), static_cast<unsigned long>(switch_cycle_));
  acknowledge(msg->design_id, true, "");
}

void AxisBlockRos::acknowledge(std::uint32_t design_id, bool accepted, const std::string& reason) {
  auto ack = boost::make_shared<DesignAck>();
  ack->design_id = design_id;
  ack->axis = axis_;
  ack->block = block_;
  ack->accepted = accepted;
  ack->reason = reason;
  ack_pub_.publish(ack);
}

bool AxisBlockRos::beginCycle(std::uint64_t cycle) {
  if (pending_ && (design_id_ == 0 || cycle >= switch_cycle_)) {
    if (design_id_ != 0 && cycle > switch_cycle_) ++counts_.late_switches;
    adopt(pending_blend_);
    design_id_ = pending_id_;
    sample_time_ = pending_sample_time_;
    decimation_ = state_rate_ > 0.0
                      ? std::max<std::uint64_t>(1, std::llround(1.0 / (state_rate_ * sample_time_)))
                      : 1;
    pending_ = false;
  }
  if (design_id_ == 0) {
    ++counts_.no_design;
    ROS_WARN_THROTTLE(1.0, "%s %s: cycle %lu arrived before any design", block_.c_str(),
                      axis_.c_str(), static_cast<unsigned long>(cycle));
    return false;
  }
  return true;
}

void AxisBlockRos::inputWaiting(std::uint64_t cycle) {
  if (cycle != waiting_cycle_) {
    waiting_cycle_ = cycle;
    waiting_since_ = monotonicNow();
  }
}

void AxisBlockRos::cycleDone(std::uint64_t cycle) {
  ++counts_.done;
  if (cycle == waiting_cycle_ && monotonicNow() - waiting_since_ > late_after_) ++counts_.late;
}

void AxisBlockRos::restartNumbering(std::uint64_t last_cycle) {
  ++counts_.restarts;
  restart_pending_ = true;
  if (pending_) switch_cycle_ = 0;  // its switch cycle was of the old numbering
  ROS_WARN(
      "%s %s: the cycle master restarted (cycle 0 after %lu): new cycle numbering, state "
      "reset to rest",
      block_.c_str(), axis_.c_str(), static_cast<unsigned long>(last_cycle));
}

void AxisBlockRos::resyncNumbering(std::uint64_t cycle) {
  ++counts_.restarts;
  restart_pending_ = true;
  if (pending_) switch_cycle_ = 0;
  ROS_WARN(
      "%s %s: a new cycle numbering from cycle %lu (%lu consecutive cycles far from the one "
      "computed last): state reset to rest",
      block_.c_str(), axis_.c_str(), static_cast<unsigned long>(cycle),
      static_cast<unsigned long>(FarCycles::kResyncAfter));
}

void AxisBlockRos::refuseFar(const char* topic, std::uint64_t cycle, std::uint64_t computed) {
  ROS_ERROR_THROTTLE(
      1.0, "%s %s: refused %s for cycle %lu: more than %lu cycles from cycle %lu", block_.c_str(),
      axis_.c_str(), nh_.resolveName(topic).c_str(), static_cast<unsigned long>(cycle),
      static_cast<unsigned long>(FarCycles::kMaxDistance), static_cast<unsigned long>(computed));
}

void AxisBlockRos::rejectInput(const char* topic, std::uint64_t cycle, const char* why) {
  ++counts_.invalid;
  ROS_ERROR_THROTTLE(1.0, "%s %s: rejected %s for cycle %lu: %s", block_.c_str(), axis_.c_str(),
                     nh_.resolveName(topic).c_str(), static_cast<unsigned long>(cycle), why);
}

bool AxisBlockRos::acceptPosition(const char* topic, std::uint64_t cycle, double x) {
  if (std::abs(x) <= kMaxPosition) return true;
  rejectInput(topic, cycle, "position is not finite or beyond 1000 m");
  return false;
}

bool AxisBlockRos::acceptVelocity(const char* topic, std::uint64_t cycle, double v) {
  if (std::abs(v) <= kMaxVelocity) return true;
  rejectInput(topic, cycle, "velocity is not finite or beyond 1000 m/s");
  return false;
}

bool AxisBlockRos::acceptFeedbackVelocities(const char* topic, std::uint64_t cycle, double v,
                                            double applied_command) {
  if (std::abs(v) <= kMaxVelocity && std::abs(applied_command) <= kMaxVelocity) return true;
  rejectInput(topic, cycle, "velocity or applied_command is not finite or beyond 1000 m/s");
  return false;
}

void AxisBlockRos::takeCounters() {
  const Report r{design_id_, joinCounters(), counts_, dispatchedInline() ? handedOver() : 0};
  std::lock_guard<std::mutex> lock(report_mutex_);
  report_ = r;
}

void AxisBlockRos::diagnose(diagnostic_updater::DiagnosticStatusWrapper& stat) {
  Report r;
  {
    std::lock_guard<std::mutex> lock(report_mutex_);
    r = report_;
  }
  const Counts& c = r.counts;
  if (r.design_id == 0) {
    stat.summary(diagnostic_msgs::DiagnosticStatus::WARN, "no design yet");
  } else if (c.invalid > 0 || c.rejected_designs > 0 || r.join.far > 0) {
    stat.summary(diagnostic_msgs::DiagnosticStatus::WARN, "inputs or designs rejected");
  } else {
    stat.summary(diagnostic_msgs::DiagnosticStatus::OK, "running");
  }
  stat.add("design id", r.design_id);
  stat.add("cycles done", c.done);
  stat.add("dropped", r.join.dropped() + c.invalid + c.no_design);
  stat.add("stale", r.join.stale);
  stat.add("duplicate", r.join.duplicate);
  stat.add("out of order", r.join.out_of_order);
  stat.add("missed", r.join.missed);
  stat.add("far from the cycle", r.join.far);
  stat.add("invalid", c.invalid);
  stat.add("before any design", c.no_design);
  stat.add("late", c.late);
  stat.add("late design switches", c.late_switches);
  stat.add("rejected designs", c.rejected_designs);
  stat.add("cycle master restarts", c.restarts);
  if (dispatchedInline()) stat.add("inputs run by another thread", r.handed_over);
}

}  // namespace pmfbc_motion
