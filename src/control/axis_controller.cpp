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

// K may integrate (pid_ff's Igain): one pole at z = 1, every other inside the unit circle.
void requireStableOrIntegrating(const TransferFunction& tf, const char* what) {
  double radius = 0.0;
  int at_one = 0;
  for (const Complex& p : tf.poles()) {
    if (std::abs(p - 1.0) < 1e-9 && at_one++ == 0) continue;
    radius = std::max(radius, std::abs(p));
  }
  if (!(radius < 1.0)) {
    std::ostringstream msg;
    msg << what << " is not stable (max pole radius " << radius
        << (at_one > 0 ? " besides an integrator's at z = 1)" : ")");
    throw DesignError(msg.str());
  }
}

}  // namespace

AxisRuntimeDesign runtimeDesign(const AxisDesign& design) {
  AxisRuntimeDesign r;
  r.feedback = design.feedback;
  r.feedforward = design.feedforward;
  r.friction = design.friction;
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
  requireStableOrIntegrating(design.feedback, "the feedback controller K");
  requireStable(design.feedforward, "the feedforward F");
  if (design.friction) checkFrictionFeedforward(*design.friction);
  if (design.ddob) requireStable(design.q, "the DDOB filter Q");
  if (design.zpetc) requireStable(design.causal, "the ZPETC causal part");
  return AxisBlocks{design.zpetc
                        ? ZpetcBlock(max_preview, design.preview, design.fir, design.causal)
                        : ZpetcBlock(max_preview),
                    FeedbackBlock(design.feedback, design.feedforward, design.friction),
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
