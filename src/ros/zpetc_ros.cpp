#include "zpetc_ros.hpp"

#include <cmath>

#include "block_states.hpp"
#include "pmfbc_motion/design/design_error.hpp"

namespace pmfbc_motion {

ZpetcRos::ZpetcRos(ros::NodeHandle nh, ros::NodeHandle pnh) : JoinedBlockRos(nh, pnh, "zpetc") {
  output_pub_ = IntraPublisher<AxisReference>(nh_, "reference_filtered", kObserverQueue);
  state_pub_ = nh_.advertise<ZpetcState>("zpetc/state", 100);
  reference_sub_ = nh_.subscribe("reference", 100, &ZpetcRos::onReference, this,
                                 ros::TransportHints().tcpNoDelay());
  start();
}

ZpetcBlock ZpetcRos::make(const AxisRuntimeDesign& design, std::size_t max_preview) const {
  // The block takes over the reference buffer of the one in force, indexed by max_preview.
  if (block_ && max_preview != block_->current().maxPreview())
    throw DesignError("max_preview " + std::to_string(max_preview) + " differs from the " +
                      std::to_string(block_->current().maxPreview()) + " in force");
  ZpetcBlock next = design.zpetc
                        ? ZpetcBlock(max_preview, design.preview, design.fir, design.causal)
                        : ZpetcBlock(max_preview);
  return next;
}

void ZpetcRos::onReference(const AxisReference::ConstPtr& msg) {
  if (!acceptPosition("reference", msg->cycle, msg->position)) return;
  const std::size_t max_preview =
      block_ ? block_->current().maxPreview() : (next_ ? next_->maxPreview() : 0);
  // Reference cycles start at max_preview (r(P) comes with feedback(0)).
  if (!offerInput("reference", 0, msg->cycle, msg->position, max_preview)) return;
  if (msg->cycle < max_preview)
    return rejectInput("reference", msg->cycle, "cycle is below max_preview");
  const std::uint64_t k = msg->cycle - max_preview;
  if (!beginCycle(k)) return join_.restart();  // no design yet: a repeat of k may still come
  if (takeRestart()) primed_ = false;          // at rest at the new first reference
  if (!primed_) {
    block_->current().prime(msg->position);
    primed_ = true;
  }
  auto out = newOutput();
  out->cycle = k;
  out->position = block_->step(msg->position);
  publishOutput(out);
  cycleDone(msg->cycle);
  if (stateDue(k))
    publishObserved(state_pub_, zpetcState(k, design_id_, block_->current(), out->position));
}

}  // namespace pmfbc_motion
