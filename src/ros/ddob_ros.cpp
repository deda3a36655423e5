#include "ddob_ros.hpp"

#include <cmath>

#include "block_states.hpp"

namespace pmfbc_motion {

DdobRos::DdobRos(ros::NodeHandle nh, ros::NodeHandle pnh) : JoinedBlockRos(nh, pnh, "ddob") {
  output_pub_ = IntraPublisher<AxisCommand>(nh_, "command", kObserverQueue);
  state_pub_ = nh_.advertise<DdobState>("ddob/state", 100);
  subscribeInput<AxisCommand>(control_sub_, "control", [this](const AxisCommand::ConstPtr& m) {
    if (acceptVelocity("control", m->cycle, m->velocity))
      offer(0, m->cycle, DdobInput{m->velocity, 0.0});
  });
  subscribeInput<AxisFeedback>(feedback_sub_, "feedback", [this](const AxisFeedback::ConstPtr& m) {
    if (acceptFeedbackVelocities("feedback", m->cycle, m->velocity, m->applied_command))
      offer(1, m->cycle, DdobInput{m->velocity, m->applied_command});
  });
  start();
}

DdobBlock DdobRos::make(const AxisRuntimeDesign& design, std::size_t /*max_preview*/) const {
  DdobBlock next = design.ddob ? DdobBlock(design.q, design.nominal) : DdobBlock();
  return next;
}

void DdobRos::offer(std::size_t slot, std::uint64_t cycle, const DdobInput& value) {
  if (!offerInput(slot, cycle, value)) return;
  if (!beginCycle(cycle)) return join_.restart();  // no design yet: a repeat of k may still come
  if (takeRestart()) block_->reset();              // no disturbance estimate, no signal history
  const double u = join_.value(0).velocity;
  const DdobInput& fb = join_.value(1);
  if (cycle > 0) block_->applied(fb.applied_command * sample_time_);  // e(k - 1) as applied
  auto out = newOutput();
  out->cycle = cycle;
  out->velocity = block_->step(u * sample_time_, fb.velocity * sample_time_) / sample_time_;
  publishOutput(out);
  cycleDone(cycle);
  if (stateDue(cycle))
    publishObserved(state_pub_, ddobState(cycle, design_id_, block_->current(), u, out->velocity,
                                          sample_time_));
}

}  // namespace pmfbc_motion
