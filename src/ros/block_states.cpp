#include "block_states.hpp"

#include <boost/make_shared.hpp>

namespace pmfbc_motion {

ZpetcState::Ptr zpetcState(std::uint64_t cycle, std::uint32_t design_id, const ZpetcBlock& zpetc,
                           double reference_filtered) {
  auto s = boost::make_shared<ZpetcState>();
  s->cycle = cycle;
  s->design_id = design_id;
  s->enabled = zpetc.enabled();
  s->preview = static_cast<std::uint32_t>(zpetc.preview());
  s->max_preview = static_cast<std::uint32_t>(zpetc.maxPreview());
  s->reference = zpetc.delayedReference();
  s->reference_filtered = reference_filtered;
  return s;
}

PmfbcState::Ptr pmfbcState(std::uint64_t cycle, std::uint32_t design_id,
                           const FeedbackBlock& feedback, double reference_filtered,
                           double position, double control) {
  auto s = boost::make_shared<PmfbcState>();
  s->cycle = cycle;
  s->design_id = design_id;
  s->reference_filtered = reference_filtered;
  s->position = position;
  s->error = feedback.error();
  s->control = control;
  return s;
}

DdobState::Ptr ddobState(std::uint64_t cycle, std::uint32_t design_id, const DdobBlock& ddob,
                         double control, double command, double sample_time) {
  auto s = boost::make_shared<DdobState>();
  s->cycle = cycle;
  s->design_id = design_id;
  s->enabled = ddob.enabled();
  s->control = control;
  s->command = command;
  s->disturbance_estimate = ddob.estimate() / sample_time;
  return s;
}

}  // namespace pmfbc_motion
