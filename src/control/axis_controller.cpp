#include "pmfbc_motion/control/axis_controller.hpp"

#include <sstream>

#include "pmfbc_motion/design/design_error.hpp"

namespace pmfbc_motion {
namespace {

void requireStable(const TransferFunction& tf, const char* what) {
  if (!tf.isStable()) {
    std::ostringstream msg;
    msg << what << " is not stable (max pole radius " << tf.maxPoleRadius() << ")";
    throw DesignError(msg.str());
  }
}

}  // namespace

AxisRuntimeDesign runtimeDesign(const AxisDesign& design) {
  AxisRuntimeDesign r;
  r.feedback = design.feedback;
  if (design.ddob) {
    r.ddob = true;
    r.q = design.ddob->q;
    r.nominal = design.ddob->nominal;
  }
  if (design.zpetc) {
    r.zpetc = true;
    r.preview = design.zpetc->preview;
    r.fir = design.zpetc->fir;
    r.causal = design.zpetc->causal;
  }
  return r;
}

AxisBlocks makeAxisBlocks(const AxisRuntimeDesign& design, std::size_t max_preview) {
  requireStable(design.feedback, "the feedback controller K");
  if (design.ddob) requireStable(design.q, "the DDOB filter Q");
  if (design.zpetc) requireStable(design.causal, "the ZPETC causal part");
  return AxisBlocks{design.zpetc
                        ? ZpetcBlock(max_preview, design.preview, design.fir, design.causal)
                        : ZpetcBlock(max_preview),
                    FeedbackBlock(design.feedback),
                    design.ddob ? DdobBlock(design.q, design.nominal) : DdobBlock()};
}

AxisController::AxisController(const AxisRuntimeDesign& design, std::size_t max_preview)
    : AxisController(makeAxisBlocks(design, max_preview), max_preview) {}

AxisController::AxisController(AxisBlocks blocks, std::size_t max_preview)
    : max_preview_(max_preview),
      zpetc_(std::move(blocks.zpetc)),
      feedback_(std::move(blocks.feedback)),
      ddob_(std::move(blocks.ddob)) {}

}  // namespace pmfbc_motion
