#include "axis_chain_ros.hpp"

#include <utility>

#include "block_states.hpp"
#include "pmfbc_motion/design/design_error.hpp"

namespace pmfbc_motion {

AxisChainRos::AxisChainRos(ros::NodeHandle nh, ros::NodeHandle pnh)
    : JoinedInputsRos(nh, pnh, "chain") {
  output_pub_ = IntraPublisher<AxisCommand>(nh_, "command", kObserverQueue);
  signals_ = std::make_shared<ChainSignals>(
      nh_.advertise<AxisReference>("reference_filtered", kObserverQueue),
      nh_.advertise<AxisControl>("control", kObserverQueue));
  zpetc_state_pub_ = nh_.advertise<ZpetcState>("zpetc/state", 100);
  pmfbc_state_pub_ = nh_.advertise<PmfbcState>("pmfbc/state", 100);
  ddob_state_pub_ = nh_.advertise<DdobState>("ddob/state", 100);
  const ros::TransportHints hints = ros::TransportHints().tcpNoDelay();
  reference_sub_ = nh_.subscribe("reference", 100, &AxisChainRos::onReference, this, hints);
  subscribeInput<AxisFeedback>(feedback_sub_, "feedback",
                               [this](const AxisFeedback::ConstPtr& m) { onFeedback(m); });
  setAhead(0);  // the references come ahead of their cycle (the generator's lead)
  start();
}

void AxisChainRos::prepare(const AxisRuntimeDesign& design, std::size_t max_preview) {
  // The chain's reference buffer is indexed by max_preview: it stays what the first design set.
  if (controller_ && max_preview != controller_->maxPreview())
    throw DesignError("max_preview " + std::to_string(max_preview) + " differs from the " +
                      std::to_string(controller_->maxPreview()) + " in force");
  next_ = makeAxisBlocks(design, max_preview);
}

void AxisChainRos::adopt(std::size_t blend_cycles) noexcept {
  if (!controller_) {
    const std::size_t max_preview = next_->zpetc.maxPreview();
    controller_.emplace(std::move(*next_), max_preview);  // the first: nothing runs yet
  } else {
    controller_->adopt(*next_, blend_cycles);
  }
}

void AxisChainRos::onReference(const AxisReference::ConstPtr& msg) {
  if (!acceptPosition("reference", msg->cycle, msg->position)) return;
  if (!controller_) {
    beginCycle(msg->cycle);  // no design yet: counted and logged
    return;
  }
  const std::size_t max_preview = controller_->maxPreview();
  // Reference cycles start at max_preview (r(P) comes with feedback(0)).
  if (msg->cycle < max_preview)
    return rejectInput("reference", msg->cycle, "cycle is below max_preview");
  const std::uint64_t k = msg->cycle - max_preview;
  const ChainInput r{msg->position, 0.0, 0.0};
  if (!holdAhead(0, k, r)) offer(0, k, r);  // run up to the generator's lead ahead
}

void AxisChainRos::onFeedback(const AxisFeedback::ConstPtr& msg) {
  if (!acceptPosition("feedback", msg->cycle, msg->position) ||
      !acceptFeedbackVelocities("feedback", msg->cycle, msg->velocity, msg->applied_command))
    return;
  if (!controller_) {
    beginCycle(msg->cycle);
    return;
  }
  offer(1, msg->cycle, ChainInput{msg->position, msg->velocity, msg->applied_command});
}

void AxisChainRos::offer(std::size_t slot, std::uint64_t cycle, const ChainInput& value) {
  if (!offerInput(slot == 0 ? "reference" : "feedback", slot, cycle, value)) return;
  if (!beginCycle(cycle)) return join_.restart();
  if (takeRestart()) {  // at rest at the new first reference: no history, no estimate
    controller_->reset();
    primed_ = false;
  }
  const ChainInput& r = join_.value(0);
  const ChainInput& fb = join_.value(1);
  if (!primed_) {
    controller_->prime(r.position);
    primed_ = true;
  }
  const double ts = sample_time_;
  if (cycle > 0) controller_->applied(fb.applied_command * ts);  // e(k - 1) as applied
  const AxisStep s = controller_->stepTraced(r.position, fb.position, fb.velocity * ts);
  auto out = newOutput();
  out->cycle = cycle;
  out->velocity = s.command / ts;
  publishOutput(out);
  cycleDone(cycle);
  publishObservers(cycle, s, fb);
  ChainInput next;
  if (takeHeld(cycle + 1, &next)) offer(0, cycle + 1, next);
}

// The intermediate signals the block nodelets publish, for rostopic, rosbag and the tests, the
// states decimated; after the cycle's commands are taken (publishObserved: roscpp returns at once
// from a topic nobody listens to).
void AxisChainRos::publishObservers(std::uint64_t cycle, const AxisStep& s,
                                    const ChainInput& feedback) {
  const double ts = sample_time_;
  ChainSignals::publishLater(signals_, cycle, s.reference_filtered, s.control / ts, feedback);
  if (!stateDue(cycle)) return;
  publishObserved(zpetc_state_pub_,
                  zpetcState(cycle, design_id_, controller_->zpetc(), s.reference_filtered));
  publishObserved(pmfbc_state_pub_,
                  pmfbcState(cycle, design_id_, controller_->feedback(), s.reference_filtered,
                             feedback.position, s.control / ts));
  publishObserved(ddob_state_pub_, ddobState(cycle, design_id_, controller_->ddob(), s.control / ts,
                                             s.command / ts, ts));
}

void ChainSignals::publishLater(const std::shared_ptr<ChainSignals>& self, std::uint64_t cycle,
                                double reference_filtered, double control,
                                const ChainInput& feedback) {
  bool earlier = false;
  Values previous;
  {
    std::lock_guard<std::mutex> lock(self->mutex_);
    earlier = std::exchange(self->pending_, true);
    previous = std::exchange(self->values_, Values{cycle, reference_filtered, control, feedback});
  }
  if (earlier) self->publish(previous);
  DeferObservers::later(self, &ChainSignals::publishPending);
}

void ChainSignals::publishPending(void* p) {
  auto* self = static_cast<ChainSignals*>(p);
  Values v;
  {
    std::lock_guard<std::mutex> lock(self->mutex_);
    if (!std::exchange(self->pending_, false)) return;  // published already, before a later one
    v = self->values_;
  }
  self->publish(v);
}

void ChainSignals::publish(const Values& v) const {
  auto rf = boost::make_shared<AxisReference>();
  rf->cycle = v.cycle;
  rf->position = v.reference_filtered;
  reference_filtered_pub_.publish(rf);
  auto u = boost::make_shared<AxisControl>();
  u->cycle = v.cycle;
  u->velocity = v.control;
  u->feedback_velocity = v.feedback.velocity;
  u->applied_command = v.feedback.applied_command;
  control_pub_.publish(u);
}

}  // namespace pmfbc_motion
