#include "pmfbc_ros.hpp"

#include <cmath>

#include "block_states.hpp"

namespace pmfbc_motion {

PmfbcRos::PmfbcRos(ros::NodeHandle nh, ros::NodeHandle pnh) : JoinedBlockRos(nh, pnh, "pmfbc") {
  output_pub_ = IntraPublisher<AxisControl>(nh_, "control", kObserverQueue);
  state_pub_ = nh_.advertise<PmfbcState>("pmfbc/state", 100);
  subscribeInput<AxisReference>(reference_sub_, "reference_filtered",
                                [this](const AxisReference::ConstPtr& m) {
                                  const PmfbcInput r{m->position, 0.0, 0.0};
                                  if (acceptPosition("reference_filtered", m->cycle, m->position) &&
                                      !holdAhead(0, m->cycle, r))
                                    offer(0, m->cycle, r);
                                });
  subscribeInput<AxisFeedback>(feedback_sub_, "feedback", [this](const AxisFeedback::ConstPtr& m) {
    if (acceptPosition("feedback", m->cycle, m->position) &&
        acceptFeedbackVelocities("feedback", m->cycle, m->velocity, m->applied_command))
      offer(1, m->cycle, PmfbcInput{m->position, m->velocity, m->applied_command});
  });
  setAhead(0);  // the references come ahead of their cycle (the generator's lead)
  start();
}

FeedbackBlock PmfbcRos::make(const AxisRuntimeDesign& design, std::size_t /*max_preview*/) const {
  FeedbackBlock next(design.feedback, design.feedforward, design.friction);
  return next;
}

void PmfbcRos::offer(std::size_t slot, std::uint64_t cycle, const PmfbcInput& value) {
  if (!offerInput(slot == 0 ? "reference_filtered" : "feedback", slot, cycle, value)) return;
  if (!beginCycle(cycle)) return join_.restart();  // no design yet: a repeat of k may still come
  if (takeRestart()) block_->reset();              // at rest: no error history, no command
  const double rf = join_.value(0).position;
  const PmfbcInput& fb = join_.value(1);
  const double a = fb.position;
  auto out = newOutput();
  out->cycle = cycle;
  out->velocity = block_->step(rf, a) / sample_time_;
  out->feedback_velocity = fb.velocity;
  out->friction_velocity = block_->current().frictionPart() / sample_time_;
  out->applied_command = fb.applied_command;
  publishOutput(out);
  cycleDone(cycle);
  if (stateDue(cycle))
    publishObserved(state_pub_,
                    pmfbcState(cycle, design_id_, block_->current(), rf, a, out->velocity));
  PmfbcInput next;
  if (takeHeld(cycle + 1, &next)) offer(0, cycle + 1, next);
}

}  // namespace pmfbc_motion
