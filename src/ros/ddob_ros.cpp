#include "ddob_ros.hpp"

#include <cmath>

#include "block_states.hpp"

namespace pmfbc_motion {

DdobRos::DdobRos(ros::NodeHandle nh, ros::NodeHandle pnh) : JoinedBlockRos(nh, pnh, "ddob") {
  output_pub_ = IntraPublisher<AxisCommand>(nh_, "command", kObserverQueue);
  state_pub_ = nh_.advertise<DdobState>("ddob/state", 100);
  subscribeInput<AxisControl>(control_sub_, "control", [this](const AxisControl::ConstPtr& m) {
    if (acceptVelocity("control", m->cycle, m->velocity) &&
        acceptVelocity("control", m->cycle, m->friction_velocity) &&
        acceptFeedbackVelocities("control", m->cycle, m->feedback_velocity, m->applied_command))
      offer(m->cycle,
            DdobInput{m->velocity, m->feedback_velocity, m->applied_command, m->friction_velocity});
  });
  start();
}

DdobBlock DdobRos::make(const AxisRuntimeDesign& design, std::size_t /*max_preview*/) const {
  DdobBlock next = design.ddob ? DdobBlock(design.q, design.nominal) : DdobBlock();
  return next;
}

void DdobRos::offer(std::uint64_t cycle, const DdobInput& value) {
  if (!offerInput("control", 0, cycle, value)) return;
  if (!beginCycle(cycle)) return join_.restart();  // no design yet: a repeat of k may still come
  if (takeRestart()) block_->reset();              // no disturbance estimate, no signal history
  const DdobInput& in = join_.value(0);
  const double u = in.control;
  if (cycle > 0) block_->applied(in.applied_command * sample_time_);  // e(k - 1) as applied
  auto out = newOutput();
  out->cycle = cycle;
  out->velocity = block_->step(u * sample_time_, in.feedback_velocity * sample_time_,
                               in.friction * sample_time_) /
                  sample_time_;
  publishOutput(out);
  cycleDone(cycle);
  if (stateDue(cycle))
    publishObserved(state_pub_, ddobState(cycle, design_id_, block_->current(), u, out->velocity,
                                          sample_time_));
}

}  // namespace pmfbc_motion
