#include "pmfbc_ros.hpp"

#include <pmfbc_motion/AxisCommand.h>
#include <cmath>

#include "block_states.hpp"

namespace pmfbc_motion {

PmfbcRos::PmfbcRos(ros::NodeHandle nh, ros::NodeHandle pnh) : JoinedBlockRos(nh, pnh, "pmfbc") {
  output_pub_ = IntraPublisher<AxisCommand>(nh_, "control", kObserverQueue);
  state_pub_ = nh_.advertise<PmfbcState>("pmfbc/state", 100);
  subscribeInput<AxisReference>(reference_sub_, "reference_filtered",
                                [this](const AxisReference::ConstPtr& m) {
                                  if (acceptPosition("reference_filtered", m->cycle, m->position) &&
                                      !holdAhead(0, m->cycle, m->position))
                                    offer(0, m->cycle, m->position);
                                });
  subscribeInput<AxisFeedback>(feedback_sub_, "feedback", [this](const AxisFeedback::ConstPtr& m) {
    if (acceptPosition("feedback", m->cycle, m->position)) offer(1, m->cycle, m->position);
  });
  setAhead(0);  // the references come ahead of their cycle (the generator's lead)
  start();
}

FeedbackBlock PmfbcRos::make(const AxisRuntimeDesign& design, std::size_t /*max_preview*/) const {
  FeedbackBlock next(design.feedback);
  return next;
}

void PmfbcRos::offer(std::size_t slot, std::uint64_t cycle, double value) {
  if (!offerInput(slot, cycle, value)) return;
  if (!beginCycle(cycle)) return join_.restart();  // no design yet: a repeat of k may still come
  if (takeRestart()) block_->reset();              // at rest: no error history, no command
  const double rf = join_.value(0);
  const double a = join_.value(1);
  auto out = newOutput();
  out->cycle = cycle;
  out->velocity = block_->step(rf, a) / sample_time_;
  publishOutput(out);
  cycleDone(cycle);
  if (stateDue(cycle))
    publishObserved(state_pub_,
                    pmfbcState(cycle, design_id_, block_->current(), rf, a, out->velocity));
  double next = 0.0;
  if (takeHeld(cycle + 1, &next)) offer(0, cycle + 1, next);
}

}  // namespace pmfbc_motion
