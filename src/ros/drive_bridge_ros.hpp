// The drive bridge: the cycle master of the cell (DESIGN.md, The cycle). Each cycle k it samples
// every axis at once and publishes feedback(k), joins every axis's command(k), checks them
// (SafetySupervisor) and applies them together.
//
// Modes (~mode):
//   lockstep  publishes /clock = t0 + k·T (t0: the sim time when loaded, 0 at the first start)
//             and steps as soon as every command of k is in; a command missing for
//             ~command_timeout (wall clock) is a fault. Before a design's switch cycle
//             it waits until every block has accepted the design, so no axis switches late.
//   realtime  absolute clock_nanosleep on CLOCK_MONOTONIC at ~period, SCHED_FIFO ~priority,
//             mlockall and a CPU wake-up latency of ~cpu_dma_latency where permitted (a warning
//             where not; cpu_latency_request.hpp). Commands of k are applied at the
//             start of k + 1; one that has not arrived is an overrun: the last command is held for
//             ~overrun_hold cycles, then the bridge faults.
//   (backend hal) HAL's servo thread is the clock (~mode is not used): each period the bridge takes
//             the feedback pmfbc_bridge.comp published, and hands back the commands of that cycle
//             within ~deadline (0.8 of the servo period) for the component to apply in the next
//             period; one that misses it is an overrun as in realtime mode. The component's own
//             faults (watchdog, drive-fault pin, bad command) fault the bridge with their reason.
//
//   publishes   /cell/<axis>/feedback (AxisFeedback), /cell/<axis>/applied_command (AxisCommand,
//               what the drive got after the limits: zero when halted), /cell/joint_states,
//               /cell/bridge_status (BridgeStatus, latched), tf machine -> tool, /clock (lockstep),
//               /diagnostics
//               (the feedback reaches controllers in this manager directly, intra_topic.hpp)
//   subscribes  /cell/<axis>/command (AxisCommand; directly from a controller in this manager),
//               /cell/<axis>/reference (AxisReference, for the following error), /cell/estop
//               (std_msgs/Bool), /cell/design and the blocks' acks, /cell/trajectory/events (no
//               excitation while a contour runs)
//   services    /cell/halt, /cell/recover (std_srvs/Trigger), /cell/excite (Excite),
//               /cell/reserve_switch (ReserveSwitch: the cycle a new design switches at; in
//               lockstep the cycles from the next on are held until the design has come and
//               every block has answered it)
//   stops       every way the bridge stops (unloaded, shut down, SIGINT or SIGTERM, its cycle
//               thread failing) stops the drives first: zero commands, drives disabled
//               (Drive::stop); a signal reaches roscpp's shutdown only then (stop_signals.hpp). A
//               reference source that goes (nobody publishes <axis>/reference any more: the
//               trajectory generator crashed or unloaded) halts the cell.
//   parameters  ~config (string, required), ~backend (simulated | hal), ~hal_key (0x504d4642),
//               ~mode (lockstep), ~command_timeout (2.0 s),
//               ~startup_timeout (10 s: cycle 0 is published again every 100 ms until it is
//               answered), ~startup_grace (500 cycles in realtime mode without overrun faults),
//               ~period (s, the config's sample time), ~deadline (s, = period), ~overrun_hold (3),
//               ~priority (80), ~cpu_dma_latency (0 us: idle CPUs poll while the bridge runs
//               in realtime or hal; -1: no request), ~cycles (0 = for ever),
//               ~min_feedback_subscribers (1: lockstep starts when every feedback topic has that
//               many subscriber nodes), ~joint_state_rate (50 Hz), ~status_rate (10 Hz), ~blocks
//               ([zpetc, pmfbc, ddob]), ~command_publishers (string list, []: nodes besides each
//               axis's last block and this process whose commands are taken), ~max_preview (8),
//               ~record (file of the feedback stream,
//               flushed every cycle; "" = none), ~inject/<axis>/drive_fault_at,
//               ~inject/<axis>/freeze_encoder_at, ~inject/cycle_thread_throws_at (cycles, for
//               tests), ~machine_frame (machine),
//               ~tool_frame (tool), ~world_frame (world: a static identity world -> machine)
#pragma once

#include <diagnostic_updater/diagnostic_updater.h>
#include <pmfbc_motion/AxisCommand.h>
#include <pmfbc_motion/AxisFeedback.h>
#include <pmfbc_motion/AxisReference.h>
#include <pmfbc_motion/CellDesignCoefficients.h>
#include <pmfbc_motion/DesignAck.h>
#include <pmfbc_motion/Excite.h>
#include <pmfbc_motion/ReserveSwitch.h>
#include <pmfbc_motion/TrajectoryEvent.h>
#include <ros/callback_queue.h>
#include <ros/ros.h>
#include <std_msgs/Bool.h>
#include <std_srvs/Trigger.h>
#include <tf2_ros/static_transform_broadcaster.h>
#include <tf2_ros/transform_broadcaster.h>

#include <atomic>
#include <condition_variable>
#include <cstdio>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <thread>

#include "clock_thread.hpp"
#include "cycle_thread_queue.hpp"
#include "intra_topic.hpp"
#include "message_pool.hpp"
#include "pmfbc_motion/drive/cycle_statistics.hpp"
#include "pmfbc_motion/drive/drive.hpp"
#include "pmfbc_motion/drive/excitation_player.hpp"
#include "pmfbc_motion/drive/safety_supervisor.hpp"
#include "pmfbc_motion/hal/hal_drive.hpp"
#include "pmfbc_motion/realtime/cpu_latency_request.hpp"

namespace pmfbc_motion {

class DriveBridgeRos {
 public:
  DriveBridgeRos(ros::NodeHandle nh, ros::NodeHandle pnh);
  ~DriveBridgeRos();
  DriveBridgeRos(const DriveBridgeRos&) = delete;
  DriveBridgeRos& operator=(const DriveBridgeRos&) = delete;

 private:
  static constexpr std::size_t kReferenceSlots = 256;
  // Outgoing queue per subscriber of the per-cycle topics: lockstep runs as fast as the controllers
  // (zero-copy, in the manager), so a subscriber over TCP on a busy machine lags by bursts; a
  // short queue would drop its cycles silently.
  static constexpr std::uint32_t kTopicQueue = 10000;
  struct ReferenceSlot {
    std::uint64_t cycle = UINT64_MAX;
    double position = 0.0;
  };

  // Every way the bridge stops ends here: drive_->stop() (zero commands, drives disabled), once.
  void stopDrives() noexcept;
  // The cycle thread threw: the bridge faults with `what`, stops the drives and cycles no more.
  void cycleThreadFailed(const char* what) noexcept;
  // The cycle thread is to end: the bridge goes, or SIGINT / SIGTERM came (stop_signals.hpp).
  bool stopping() const;
  void waitForControllers();
  void lockstepLoop();
  void realtimeLoop();
  void halLoop();
  // SCHED_FIFO ~priority, mlockall and the CPU wake-up latency request, where permitted.
  void enterRealtime();
  std::string cpuLatencyText();  // the request, for the log and the diagnostics
  // The commands of `cycle` complete by the deadline or not: an overrun is counted, and
  // ~overrun_hold of them in a row fault the bridge (not within the first ~startup_grace cycles).
  void countOverrun(bool complete, int& consecutive, std::uint64_t cycle);
  // Publishes feedback(k) (and /clock in lockstep) from a fresh reading of the drives.
  void sampleAndPublish(std::uint64_t k);
  void publishFeedback(std::uint64_t k, bool record);
  // Runs the callbacks waiting on command_queue_ (references, late commands) without waiting.
  void takeReferences();
  // Checks and applies the commands of cycle k (held in commands_).
  void apply(std::uint64_t k);
  // Publishes the commands apply(k) applied (commands_) on <axis>/applied_command.
  void publishApplied(std::uint64_t k);
  void afterCycle(std::uint64_t k);
  bool waitForDesignAcks(std::uint64_t k);
  void onCommand(std::size_t axis, const AxisCommand::ConstPtr& m);
  template <typename Done>
  bool awaitCommands(std::unique_lock<std::mutex>& lock, double timeout, Done done);
  // The cycle thread's figures (below): taken by publishStatus, kept for diagnose.
  struct CycleFigures {
    std::uint64_t cycle = 0;
    std::uint64_t missing = 0;
    std::uint64_t overruns = 0;
    double period_mean = 0.0, period_min = 0.0, period_max = 0.0;
    double jitter_p99 = 0.0, jitter_p999 = 0.0, jitter_max = 0.0;
    double latency_p50 = 0.0, latency_p99 = 0.0, latency_p999 = 0.0, latency_max = 0.0;
    std::uint64_t latency_cycles = 0;
    std::vector<double> axis_latency_p50;  // per axis, ~axes order
  };
  CycleFigures takeFigures(std::uint64_t k) const;  // on the cycle thread
  void publishStatus(std::uint64_t k);
  // On the diagnostics timer's thread: the figures of the last status, and what mutex_ guards
  // copied under it, then formatted with no lock held. The cycle thread takes mutex_ for each
  // command inside its latency window (onCommand); formatting ~25 values and scanning the
  // histograms under it made that window wait for this normal-priority thread, once a second.
  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& stat);
  std::string causePresent();
  // On the diagnostics timer: halts the cell when a reference source has gone; logs the commands
  // refused for their publisher since the last time.
  void watchSources();
  void reportRefusedCommands();
  bool onHalt(std_srvs::Trigger::Request& req, std_srvs::Trigger::Response& res);
  bool onRecover(std_srvs::Trigger::Request& req, std_srvs::Trigger::Response& res);
  bool onExcite(Excite::Request& req, Excite::Response& res);
  bool onReserveSwitch(ReserveSwitch::Request& req, ReserveSwitch::Response& res);

  ros::NodeHandle nh_;
  ros::NodeHandle pnh_;
  std::unique_ptr<Drive> drive_;
  HalDrive* hal_ = nullptr;            // drive_, with the hal backend
  std::string mode_;                   // lockstep, realtime or hal
  std::string network_exposure_;       // "" on loopback (network_exposure.hpp)
  std::uint64_t skipped_periods_ = 0;  // hal: servo periods the bridge did not take (too late)
  std::unique_ptr<SafetySupervisor> safety_;
  std::unique_ptr<ExcitationPlayer> excitation_;  // guarded by mutex_; stepped in apply()
  std::uint64_t last_applied_ = 0;                // the last cycle apply() ran (under mutex_)
  std::vector<double> applied_position_;          // the axes' positions then [m] (under mutex_)
  std::string contour_running_;                   // "" when none (trajectory/events, mutex_)
  std::vector<std::string> axes_;
  double ts_ = 0.001;
  bool lockstep_ = true;
  double command_timeout_ = 2.0;
  double startup_timeout_ = 10.0;
  double period_ = 0.001;
  double deadline_ = 0.001;
  int overrun_hold_ = 3;
  std::uint64_t startup_grace_ = 500;
  int priority_ = 80;
  int cpu_dma_latency_ = 0;  // [us] realtime and hal: requested while the bridge runs; -1: none
  std::uint64_t max_cycles_ = 0;
  std::uint64_t joint_state_every_ = 20;
  std::uint64_t status_every_ = 100;
  std::vector<std::string> blocks_;
  std::set<std::string> command_publishers_;  // ~command_publishers, resolved
  std::uint32_t min_feedback_subscribers_ = 1;
  std::string machine_frame_;
  std::string tool_frame_;

  std::vector<IntraPublisher<AxisFeedback>> feedback_pub_;
  std::vector<MessagePool<AxisFeedback>> feedback_pool_;  // per axis, taken on the cycle thread
  std::vector<ros::Publisher> applied_pub_;
  std::unique_ptr<ClockThread> clock_;  // lockstep: /clock
  double clock_offset_ = 0.0;  // [s] sim time at cycle 0 (the last clock of a bridge before)
  ros::Publisher joint_pub_;
  ros::Publisher status_pub_;
  // The commands' and the references' callbacks, off the manager's workers: the cycle thread runs
  // them itself while it waits for the commands (awaitCommands) and after publishing feedback. A
  // command computed on that thread (an inline-dispatched controller, axis_block_ros.hpp) is then
  // taken at once; one from another thread wakes it directly, instead of the manager's dispatch
  // thread and then a worker. Declared before the subscriptions, which must go first.
  ros::CallbackQueue command_queue_;
  // The commands that come directly: on the cycle thread taken at once (cycle_thread_queue.hpp).
  CycleThreadQueue direct_commands_{command_queue_};
  std::vector<std::unique_ptr<IntraSubscriber<AxisCommand>>> command_subs_;
  std::vector<ros::Subscriber> subs_;
  std::vector<ros::Subscriber> reference_subs_;  // per axis, on command_queue_
  std::vector<bool> had_references_;             // watchSources(), on the diagnostics timer
  std::uint64_t refused_reported_ = 0;           // reportRefusedCommands(), the same
  std::array<char, 128> refused_from_{};         // the last refused publisher (under mutex_)
  ros::ServiceServer halt_srv_;
  ros::ServiceServer recover_srv_;
  ros::ServiceServer excite_srv_;
  ros::ServiceServer reserve_srv_;
  tf2_ros::TransformBroadcaster tf_;
  tf2_ros::StaticTransformBroadcaster static_tf_;
  diagnostic_updater::Updater updater_;
  ros::WallTimer diag_timer_;
  std::FILE* record_ = nullptr;

  // Shared with the subscription callbacks.
  std::mutex mutex_;
  std::condition_variable arrived_;  // a design ack (waitForDesignAcks); commands: awaitCommands
  std::uint64_t awaited_ = 0;        // the cycle whose commands are being collected
  std::vector<double> pending_;      // commands of awaited_
  std::vector<bool> have_;
  std::vector<double> arrival_;  // monotonic time each command arrived
  std::uint64_t stale_commands_ = 0;
  std::uint64_t duplicate_commands_ = 0;
  std::vector<std::array<ReferenceSlot, kReferenceSlots>> references_;
  std::map<std::uint32_t, std::uint64_t> design_switch_;  // design id -> switch cycle
  // Lockstep: the switch cycles handed out (reserve_switch), held from the next cycle on.
  struct Reservation {
    std::uint64_t hold = 0;          // the first cycle held until the design is answered
    std::uint64_t switch_cycle = 0;  // the design's
    double reserved = 0.0;           // [monotonic s] when
  };
  std::vector<Reservation> reserved_;
  static constexpr double kReservedWait = 5.0;           // [s]
  std::map<std::uint32_t, std::set<std::string>> acks_;  // design id -> "axis/block"
  std::map<std::uint32_t, std::map<std::string, std::string>> refusals_;  // -> block, reason
  std::set<std::uint32_t> designs_cleared_;
  bool estop_ = false;
  bool thread_failed_ = false;             // the cycle thread ended on an exception
  std::optional<std::uint64_t> throw_at_;  // ~inject/cycle_thread_throws_at
  std::string last_missing_;

  // The figures of the last status the cycle thread published (diagnose reads them).
  std::mutex figures_mutex_;
  CycleFigures figures_;
  CpuLatencyRequest cpu_latency_;  // made by the cycle thread (enterRealtime), under figures_mutex_

  // Owned by the cycle thread.
  std::vector<AxisReading> readings_;
  std::vector<double> commands_;
  std::vector<double> reference_now_;
  std::uint64_t cycle_ = 0;
  std::uint64_t missing_ = 0;
  std::uint64_t overruns_ = 0;
  BridgeState last_state_ = BridgeState::kRunning;
  CycleStatistics period_stats_;
  CycleStatistics jitter_stats_;
  // Pipeline latency: from publishing feedback(k) to holding every axis's command(k) (cycles whose
  // commands all came; after the first ~startup_grace cycles).
  CycleStatistics latency_stats_;
  // The same to each axis's command(k): the axes compute in turn, so each includes those before
  // it (where the window's time goes: the first axis's share, then each next one's).
  std::vector<CycleStatistics> axis_latency_stats_;
  void addLatency(double published_at);  // mutex_ held: arrival_ of a complete cycle
  std::atomic<double> start_wall_{0.0};  // CLOCK_MONOTONIC [s] of cycle 0
  bool realtime_scheduling_ = false;
  bool memory_locked_ = false;

  std::atomic<bool> stop_{false};
  bool drives_stopped_ = false;  // by the cycle thread at its end, or the destructor after it
  std::thread thread_;
};

}  // namespace pmfbc_motion
