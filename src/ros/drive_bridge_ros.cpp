#include "drive_bridge_ros.hpp"

#include <geometry_msgs/TransformStamped.h>
#include <pmfbc_motion/AxisFeedback.h>
#include <pmfbc_motion/BridgeStatus.h>
#include <pthread.h>
#include <ros/master.h>
#include <ros/names.h>
#include <ros/network.h>
#include <sched.h>
#include <sensor_msgs/JointState.h>
#include <sys/mman.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <stdexcept>

#include "cell_names.hpp"
#include "deferred_wakes.hpp"
#include "network_exposure.hpp"
#include "pmfbc_motion/config/simulation_config.hpp"
#include "pmfbc_motion/drive/monotonic_clock.hpp"
#include "pmfbc_motion/drive/simulated_drive.hpp"
#include "stop_signals.hpp"
#include "typed_param.hpp"

namespace pmfbc_motion {
namespace {

std::uint64_t every(double rate_hz, double ts, const std::string& name) {
  if (!(rate_hz > 0.0) || !std::isfinite(rate_hz))
    throw std::invalid_argument(name + ": must be > 0 [Hz]");
  return std::max<std::uint64_t>(1, std::llround(1.0 / (rate_hz * ts)));
}

}  // namespace

DriveBridgeRos::DriveBridgeRos(ros::NodeHandle nh, ros::NodeHandle pnh)
    : nh_(nh), pnh_(pnh), updater_(nh, pnh) {
  std::string path;
  if (!pnh_.getParam("config", path))
    throw std::invalid_argument(pnh_.resolveName("config") +
                                ": required (the machine config file)");
  CellSimulationConfig cfg = loadSimulationConfig(path);
  axes_ = cfg.axis_names;
  ts_ = cfg.sample_time;
  for (std::size_t i = 0; i < axes_.size(); ++i) {
    int at = -1;
    if (pnh_.getParam("inject/" + axes_[i] + "/drive_fault_at", at))
      cfg.axes[i].drive_fault_at = at;
    if (pnh_.getParam("inject/" + axes_[i] + "/freeze_encoder_at", at))
      cfg.axes[i].freeze_encoder_at = at;
  }
  int throw_at = -1;
  typedParam(pnh_, "inject/cycle_thread_throws_at", throw_at, -1);
  if (throw_at >= 0) throw_at_ = static_cast<std::uint64_t>(throw_at);
  std::string backend;
  typedParam(pnh_, "backend", backend, "simulated");
  if (backend != "simulated" && backend != "hal")
    throw std::invalid_argument(pnh_.resolveName("backend") + ": unknown backend '" + backend +
                                "' (available: simulated, hal)");
  typedParam(pnh_, "startup_timeout", startup_timeout_, 10.0);
  if (backend == "hal") {
    int key = PMFBC_HAL_KEY;
    typedParam(pnh_, "hal_key", key, PMFBC_HAL_KEY);
    auto hal = std::make_unique<HalDrive>(axes_, key, startup_timeout_);
    hal_ = hal.get();
    drive_ = std::move(hal);
  } else {
    drive_ = std::make_unique<SimulatedDrive>(axes_, cfg.axes);
  }
  safety_ = std::make_unique<SafetySupervisor>(axes_, cfg.limits, ts_);
  excitation_ = std::make_unique<ExcitationPlayer>(ts_);

  std::string mode;
  typedParam(pnh_, "mode", mode, "lockstep");
  if (mode != "lockstep" && mode != "realtime")
    throw std::invalid_argument(pnh_.resolveName("mode") + ": '" + mode +
                                "' is neither lockstep nor realtime");
  if (hal_ != nullptr) mode = "hal";  // HAL's servo thread is the clock
  mode_ = mode;
  lockstep_ = mode == "lockstep";
  typedParam(pnh_, "command_timeout", command_timeout_, 2.0);
  if (!(startup_timeout_ > 0.0))
    throw std::invalid_argument(pnh_.resolveName("startup_timeout") + ": must be > 0 [s]");
  typedParam(pnh_, "period", period_, ts_);
  if (hal_ != nullptr) {
    // The component measures the servo thread's period on its first calls.
    for (int i = 0; i < 200 && !(hal_->period() > 0.0); ++i)
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    if (hal_->period() > 0.0) period_ = hal_->period();
  }
  typedParam(pnh_, "deadline", deadline_, hal_ != nullptr ? 0.8 * period_ : period_);
  typedParam(pnh_, "overrun_hold", overrun_hold_, 3);
  int grace = 500;
  typedParam(pnh_, "startup_grace", grace, 500);
  if (grace < 0)
    throw std::invalid_argument(pnh_.resolveName("startup_grace") + ": must be >= 0 [cycles]");
  startup_grace_ = static_cast<std::uint64_t>(grace);
  typedParam(pnh_, "priority", priority_, 80);
  typedParam(pnh_, "cpu_dma_latency", cpu_dma_latency_, 0);
  if (!CpuLatencyRequest::valid(cpu_dma_latency_))
    throw std::invalid_argument(pnh_.resolveName("cpu_dma_latency") +
                                ": must be -1 (no request) or in [0, 1000000] us, got " +
                                std::to_string(cpu_dma_latency_));
  int cycles = 0;
  typedParam(pnh_, "cycles", cycles, 0);
  if (!(command_timeout_ > 0.0))
    throw std::invalid_argument(pnh_.resolveName("command_timeout") + ": must be > 0 [s]");
  if (!(period_ > 0.0))
    throw std::invalid_argument(pnh_.resolveName("period") + ": must be > 0 [s]");
  if (!(deadline_ > 0.0) || deadline_ > period_)
    throw std::invalid_argument(pnh_.resolveName("deadline") + ": must be in (0, period]");
  if (overrun_hold_ < 0)
    throw std::invalid_argument(pnh_.resolveName("overrun_hold") + ": must be >= 0");
  if (cycles < 0) throw std::invalid_argument(pnh_.resolveName("cycles") + ": must be >= 0");
  max_cycles_ = static_cast<std::uint64_t>(cycles);
  double rate = 50.0;
  typedParam(pnh_, "joint_state_rate", rate, 50.0);
  joint_state_every_ = every(rate, ts_, pnh_.resolveName("joint_state_rate"));
  typedParam(pnh_, "status_rate", rate, 10.0);
  status_every_ = every(rate, ts_, pnh_.resolveName("status_rate"));
  int min_subscribers = 1;
  typedParam(pnh_, "min_feedback_subscribers", min_subscribers, 1);
  if (min_subscribers < 1)
    throw std::invalid_argument(pnh_.resolveName("min_feedback_subscribers") + ": must be >= 1");
  min_feedback_subscribers_ = static_cast<std::uint32_t>(min_subscribers);
  if (!pnh_.getParam("blocks", blocks_)) blocks_ = {"zpetc", "pmfbc", "ddob"};
  if (blocks_.empty()) throw std::invalid_argument(pnh_.resolveName("blocks") + ": empty");
  std::vector<std::string> publishers;
  pnh_.getParam("command_publishers", publishers);
  for (const std::string& p : publishers) command_publishers_.insert(ros::names::resolve(p));
  typedParam(pnh_, "machine_frame", machine_frame_, "machine");
  typedParam(pnh_, "tool_frame", tool_frame_, "tool");
  std::string world_frame;
  typedParam(pnh_, "world_frame", world_frame, "world");
  geometry_msgs::TransformStamped world;
  world.header.stamp = ros::Time(0);
  world.header.frame_id = world_frame;
  world.child_frame_id = machine_frame_;
  world.transform.rotation.w = 1.0;
  static_tf_.sendTransform(world);
  std::string record;
  typedParam(pnh_, "record", record, "");
  if (!record.empty()) {
    record_ = std::fopen(record.c_str(), "wb");
    if (record_ == nullptr)
      throw std::invalid_argument(pnh_.resolveName("record") + ": cannot write '" + record +
                                  "': " + std::strerror(errno));
  }

  const std::size_t n = axes_.size();
  readings_.resize(n);
  commands_.assign(n, 0.0);
  pending_.assign(n, 0.0);
  have_.assign(n, false);
  arrival_.assign(n, 0.0);
  axis_latency_stats_.resize(n);
  reference_now_.assign(n, NAN);
  applied_position_.assign(n, 0.0);
  references_.resize(n);
  const ros::TransportHints hints = ros::TransportHints().tcpNoDelay();
  for (std::size_t i = 0; i < n; ++i) {
    feedback_pub_.emplace_back(nh_, axes_[i] + "/feedback", kTopicQueue);
    feedback_pool_.emplace_back();
    applied_pub_.push_back(nh_.advertise<AxisCommand>(axes_[i] + "/applied_command", kTopicQueue));
    // Directly from a controller in this manager (intra_topic.hpp), through ROS from elsewhere.
    command_subs_.push_back(std::make_unique<IntraSubscriber<AxisCommand>>());
    // Through ROS only from the axis's own controller (its last block, a process of its own in
    // standalone mode), this process (the controllers in this manager, in lockstep), or
    // ~command_publishers: anyone on the network could publish commands.
    command_subs_.back()->subscribe(
        nh_, axes_[i] + "/command", 100,
        [this, i](const AxisCommand::ConstPtr& m) { onCommand(i, m); }, IntraLinks::kDirectAndRos,
        hints, &command_queue_, &direct_commands_,
        [this, own = nh_.resolveName(axes_[i] + "/" + blocks_.back())](const std::string& p) {
          if (p == ros::this_node::getName() || p == own || command_publishers_.count(p) > 0)
            return true;
          // Logged by the diagnostics timer (a log line here would be written by the cycle thread).
          std::lock_guard<std::mutex> lock(mutex_);
          std::snprintf(refused_from_.data(), refused_from_.size(), "%s", p.c_str());
          return false;
        });
    // The references on the commands' queue too: served by the cycle thread, which takes them
    // while it takes the commands (on the manager's queue each would wake its dispatch thread
    // and a worker, two wake-ups per axis and cycle).
    ros::SubscribeOptions reference_options;
    reference_options.initByFullCallbackType<const AxisReference::ConstPtr&>(
        axes_[i] + "/reference", 100, [this, i](const AxisReference::ConstPtr& m) {
          std::lock_guard<std::mutex> lock(mutex_);
          references_[i][m->cycle % kReferenceSlots] = ReferenceSlot{m->cycle, m->position};
        });
    reference_options.transport_hints = hints;
    reference_options.callback_queue = &command_queue_;
    reference_subs_.push_back(nh_.subscribe(reference_options));
    for (const std::string& b : blocks_) {
      subs_.push_back(nh_.subscribe<DesignAck>(
          axes_[i] + "/" + b + "/design_ack", 10, [this](const DesignAck::ConstPtr& m) {
            std::lock_guard<std::mutex> lock(mutex_);
            if (m->accepted)
              acks_[m->design_id].insert(m->axis + "/" + m->block);
            else
              refusals_[m->design_id][m->axis + "/" + m->block] = m->reason;
            arrived_.notify_all();
          }));
    }
  }
  std::string design_topic;
  typedParam(pnh_, "design_topic", design_topic, nh_.resolveName("design"));
  subs_.push_back(nh_.subscribe<CellDesignCoefficients>(
      design_topic, 10, [this](const CellDesignCoefficients::ConstPtr& m) {
        std::lock_guard<std::mutex> lock(mutex_);
        design_switch_[m->design_id] = m->switch_cycle;
        arrived_.notify_all();  // a reserved switch cycle waits for it
      }));
  had_references_.assign(n, false);
  // A contour running: no excitation then (it would take the axis off the contour).
  subs_.push_back(nh_.subscribe<TrajectoryEvent>(
      "trajectory/events", 10, [this](const TrajectoryEvent::ConstPtr& m) {
        std::lock_guard<std::mutex> lock(mutex_);
        contour_running_ = m->event == TrajectoryEvent::STARTED
                               ? "contour " + std::to_string(m->contour_id) + ", " + m->name
                               : "";
      }));
  subs_.push_back(
      nh_.subscribe<std_msgs::Bool>("estop", 10, [this](const std_msgs::Bool::ConstPtr& m) {
        std::lock_guard<std::mutex> lock(mutex_);
        estop_ = m->data;
        if (estop_) safety_->fault("e-stop pressed");
      }));
  if (lockstep_) {
    clock_ = std::make_unique<ClockThread>(nh_);
    // Loaded again into a manager that ran a bridge before, this one's cycles start at 0 again,
    // but sim time must not go back (bonds, timers and tf break on a jump back): it goes on from
    // the last /clock this process saw.
    if (ros::Time::isSimTime()) clock_offset_ = ros::Time::now().toSec();
  }
  joint_pub_ = nh_.advertise<sensor_msgs::JointState>("joint_states", 10);
  status_pub_ = nh_.advertise<BridgeStatus>("bridge_status", 10, true);
  halt_srv_ = nh_.advertiseService("halt", &DriveBridgeRos::onHalt, this);
  recover_srv_ = nh_.advertiseService("recover", &DriveBridgeRos::onRecover, this);
  excite_srv_ = nh_.advertiseService("excite", &DriveBridgeRos::onExcite, this);
  reserve_srv_ = nh_.advertiseService("reserve_switch", &DriveBridgeRos::onReserveSwitch, this);
  updater_.setHardwareID(hardwareId(nh_.getNamespace()) + "/drives");
  updater_.add("drive bridge", this, &DriveBridgeRos::diagnose);
  diag_timer_ = nh_.createWallTimer(ros::WallDuration(1.0), [this](const ros::WallTimerEvent&) {
    watchSources();
    reportRefusedCommands();
    updater_.force_update();
  });
  ROS_INFO("drive bridge: %zu axes, %s mode, sample time %g s, config %s", n, mode.c_str(), ts_,
           path.c_str());
  network_exposure_ = networkExposure(ros::network::getHost(), ros::master::getURI());
  if (!network_exposure_.empty())
    ROS_WARN(
        "drive bridge: the cell's ROS graph is reachable from the network: %s. ROS 1 has no "
        "authentication: anyone who reaches it can move an axis (excite), recover or stop the "
        "cell. Bind to loopback (ROS_IP=127.0.0.1) behind a firewall: docs/network.md",
        network_exposure_.c_str());
  if (hal_ != nullptr)
    ROS_INFO("drive bridge: HAL servo period %g s, deadline %g s, component watchdog %u periods",
             period_, deadline_, hal_->watchdogPeriods());
  StopSignals::install();
  thread_ = std::thread([this] {
    StopSignals::enter();
    direct_commands_.setCycleThread();
    try {
      if (hal_ != nullptr)
        halLoop();
      else if (lockstep_)
        lockstepLoop();
      else
        realtimeLoop();
    } catch (const std::exception& e) {
      cycleThreadFailed(e.what());
    } catch (...) {
      cycleThreadFailed("an exception of unknown type");
    }
    stopDrives();
    StopSignals::leave();  // SIGINT or SIGTERM goes on to shut the process down
  });
}

DriveBridgeRos::~DriveBridgeRos() {
  stop_ = true;
  arrived_.notify_all();
  if (thread_.joinable()) thread_.join();
  stopDrives();  // the thread did, unless it never started
  if (record_ != nullptr) std::fclose(record_);
}

bool DriveBridgeRos::stopping() const {
  return stop_ || StopSignals::requested();
}

void DriveBridgeRos::stopDrives() noexcept {
  if (drives_stopped_) return;
  drives_stopped_ = true;
  drive_->stop();
  ROS_WARN("drive bridge: stopped after cycle %lu: zero velocity commands, drives disabled",
           static_cast<unsigned long>(cycle_));
}

void DriveBridgeRos::cycleThreadFailed(const char* what) noexcept {
  char buf[240];
  std::snprintf(buf, sizeof(buf), "the drive bridge's cycle thread failed: %s", what);
  {
    std::lock_guard<std::mutex> lock(mutex_);
    safety_->fault(buf);
    thread_failed_ = true;
  }
  stopDrives();
  ROS_FATAL(
      "drive bridge: %s at cycle %lu; zero velocity commands, drives disabled, no more "
      "cycles until the bridge is loaded again",
      buf, static_cast<unsigned long>(cycle_));
  try {
    publishStatus(cycle_);
  } catch (...) {  // the status is for the observers; the drives are stopped already
  }
}

void DriveBridgeRos::onCommand(std::size_t axis, const AxisCommand::ConstPtr& m) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (m->cycle != awaited_) {
    ++stale_commands_;
    return;
  }
  if (have_[axis]) {
    ++duplicate_commands_;
    return;
  }
  pending_[axis] = m->velocity;
  have_[axis] = true;
  arrival_[axis] = monotonicNow();
}

bool DriveBridgeRos::onReserveSwitch(ReserveSwitch::Request& req, ReserveSwitch::Response& res) {
  std::lock_guard<std::mutex> lock(mutex_);
  // Held from the next cycle on (the cycle thread may be about to start it: it then holds the one
  // after), `lead` cycles after that: the references run ahead of the feedback (the generator's
  // lead), so a block computes cycles before the bridge reaches them.
  res.switch_cycle = awaited_ + 1 + std::max<std::uint32_t>(req.lead, 1);
  if (lockstep_) reserved_.push_back(Reservation{awaited_ + 1, res.switch_cycle, monotonicNow()});
  return true;
}

bool DriveBridgeRos::waitForDesignAcks(std::uint64_t k) {
  std::unique_lock<std::mutex> lock(mutex_);
  // From a reservation's hold cycle on, nothing runs until the design of its switch cycle has
  // come and every block has answered it.
  const std::size_t expected = axes_.size() * blocks_.size();
  for (auto it = reserved_.begin(); it != reserved_.end();) {
    if (it->hold > k) {
      ++it;
      continue;
    }
    const std::uint64_t at = it->switch_cycle;
    const auto answered = [&] {
      for (const auto& [id, cycle] : design_switch_)
        if (cycle == at && acks_[id].size() + refusals_[id].size() >= expected) return true;
      return false;
    };
    const double until = it->reserved + kReservedWait;
    while (!stopping() && !answered() && monotonicNow() < until)
      arrived_.wait_for(lock, std::chrono::milliseconds(10));
    if (!answered() && !stopping())
      ROS_WARN(
          "drive bridge: the design to switch at cycle %lu was not answered by every block "
          "within %g s of its reservation",
          static_cast<unsigned long>(at), kReservedWait);
    it = reserved_.erase(it);
  }
  for (const auto& [id, at] : design_switch_) {
    if (at > k || designs_cleared_.count(id) != 0) continue;
    const auto answered = [&] { return acks_[id].size() + refusals_[id].size(); };
    const bool ok = arrived_.wait_for(lock, std::chrono::seconds(5),
                                      [&] { return stopping() || answered() >= expected; });
    designs_cleared_.insert(id);
    const std::size_t accepted = acks_[id].size();
    if (ok && accepted == 0) {
      // Refused by every block: the design in force stays in force everywhere, still matched.
      ROS_WARN(
          "drive bridge: design %u was refused by every block (%s: %s); the design in force "
          "stays",
          id, refusals_[id].begin()->first.c_str(), refusals_[id].begin()->second.c_str());
      continue;
    }
    if (!ok || accepted < expected) {
      // Some axes would switch and others not: no longer matched.
      char buf[240];
      if (!refusals_[id].empty())
        std::snprintf(buf, sizeof(buf), "design %u was accepted by %zu of %zu blocks (%s: %s)", id,
                      accepted, expected, refusals_[id].begin()->first.c_str(),
                      refusals_[id].begin()->second.c_str());
      else
        std::snprintf(buf, sizeof(buf),
                      "design %u was accepted by %zu of %zu blocks before its switch cycle", id,
                      accepted, expected);
      safety_->fault(buf);
      return false;
    }
  }
  return true;
}

void DriveBridgeRos::sampleAndPublish(std::uint64_t k) {
  if (k == 0) start_wall_ = monotonicNow();
  drive_->read(readings_);
  publishFeedback(k, true);
}

void DriveBridgeRos::takeReferences() {
  // The generator's references (and any stale command) that came since the commands were taken:
  // before the feedback, so that the time from feedback to commands is the controllers' alone.
  command_queue_.callAvailable(ros::WallDuration(0));
}

void DriveBridgeRos::publishFeedback(std::uint64_t k, bool record) {
  // The controllers compute their commands inline, in publish(); the observers with queues of
  // their own (the generator) are woken only once those commands are taken, below: each wake-up
  // costs this thread 13-16 us here (deferred_wakes.hpp).
  // In lockstep they are not woken but run here, after the commands (DeferWakes::kRun): the
  // generator's woken thread would otherwise run into the next cycle, contending for the PMFBC
  // blocks and roscpp's publication lock with this thread.
  DeferWakes defer(lockstep_ ? DeferWakes::kRun : DeferWakes::kRing);
  // Realtime and HAL: the controllers in this manager get each feedback directly, and their
  // commands come back the same way; every ROS publish (the feedback to the observers, the
  // controllers' outputs to theirs) waits until the commands are taken. Not in lockstep, where
  // roscpp alone is cheaper per cycle (intra_topic.hpp).
  std::optional<DeferObservers> observers;
  if (!lockstep_) observers.emplace();
  for (std::size_t i = 0; i < axes_.size(); ++i) {
    auto f = feedback_pool_[i].take();
    f->cycle = k;
    f->position = readings_[i].position;
    f->velocity = readings_[i].velocity;
    f->applied_command = commands_[i];  // still the commands applied in cycle k - 1
    feedback_pub_[i].publish(f);
    if (record && record_ != nullptr) {
      std::fwrite(&f->cycle, sizeof(f->cycle), 1, record_);
      std::fwrite(&f->position, sizeof(double), 1, record_);
      std::fwrite(&f->velocity, sizeof(double), 1, record_);
    }
  }
  // A test and debugging aid: readable up to this cycle while the bridge runs (hal.test reads it).
  if (record && record_ != nullptr) std::fflush(record_);
  // /clock after the feedback: it goes over TCP to every sim-time process, from a thread of its
  // own (ClockThread).
  if (clock_) clock_->set(ros::Time(clock_offset_ + static_cast<double>(k) * ts_));
  command_queue_.callAvailable(ros::WallDuration(0));  // what came in meanwhile (onCommand)
}

void DriveBridgeRos::apply(std::uint64_t k) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    for (std::size_t i = 0; i < axes_.size(); ++i) {
      const ReferenceSlot& r = references_[i][k % kReferenceSlots];
      reference_now_[i] = r.cycle == k ? r.position : NAN;
    }
    if (excitation_->active()) {
      if (!safety_->running()) {
        excitation_->cancel();  // halted or faulted meanwhile: it does not resume
      } else {
        const std::size_t a = excitation_->axis();
        switch (excitation_->step(k, readings_[a].position, commands_)) {
          case ExcitationPlayer::Step::kPlaying:  // open loop: no reference to follow
            std::fill(reference_now_.begin(), reference_now_.end(), NAN);
            break;
          case ExcitationPlayer::Step::kDone: {
            char buf[96];
            std::snprintf(buf, sizeof(buf), "excitation of axis %s done", axes_[a].c_str());
            safety_->halt(buf);
            break;
          }
          case ExcitationPlayer::Step::kFault:
            safety_->fault(excitation_->reason());
            break;
          case ExcitationPlayer::Step::kIdle:
            break;
        }
      }
    }
    last_applied_ = k;
    for (std::size_t i = 0; i < axes_.size(); ++i) applied_position_[i] = readings_[i].position;
    safety_->process(k, readings_, reference_now_, commands_);
  }
  drive_->enable(safety_->running());
  drive_->write(commands_);
}

void DriveBridgeRos::publishApplied(std::uint64_t k) {
  for (std::size_t i = 0; i < axes_.size(); ++i) {
    auto a = boost::make_shared<AxisCommand>();
    a->cycle = k;
    a->velocity = commands_[i];
    applied_pub_[i].publish(a);
  }
}

void DriveBridgeRos::afterCycle(std::uint64_t k) {
  cycle_ = k;
  if (throw_at_ && k == *throw_at_)
    throw std::runtime_error("injected at cycle " + std::to_string(k));
  if (k % joint_state_every_ == 0) {
    auto js = boost::make_shared<sensor_msgs::JointState>();
    js->header.stamp = lockstep_ ? ros::Time(static_cast<double>(k) * ts_) : ros::Time::now();
    js->name = axes_;
    for (const AxisReading& r : readings_) {
      js->position.push_back(r.position);
      js->velocity.push_back(r.velocity);
    }
    joint_pub_.publish(js);
    geometry_msgs::TransformStamped t;
    t.header.stamp = js->header.stamp;
    t.header.frame_id = machine_frame_;
    t.child_frame_id = tool_frame_;
    t.transform.rotation.w = 1.0;
    for (std::size_t i = 0; i < axes_.size(); ++i) {
      if (axes_[i] == "x") t.transform.translation.x = readings_[i].position;
      if (axes_[i] == "y") t.transform.translation.y = readings_[i].position;
      if (axes_[i] == "z") t.transform.translation.z = readings_[i].position;
    }
    tf_.sendTransform(t);
  }
  BridgeState state;
  {
    std::lock_guard<std::mutex> lock(mutex_);  // the services change the supervisor under it
    state = safety_->state();
  }
  if (state != last_state_ || k % status_every_ == 0) {
    if (state != last_state_) {
      if (state == BridgeState::kRunning) {
        ROS_INFO("drive bridge: running again at cycle %lu", static_cast<unsigned long>(k));
      } else {
        std::string reason;
        {
          std::lock_guard<std::mutex> lock(mutex_);
          reason = safety_->reason();
        }
        ROS_ERROR("drive bridge: %s at cycle %lu: %s; zero velocity commands, drives disabled",
                  toString(state), static_cast<unsigned long>(k), reason.c_str());
      }
    }
    last_state_ = state;
    publishStatus(k);
  }
}

void DriveBridgeRos::waitForControllers() {
  // Start when the controllers are there: every feedback topic subscribed, every command
  // published, and every block running a design (one that has none computes nothing).
  const auto missing = [this] {
    std::string m;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      const std::size_t blocks = axes_.size() * blocks_.size();
      bool designed = false;
      for (const auto& [id, accepted] : acks_) designed = designed || accepted.size() >= blocks;
      if (!designed) m += " (no design accepted by every block yet)";
    }
    for (std::size_t i = 0; i < axes_.size(); ++i) {
      if (feedback_pub_[i].getNumSubscribers() < min_feedback_subscribers_)
        m += " " + feedback_pub_[i].getTopic() + " (" +
             std::to_string(feedback_pub_[i].getNumSubscribers()) + " of " +
             std::to_string(min_feedback_subscribers_) + " subscribers)";
    }
    for (std::size_t i = 0; i < axes_.size(); ++i)
      if (command_subs_[i]->getNumPublishers() == 0)
        m += " " + nh_.resolveName(axes_[i] + "/command") + " (no publisher)";
    return m;
  };
  for (std::string m = missing(); !stopping() && ros::ok() && !m.empty(); m = missing()) {
    ROS_WARN_THROTTLE(5.0, "drive bridge: waiting for the controllers before cycle 0:%s",
                      m.c_str());
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
}

// Runs the command callbacks (command_queue_) until `done` or `timeout` [s] has passed,
// with `lock` (on mutex_) released meanwhile; in slices of 10 ms, so that stop_ is seen.
template <typename Done>
bool DriveBridgeRos::awaitCommands(std::unique_lock<std::mutex>& lock, double timeout, Done done) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout);
  for (;;) {
    if (done()) return true;
    const double left =
        std::chrono::duration<double>(end - std::chrono::steady_clock::now()).count();
    lock.unlock();
    command_queue_.callAvailable(ros::WallDuration(std::clamp(left, 0.0, 0.01)));
    lock.lock();
    if (left <= 0.0) return done();
  }
}

void DriveBridgeRos::lockstepLoop() {
  waitForControllers();
  for (std::uint64_t k = 0; !stopping() && ros::ok() && (max_cycles_ == 0 || k < max_cycles_);
       ++k) {
    waitForDesignAcks(k);
    {
      std::lock_guard<std::mutex> lock(mutex_);
      awaited_ = k;
      std::fill(have_.begin(), have_.end(), false);
    }
    takeReferences();
    const double published_at = monotonicNow();
    sampleAndPublish(k);
    // Halted or faulted with commands already missing (a controller gone), do not crawl at one
    // cycle per timeout: wait a period, and the full timeout again once commands come back.
    double timeout = command_timeout_;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (!safety_->running() && !last_missing_.empty()) timeout = period_;
    }
    bool complete = false;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      const auto all_in = [this] {
        return stopping() || std::all_of(have_.begin(), have_.end(), [](bool b) { return b; });
      };
      if (k == 0) {
        // Start-up: a block or the reference source may not be connected yet and miss feedback(0);
        // publish it again every 100 ms (duplicates are dropped) until the commands come.
        const auto end =
            std::chrono::steady_clock::now() + std::chrono::duration<double>(startup_timeout_);
        while (!all_in() && std::chrono::steady_clock::now() < end) {
          if (awaitCommands(lock, 0.1, all_in)) break;
          lock.unlock();
          publishFeedback(k, false);
          lock.lock();
        }
        timeout = 0.0;
      }
      complete = awaitCommands(lock, timeout, all_in);
      if (complete && !stopping() && k > startup_grace_) addLatency(published_at);
      last_missing_.clear();
      for (std::size_t i = 0; i < axes_.size(); ++i) {
        commands_[i] = have_[i] ? pending_[i] : 0.0;
        if (!have_[i]) last_missing_ += (last_missing_.empty() ? "" : ", ") + axes_[i];
      }
      if (!complete && !stopping()) {
        ++missing_;
        char buf[200];
        std::snprintf(buf, sizeof(buf), "no command from axis %s for cycle %llu within %g s",
                      last_missing_.c_str(), static_cast<unsigned long long>(k),
                      k == 0 ? startup_timeout_ : timeout);
        safety_->fault(buf);
      }
    }
    apply(k);
    publishApplied(k);
    afterCycle(k);
  }
  if (!stopping())
    ROS_INFO("drive bridge: stopped after %lu cycles", static_cast<unsigned long>(cycle_ + 1));
}

void DriveBridgeRos::enterRealtime() {
  sched_param sp{};
  sp.sched_priority = priority_;
  if (pthread_setschedparam(pthread_self(), SCHED_FIFO, &sp) == 0) {
    realtime_scheduling_ = true;
  } else {
    ROS_WARN(
        "drive bridge: SCHED_FIFO priority %d not permitted (%s); running with normal scheduling, "
        "expect more jitter",
        priority_, std::strerror(errno));
  }
  if (mlockall(MCL_CURRENT | MCL_FUTURE) == 0) {
    memory_locked_ = true;
  } else {
    ROS_WARN("drive bridge: mlockall not permitted (%s); page faults may add latency",
             std::strerror(errno));
  }
  if (cpu_dma_latency_ >= 0) {
    CpuLatencyRequest request(cpu_dma_latency_);
    if (!request.held())
      ROS_WARN(
          "drive bridge: ~cpu_dma_latency %d us not granted (%s); idle CPUs may halt between "
          "cycles, expect a slower and more jittery cycle",
          cpu_dma_latency_, request.error().c_str());
    std::lock_guard<std::mutex> lock(figures_mutex_);
    cpu_latency_ = std::move(request);
  }
  const std::string scheduling =
      realtime_scheduling_ ? "SCHED_FIFO " + std::to_string(priority_) : "normal scheduling";
  ROS_INFO("drive bridge: %s, memory %s, CPU wake-up latency %s", scheduling.c_str(),
           memory_locked_ ? "locked" : "not locked", cpuLatencyText().c_str());
}

std::string DriveBridgeRos::cpuLatencyText() {
  std::lock_guard<std::mutex> lock(figures_mutex_);
  if (cpu_latency_.held())
    return "at most " + std::to_string(cpu_latency_.microseconds()) + " us (" +
           CpuLatencyRequest::kDevice + ")";
  if (cpu_dma_latency_ < 0) return "not requested (~cpu_dma_latency -1)";
  return "not granted: " + cpu_latency_.error();
}

void DriveBridgeRos::countOverrun(bool complete, int& consecutive, std::uint64_t cycle) {
  if (complete) {
    consecutive = 0;
    return;
  }
  ++overruns_;
  ++consecutive;
  // During start-up the chain may still be connecting: hold, but do not fault.
  std::lock_guard<std::mutex> lock(mutex_);  // the supervisor is shared with the services
  if (consecutive > overrun_hold_ && safety_->running() && cycle >= startup_grace_) {
    char buf[160];
    std::snprintf(buf, sizeof(buf),
                  "commands of %d consecutive cycles missed the deadline (cycle %llu)", consecutive,
                  static_cast<unsigned long long>(cycle));
    safety_->fault(buf);
  }
}

void DriveBridgeRos::realtimeLoop() {
  enterRealtime();
  waitForControllers();
  double next = monotonicNow() + period_;
  double last_wake = 0.0;
  double published_at = 0.0;
  int consecutive_overruns = 0;
  std::vector<double> held(axes_.size(), 0.0);
  for (std::uint64_t k = 0; !stopping() && ros::ok() && (max_cycles_ == 0 || k < max_cycles_);
       ++k) {
    sleepUntil(next);
    const double now = monotonicNow();
    jitter_stats_.add(now - next);
    if (k > 0) period_stats_.add(now - last_wake);
    last_wake = now;
    if (k > 0) {
      // The commands of cycle k - 1.
      bool complete = false;
      {
        std::lock_guard<std::mutex> lock(mutex_);
        // Complete only if every command came within the deadline after feedback(k - 1).
        const bool all = std::all_of(have_.begin(), have_.end(), [](bool b) { return b; });
        const double last = *std::max_element(arrival_.begin(), arrival_.end());
        complete = all && last <= published_at + deadline_;
        if (all && k > startup_grace_) addLatency(published_at);
        if (complete) held = pending_;
      }
      countOverrun(complete, consecutive_overruns, k - 1);
      commands_ = held;
      apply(k - 1);
      afterCycle(k - 1);
    }
    {
      std::lock_guard<std::mutex> lock(mutex_);
      awaited_ = k;
      std::fill(have_.begin(), have_.end(), false);
    }
    takeReferences();
    published_at = monotonicNow();
    sampleAndPublish(k);
    // After the feedback: the applied commands go to processes of their own (the cell designer
    // learns the cycle from them), a TCP send that wakes roscpp's poll thread.
    if (k > 0) publishApplied(k - 1);
    next += period_;
    if (monotonicNow() > next) next = monotonicNow() + period_;  // fell behind: do not burst
    // The commands of cycle k, until all are in or the next period begins.
    std::unique_lock<std::mutex> lock(mutex_);
    awaitCommands(lock, std::max(0.0, next - monotonicNow()), [this] {
      return stopping() || std::all_of(have_.begin(), have_.end(), [](bool b) { return b; });
    });
  }
}

void DriveBridgeRos::halLoop() {
  enterRealtime();
  waitForControllers();
  std::uint64_t last_period = 0;
  int consecutive_overruns = 0;
  std::vector<double> held(axes_.size(), 0.0);
  bool component_faulted = false;
  for (std::uint64_t k = 0; !stopping() && ros::ok() && (max_cycles_ == 0 || k < max_cycles_);
       ++k) {
    // The next servo period's feedback; a stopped servo thread faults (and is waited for).
    while (!stopping() && !hal_->waitFeedback(1.0)) {
      bool faulted = false;
      {
        std::lock_guard<std::mutex> lock(mutex_);
        if (safety_->state() != BridgeState::kFaulted) {
          safety_->fault("HAL servo thread stopped: no feedback from pmfbc_bridge for 1 s");
          faulted = true;
        }
      }
      if (faulted) afterCycle(k == 0 ? 0 : k - 1);  // takes mutex_ itself
    }
    if (stopping()) break;
    const HalFeedback& fb = hal_->feedback();
    if (k == 0) {
      start_wall_ = monotonicNow();
    } else if (fb.cycle > last_period + 1) {
      skipped_periods_ += fb.cycle - last_period - 1;
    }
    last_period = fb.cycle;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      awaited_ = k;
      std::fill(have_.begin(), have_.end(), false);
      // A fault of the component's own (also one latched before this bridge started).
      const std::string why = hal_->componentFault();
      if (!why.empty() && !component_faulted) safety_->fault(why.c_str());
      component_faulted = !why.empty();
    }
    commands_ = fb.applied;  // feedback(k).applied_command: what the drives got in period k - 1
    takeReferences();
    const double published_at = monotonicNow();
    drive_->read(readings_);
    publishFeedback(k, true);
    bool complete = false;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      const auto all_in = [this] {
        return stopping() || std::all_of(have_.begin(), have_.end(), [](bool b) { return b; });
      };
      complete = awaitCommands(lock, deadline_, all_in) && !stopping();
      if (complete && k > startup_grace_) addLatency(published_at);
      if (complete) held = pending_;
    }
    countOverrun(complete, consecutive_overruns, k);
    commands_ = held;
    apply(k);  // writes the commands of this period for the component's next one
    publishApplied(k);
    afterCycle(k);
  }
}

DriveBridgeRos::CycleFigures DriveBridgeRos::takeFigures(std::uint64_t k) const {
  CycleFigures f;
  f.cycle = k;
  f.missing = missing_;
  f.overruns = overruns_;
  f.period_mean = period_stats_.mean();
  f.period_min = period_stats_.min();
  f.period_max = period_stats_.max();
  f.jitter_p99 = jitter_stats_.quantile(0.99);
  f.jitter_p999 = jitter_stats_.quantile(0.999);
  f.jitter_max = jitter_stats_.max();
  f.latency_p50 = latency_stats_.quantile(0.5);
  f.latency_p99 = latency_stats_.quantile(0.99);
  f.latency_p999 = latency_stats_.quantile(0.999);
  f.latency_max = latency_stats_.max();
  f.latency_cycles = latency_stats_.count();
  for (const CycleStatistics& a : axis_latency_stats_)
    f.axis_latency_p50.push_back(a.quantile(0.5));
  return f;
}

void DriveBridgeRos::addLatency(double published_at) {
  latency_stats_.add(*std::max_element(arrival_.begin(), arrival_.end()) - published_at);
  for (std::size_t i = 0; i < arrival_.size(); ++i)
    axis_latency_stats_[i].add(arrival_[i] - published_at);
}

void DriveBridgeRos::publishStatus(std::uint64_t k) {
  const CycleFigures f = takeFigures(k);
  {
    std::lock_guard<std::mutex> lock(figures_mutex_);
    figures_ = f;
  }
  auto s = boost::make_shared<BridgeStatus>();
  s->cycle = k;
  s->mode = mode_;
  {
    std::lock_guard<std::mutex> lock(mutex_);  // the supervisor and the excitation player
    s->state =
        excitation_->active() && safety_->running() ? "exciting" : toString(safety_->state());
    s->reason = safety_->reason();
    s->fault_cycle = safety_->faultCycle();
    s->velocity_saturated = safety_->counters().velocity_saturated;
    s->acceleration_limited = safety_->counters().acceleration_limited;
    s->max_following_error = safety_->counters().max_following_error;
  }
  s->missing_commands = f.missing;
  s->overruns = f.overruns;
  s->period_mean = f.period_mean;
  s->jitter_p99 = f.jitter_p99;
  s->jitter_p999 = f.jitter_p999;
  s->jitter_max = f.jitter_max;
  s->latency_p50 = f.latency_p50;
  s->latency_p99 = f.latency_p99;
  s->latency_p999 = f.latency_p999;
  s->latency_max = f.latency_max;
  s->latency_cycles = f.latency_cycles;
  s->axis_latency_p50 = f.axis_latency_p50;
  const double wall = monotonicNow() - start_wall_.load();
  s->cycle_rate = start_wall_.load() > 0.0 && wall > 0.0 ? static_cast<double>(k) / wall : 0.0;
  status_pub_.publish(s);
}

void DriveBridgeRos::reportRefusedCommands() {
  std::uint64_t refused = 0;
  for (const auto& sub : command_subs_) refused += sub->refused();
  if (refused == refused_reported_) return;
  std::string from;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    from = refused_from_.data();
  }
  ROS_ERROR(
      "drive bridge: refused %lu commands from %s (not a controller of the cell; "
      "~command_publishers names others to take)",
      static_cast<unsigned long>(refused - refused_reported_), from.c_str());
  refused_reported_ = refused;
}

void DriveBridgeRos::watchSources() {
  // A reference source that has gone (the trajectory generator crashed or unloaded: nobody
  // publishes an axis's reference any more, after someone did) halts the cell: zero commands, the
  // reason published, recover once it is back. (The cell designer is not watched: the design in
  // force stays in the blocks, and scripts/supervise starts a designer that died again.)
  std::string gone;
  for (std::size_t i = 0; i < reference_subs_.size(); ++i) {
    const bool references = reference_subs_[i].getNumPublishers() > 0;
    if (had_references_[i] && !references && gone.empty())
      gone = "nobody publishes " + reference_subs_[i].getTopic() +
             " (the trajectory generator is gone)";
    had_references_[i] = references;
  }
  if (gone.empty()) return;
  std::lock_guard<std::mutex> lock(mutex_);
  if (!safety_->running()) return;
  safety_->halt(gone.c_str());
}

std::string DriveBridgeRos::causePresent() {
  if (thread_failed_) return "the cycle thread has stopped: load the drive bridge again";
  if (estop_) return "the e-stop is pressed";
  if (drive_->faultPresent()) return drive_->faultReason();
  if (!last_missing_.empty()) return "no command from axis " + last_missing_;
  return "";
}

bool DriveBridgeRos::onHalt(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res) {
  std::lock_guard<std::mutex> lock(mutex_);
  safety_->halt("halt requested");
  res.success = true;
  res.message = std::string(toString(safety_->state())) + ": " + safety_->reason();
  return true;
}

bool DriveBridgeRos::onRecover(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res) {
  drive_->clearFault();  // not under the lock: the HAL component acts within a servo period or two
  std::lock_guard<std::mutex> lock(mutex_);
  std::string why;
  res.success = safety_->recover(causePresent(), &why);
  res.message = why;
  if (!res.success) ROS_WARN("drive bridge: recover %s", why.c_str());
  return true;
}

bool DriveBridgeRos::onExcite(Excite::Request& req, Excite::Response& res) {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto refuse = [&](const std::string& why) {
    res.success = false;
    res.message = why;
    ROS_WARN("drive bridge: excite refused: %s", why.c_str());
    return true;
  };
  if (!safety_->running())
    return refuse(std::string("the bridge is ") + toString(safety_->state()) + " (" +
                  safety_->reason() + ")");
  if (excitation_->active()) return refuse("an excitation is running");
  if (!contour_running_.empty())
    return refuse("a contour is running (" + contour_running_ + "): excite once it is done");
  const auto it = std::find(axes_.begin(), axes_.end(), req.axis);
  if (it == axes_.end()) return refuse("unknown axis '" + req.axis + "'");
  const std::size_t a = static_cast<std::size_t>(it - axes_.begin());
  if (req.velocity.empty() || req.velocity.size() > 600000)
    return refuse("velocity: 1 to 600000 samples, got " + std::to_string(req.velocity.size()));
  for (std::size_t i = 0; i < req.velocity.size(); ++i)
    if (!(std::abs(req.velocity[i]) <= safety_->limits()[a].max_velocity))
      return refuse("velocity[" + std::to_string(i) + "] = " + std::to_string(req.velocity[i]) +
                    " is not finite or beyond max_velocity " +
                    std::to_string(safety_->limits()[a].max_velocity) + " m/s");
  for (const auto& [name, v] : {std::pair<const char*, double>{"max_travel", req.max_travel},
                                {"max_following_error", req.max_following_error},
                                {"gain", req.gain}})
    if (!(std::isfinite(v) && v > 0.0)) return refuse(std::string(name) + " must be > 0");
  // The excitation may take the axis max_travel either way from where it is: bounded by its travel
  // (the excitation faults at the bound), refused where there is no room.
  const AxisLimits& limits = safety_->limits()[a];
  const double x = applied_position_[a];
  const double room = std::min(x - limits.min_position, limits.max_position - x);
  char travel[160];
  std::snprintf(travel, sizeof(travel), "axis %s at %.4f m has %.4f m to its travel [%.4f, %.4f] m",
                req.axis.c_str(), x, std::max(room, 0.0), limits.min_position, limits.max_position);
  if (!(room >= 1e-3)) return refuse(travel);
  const double max_travel = std::min(req.max_travel, room);
  ExcitationRequest r;
  r.axis = a;
  r.velocity = req.velocity;
  r.max_travel = max_travel;
  r.max_following_error = req.max_following_error;
  r.gain = req.gain;
  res.start_cycle = last_applied_ + 2;  // a cycle whose commands are not applied yet
  excitation_->start(std::move(r), res.start_cycle);
  res.success = true;
  res.message = "axis " + req.axis + ": " + std::to_string(req.velocity.size()) +
                " samples from cycle " + std::to_string(res.start_cycle);
  if (max_travel < req.max_travel) res.message += std::string("; max_travel bounded: ") + travel;
  ROS_INFO("drive bridge: excitation of %s", res.message.c_str());
  return true;
}

void DriveBridgeRos::diagnose(diagnostic_updater::DiagnosticStatusWrapper& stat) {
  CycleFigures f;
  {
    std::lock_guard<std::mutex> lock(figures_mutex_);
    f = figures_;
  }
  BridgeState state;
  std::string reason;
  SafetyCounters counters;
  std::uint64_t stale = 0, duplicate = 0, late = 0, skipped = 0;
  std::string component;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    state = safety_->state();
    reason = safety_->reason();
    counters = safety_->counters();
    stale = stale_commands_;
    duplicate = duplicate_commands_;
    if (hal_ != nullptr) {
      late = hal_->feedback().late_commands;
      skipped = skipped_periods_;
      component = hal_->componentFault();
    }
  }
  stat.summary(
      state == BridgeState::kRunning ? diagnostic_msgs::DiagnosticStatus::OK
                                     : diagnostic_msgs::DiagnosticStatus::ERROR,
      state == BridgeState::kRunning ? "running" : std::string(toString(state)) + ": " + reason);
  stat.add("mode", mode_);
  stat.add("network", network_exposure_.empty() ? "loopback" : "exposed: " + network_exposure_);
  if (hal_ != nullptr) {
    stat.add("HAL servo period [us]", period_ * 1e6);
    stat.add("HAL late commands", late);
    stat.add("HAL periods skipped", skipped);
    stat.add("HAL component", component.empty() ? "ok" : component);
  }
  stat.add("cycle", f.cycle);
  stat.add("missing commands", f.missing);
  stat.add("stale commands", stale);
  std::uint64_t refused = 0;
  for (const auto& sub : command_subs_) refused += sub->refused();
  stat.add("commands refused (publisher)", refused);
  stat.add("duplicate commands", duplicate);
  stat.add("overruns", f.overruns);
  stat.add("velocity saturated", counters.velocity_saturated);
  stat.add("acceleration limited", counters.acceleration_limited);
  stat.add("max following error [mm]", counters.max_following_error * 1e3);
  if (!lockstep_) {
    stat.add("SCHED_FIFO", realtime_scheduling_);
    stat.add("mlockall", memory_locked_);
    stat.add("CPU wake-up latency", cpuLatencyText());
    stat.add("period mean [us]", f.period_mean * 1e6);
    stat.add("period min [us]", f.period_min * 1e6);
    stat.add("period max [us]", f.period_max * 1e6);
    stat.add("jitter p99 [us]", f.jitter_p99 * 1e6);
    stat.add("jitter p99.9 [us]", f.jitter_p999 * 1e6);
    stat.add("jitter max [us]", f.jitter_max * 1e6);
  }
  stat.add("latency p50 [us]", f.latency_p50 * 1e6);
  stat.add("latency p99.9 [us]", f.latency_p999 * 1e6);
  stat.add("latency max [us]", f.latency_max * 1e6);
  std::string by_axis;
  for (std::size_t i = 0; i < f.axis_latency_p50.size() && i < axes_.size(); ++i) {
    char buf[64];
    std::snprintf(buf, sizeof(buf), "%s%s %.1f", i == 0 ? "" : ", ", axes_[i].c_str(),
                  f.axis_latency_p50[i] * 1e6);
    by_axis += buf;
  }
  stat.add("latency p50 by axis [us]", by_axis);
}

}  // namespace pmfbc_motion
