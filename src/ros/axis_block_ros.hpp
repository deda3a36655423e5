// What the ZPETC, PMFBC and DDOB nodes of one axis share: the axis name, the /cell/design
// subscription with the switch at the design's cycle, state decimation, and diagnostics (cycles
// done, dropped, late, invalid, the design in force). Shared by the nodelets and the nodes.
//
// Publishes <block>/design_ack (DesignAck, latched): the answer to each design. A design is taken
// only from the cell designer (~designer) and only when it passes the designer's checks on the
// machine config's models (control/design_check.hpp): a stable loop, the config's design_limits.
// Parameters (private): axis (string, required); config (string, required: the machine config);
// designer (string, "<cell>/designer"); design_topic (string, "<cell>/design");
// state_rate (double [Hz], 50; 0 = every cycle); late_after (double [s], 0.0005: a cycle is late
// when its inputs complete later than this after its first paced input arrived: the feedback, or
// an output computed from it, not a reference sent ahead); dispatch (string,
// "inline": the callbacks run on the thread that delivers each message, one at a time
// (SerialInlineQueue): a message from a nodelet of the same manager is then computed on its
// publisher's thread, with no hand-off, and the per-cycle inputs (feedback, the other blocks'
// outputs) come from their publishers in this process directly, not through roscpp:
// intra_topic.hpp; "manager": on the nodelet manager's worker threads, as nodelets' do).
#pragma once

#include <diagnostic_updater/diagnostic_updater.h>
#include <pmfbc_motion/CellDesignCoefficients.h>
#include <pmfbc_motion/DesignAck.h>
#include <ros/ros.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "intra_topic.hpp"
#include "message_pool.hpp"
#include "pmfbc_motion/control/axis_controller.hpp"
#include "pmfbc_motion/control/crossfade.hpp"
#include "pmfbc_motion/control/cycle_join.hpp"
#include "pmfbc_motion/control/design_check.hpp"
#include "serial_inline_queue.hpp"

namespace pmfbc_motion {

// Where a block's callbacks run (the `dispatch` parameter). The first base of AxisBlockRos, so
// that its queue outlives every subscription and timer of the block.
class BlockDispatch {
 protected:
  explicit BlockDispatch(const ros::NodeHandle& pnh);
  // `nh` with the block's callback queue: the inline one, or the one it came with.
  ros::NodeHandle dispatched(ros::NodeHandle nh);
  // Runs `work` in the order of the block's callbacks (a timer's work: timers stay on the manager's
  // queue, SerialInlineQueue); stopPosted() forgets what is not run yet and waits for what runs.
  void post(std::function<void()> work);
  void stopPosted();
  // How the per-cycle inputs are subscribed (IntraSubscriber): inline, directly from publishers in
  // this process too. (On the manager's queue a direct message would bypass roscpp's bounded
  // subscription queue.)
  IntraLinks inputLinks() const { return inline_ ? IntraLinks::kDirectAndRos : IntraLinks::kRos; }
  bool dispatchedInline() const { return inline_; }
  // Inline: callbacks another thread ran, having the queue when they came (SerialInlineQueue).
  std::uint64_t handedOver() { return queue_.handedOver(); }

 private:
  static constexpr std::uint64_t kPosted = 1;  // the owner id of post()'s work (not an address)
  bool inline_ = false;
  SerialInlineQueue queue_;  // its fallback: the queue pnh came with (the manager's workers)
};

class AxisBlockRos : private BlockDispatch {
 public:
  // The outgoing queue of a per-cycle output topic: in lockstep a subscriber over TCP (rostopic,
  // rosbag, a test) must not lose cycles in bursts; intra-process delivery does not queue.
  static constexpr std::uint32_t kObserverQueue = 10000;

  AxisBlockRos(ros::NodeHandle nh, ros::NodeHandle pnh, const std::string& block);
  virtual ~AxisBlockRos();
  AxisBlockRos(const AxisBlockRos&) = delete;
  AxisBlockRos& operator=(const AxisBlockRos&) = delete;

 protected:
  // Builds the block's next design off-cycle; throws DesignError to reject it.
  virtual void prepare(const AxisRuntimeDesign& design, std::size_t max_preview) = 0;
  // Makes the prepared design the one in force (realtime, at the switch cycle), blending from the
  // old one over `blend_cycles` (Crossfade).
  virtual void adopt(std::size_t blend_cycles) noexcept = 0;
  virtual const JoinCounters& joinCounters() const = 0;

  // Starts the subscriptions of the base; derived constructors call it last.
  void start();
  // Stops the diagnostics timer and waits for its work running elsewhere: the first destructor
  // that owns what diagnose() reads calls it (~AxisBlockRos too).
  void stopDiagnostics();
  // To be called when every input of `cycle` is there, before computing it: adopts a pending
  // design whose switch cycle has come. False when no design is in force yet (cycle not computed).
  bool beginCycle(std::uint64_t cycle);
  // Late detection: a paced input (one the cycle master's feedback drives, not a reference sent
  // ahead) that arrived and left its cycle waiting for another input starts the cycle's clock;
  // cycleDone() counts the cycle, and as late if that clock ran longer than late_after. A cycle
  // completed by its first paced input reads no clock. A reference held ahead for the next cycle
  // does not start the clock: it would make every PMFBC cycle late by about a period.
  void inputWaiting(std::uint64_t cycle);
  void cycleDone(std::uint64_t cycle);
  // The cycle master restarted after `last_cycle`: counted and logged; a pending design switches
  // at the new numbering's first cycle; restartPending() is true until takeRestart().
  void restartNumbering(std::uint64_t last_cycle);
  // The join took a new numbering from a run of cycles far from the last one computed, `cycle`
  // its first (CycleJoin: the master went on while an input stalled, or a far cycle had come
  // before the cell's): as a restart.
  void resyncNumbering(std::uint64_t cycle);
  // Logs an input refused for a cycle far from the one being computed (CycleJoin counts it).
  void refuseFar(const char* topic, std::uint64_t cycle, std::uint64_t computed);
  bool takeRestart() {
    const bool r = restart_pending_;
    restart_pending_ = false;
    return r;
  }
  // Values beyond these are absurd for a machine tool's axis (a sensor or a sender gone wrong):
  // rejected like non-finite ones.
  static constexpr double kMaxPosition = 1e3;  // [m]
  static constexpr double kMaxVelocity = 1e3;  // [m/s]
  // Counts a message rejected for a non-finite value, with a throttled log line naming the topic.
  void rejectInput(const char* topic, std::uint64_t cycle, const char* why);
  // True for a position / a velocity (and the command the drive applied) within the limits above;
  // otherwise the message is rejected (rejectInput) and false. `topic` is a C string: a
  // std::string parameter built one from the literal on every message, in the realtime window.
  bool acceptPosition(const char* topic, std::uint64_t cycle, double x);
  bool acceptVelocity(const char* topic, std::uint64_t cycle, double v);
  bool acceptFeedbackVelocities(const char* topic, std::uint64_t cycle, double v,
                                double applied_command);
  bool stateDue(std::uint64_t cycle) const { return decimation_ <= 1 || cycle % decimation_ == 0; }
  // Subscribes a per-cycle input (`topic` in nh_; inputLinks()).
  template <typename M>
  void subscribeInput(IntraSubscriber<M>& sub, const std::string& topic,
                      typename IntraSubscriber<M>::Callback callback) {
    sub.subscribe(nh_, topic, 100, std::move(callback), inputLinks(),
                  ros::TransportHints().tcpNoDelay());
  }

  ros::NodeHandle nh_;  // both with the block's callback queue (BlockDispatch)
  ros::NodeHandle pnh_;
  std::string block_;
  std::string axis_;
  double sample_time_ = 0.0;
  std::uint32_t design_id_ = 0;  // in force; 0 = none yet

 private:
  void onDesign(const CellDesignCoefficients::ConstPtr& msg, const std::string& publisher);
  // The block's own counters, written in its order.
  struct Counts {
    std::uint64_t done = 0, late = 0, invalid = 0, no_design = 0, rejected_designs = 0,
                  late_switches = 0, restarts = 0;
  };
  // What diagnose() reports, copied in the block's order (a posted work of ~100 ns): formatting and
  // publishing the report there took the block's queue for long enough that a cycle's input,
  // arriving meanwhile, was left to the timer's thread (SerialInlineQueue: a hand-off, ~20 of the
  // ~33 reports a block made in 33 s of realtime).
  struct Report {
    std::uint32_t design_id = 0;
    JoinCounters join;
    Counts counts;
    std::uint64_t handed_over = 0;
  };
  void takeCounters();
  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& stat);
  void acknowledge(std::uint32_t design_id, bool accepted, const std::string& reason);

  TransferFunction plant_{{0.0, 1.0}, {1.0}, 1.0};  // the axis's loop, as the controllers see it
  DesignLimits design_limits_;
  std::string designer_;      // the node whose designs are taken (resolved)
  ros::NodeHandle timer_nh_;  // the manager's queue, for the diagnostics timer
  ros::Subscriber design_sub_;
  ros::Publisher ack_pub_;
  diagnostic_updater::Updater updater_;
  ros::WallTimer diag_timer_;
  std::mutex report_mutex_;  // taken by takeCounters() in the block's order, diagnose() outside
  Report report_;
  double state_rate_ = 50.0;
  double late_after_ = 5e-4;
  std::uint64_t decimation_ = 1;
  bool pending_ = false;
  std::uint32_t pending_id_ = 0;
  std::uint64_t switch_cycle_ = 0;
  double pending_sample_time_ = 0.0;
  std::size_t pending_blend_ = 0;
  Counts counts_;
  bool restart_pending_ = false;
  std::vector<std::string> design_axes_;      // of the last design accepted, sorted
  std::uint64_t waiting_cycle_ = UINT64_MAX;  // whose clock runs (inputWaiting)
  double waiting_since_ = 0.0;                // monotonicNow() [s], not ros::WallTime: cheaper
};

// What the PMFBC block and the fused chain join per cycle: a reference on input 0 (in .position
// alone), the feedback on input 1.
struct ReferenceOrFeedback {
  double position = 0.0;         // the reference [m] or a(k) [m]
  double velocity = 0.0;         // v(k) [m/s]
  double applied_command = 0.0;  // e(k - 1) as the drive applied it [m/s]
};

// The input join of a block (cycle k complete when every input of k is there) and its output
// topic, with the start-up repeats and restarts of the cycle master handled alike for every block.
template <std::size_t Inputs, typename Value, typename Output>
class JoinedInputsRos : public AxisBlockRos {
 public:
  using AxisBlockRos::AxisBlockRos;
  // The diagnostics read join_ (joinCounters()): stopped before it goes.
  ~JoinedInputsRos() override { stopDiagnostics(); }

 protected:
  const JoinCounters& joinCounters() const override { return join_.counters(); }

  // Offers an input (join cycle numbering); true when its cycle is complete and to be computed.
  // A repeat of the cycle computed last is answered with the same output again: the bridge
  // publishes feedback(0) again at start-up until it is answered, and an output lost before its
  // subscriber had connected would otherwise stall the start.
  // An input for `first_cycle` (the cycle master's first) after more than kRestartAfter later
  // cycles were computed means the master restarted (a bridge nodelet loaded again): the join
  // forgets the old numbering and takeRestart() tells the derived class to reset the block's state
  // bumplessly. (Closer to the start, a first cycle again is a start-up repeat: answered below.)
  static constexpr std::uint64_t kRestartAfter = 64;
  // An input that waits for the others starts the cycle's late clock (inputWaiting), unless its
  // slot runs ahead (setAhead).
  bool offerInput(const char* topic, std::size_t slot, std::uint64_t cycle, const Value& value,
                  std::uint64_t first_cycle = 0) {
    const std::uint64_t resyncs = join_.counters().resyncs;
    const std::uint64_t computed = join_.cycle();
    JoinResult r = join_.offer(slot, cycle, value);
    if (r == JoinResult::kFar) {
      refuseFar(topic, cycle, computed);
      return false;
    }
    if (join_.counters().resyncs != resyncs) {
      resyncNumbering(cycle);
      ahead_.clear();  // inputs held of the old numbering
    }
    if (r == JoinResult::kWaiting && !ahead_slot_[slot]) inputWaiting(cycle);
    if (r == JoinResult::kStale && cycle == first_cycle &&
        join_.cycle() > first_cycle + kRestartAfter) {
      restartNumbering(join_.cycle());
      join_.restart();
      ahead_.clear();  // inputs held of the old numbering
      r = join_.offer(slot, cycle, value);
    }
    if (r == JoinResult::kStale && cycle == join_.cycle() && last_output_)
      output_pub_.publish(last_output_);
    return r == JoinResult::kComplete;
  }
  // Marks the input `slot` as one sent ahead of its cycle (the references): it starts no late
  // clock while it waits for the cycle's paced inputs.
  void setAhead(std::size_t slot) { ahead_slot_[slot] = true; }
  // For the one input of a block that runs ahead of the others (the references, the generator's
  // lead): true when it was kept, beyond the cycle its slot waits with (HeldAhead); after a cycle
  // is done, takeHeld(cycle + 1, &v) gives the one to offer next.
  bool holdAhead(std::size_t slot, std::uint64_t cycle, const Value& value) {
    return ahead_.hold(join_, slot, cycle, value);
  }
  bool takeHeld(std::uint64_t cycle, Value* value) { return ahead_.take(cycle, value); }
  // The message for the next output (message_pool.hpp: reused once its subscribers let it go).
  boost::shared_ptr<Output> newOutput() { return output_pool_.take(); }
  void publishOutput(const boost::shared_ptr<Output>& out) {
    last_output_ = out;
    output_pub_.publish(out);
  }

  IntraPublisher<Output> output_pub_;  // directly to the next block (or the bridge) in-process
  CycleJoin<Inputs, Value> join_;

 private:
  HeldAhead<Value> ahead_;
  std::array<bool, Inputs> ahead_slot_{};
  boost::shared_ptr<const Output> last_output_;
  MessagePool<Output> output_pool_;
};

// One block of the chain on its inputs: the block in force (cross-fading into a new design) and the
// prepared next one. Derived classes say how a design becomes a block.
template <typename Block, std::size_t Inputs, typename Value, typename Output>
class JoinedBlockRos : public JoinedInputsRos<Inputs, Value, Output> {
 public:
  using JoinedInputsRos<Inputs, Value, Output>::JoinedInputsRos;

 protected:
  // Off-cycle: the block for a design; throws DesignError to reject it.
  virtual Block make(const AxisRuntimeDesign& design, std::size_t max_preview) const = 0;

  void prepare(const AxisRuntimeDesign& design, std::size_t max_preview) override {
    next_ = make(design, max_preview);
  }
  void adopt(std::size_t blend_cycles) noexcept override {
    adoptInto(block_, *next_, blend_cycles);
  }

  std::optional<Crossfade<Block>> block_;
  std::optional<Block> next_;
};

}  // namespace pmfbc_motion
