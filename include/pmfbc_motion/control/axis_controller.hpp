// One axis's whole controller, ZPETC -> feedback -> DDOB, in one object: the reference the nodelets
// must reproduce sample for sample, and what a single-threaded deployment would run.
//   r_f(k) = ZPETC(r(k + max_preview)),  u(k) = K·(r_f(k) - a(k)),  e(k) = DDOB(u(k), v(k))
// Positions in m; v, u, e per sample [m] (DESIGN.md). Non-realtime: construction and
// makeAxisBlocks(); realtime: step() and adopt().
#pragma once

#include "pmfbc_motion/control/crossfade.hpp"
#include "pmfbc_motion/control/ddob_block.hpp"
#include "pmfbc_motion/control/feedback_block.hpp"
#include "pmfbc_motion/control/zpetc_block.hpp"
#include "pmfbc_motion/design/cell_designer.hpp"

namespace pmfbc_motion {

// What the per-cycle blocks of one axis take from a design: the form a design travels in (the
// /cell/design message carries exactly these coefficients).
struct AxisRuntimeDesign {
  TransferFunction feedback{{0.0}, {1.0}, 1.0};  // K
  bool ddob = false;
  TransferFunction q{{1.0}, {1.0}, 1.0};             // DDOB Q
  TransferFunction nominal{{0.0, 1.0}, {1.0}, 1.0};  // DDOB N_n / D_n
  bool zpetc = false;
  std::size_t preview = 0;
  Polynomial fir{1.0};
  TransferFunction causal{{1.0}, {1.0}, 1.0};  // ZPETC A / B^a
};

AxisRuntimeDesign runtimeDesign(const AxisDesign& design);

struct AxisBlocks {
  ZpetcBlock zpetc;
  FeedbackBlock feedback;
  DdobBlock ddob;
};

// The blocks of one axis's design (ZPETC and DDOB disabled where the design has none). Throws
// DesignError (e.g. a preview above max_preview, a filter that is not stable).
AxisBlocks makeAxisBlocks(const AxisRuntimeDesign& design, std::size_t max_preview);

class AxisController {
 public:
  AxisController(const AxisRuntimeDesign& design, std::size_t max_preview);

  double step(double reference_ahead, double position, double velocity_per_sample) noexcept {
    const double rf = zpetc_.step(reference_ahead);
    const double u = feedback_.step(rf, position);
    return ddob_.step(u, velocity_per_sample);
  }
  void prime(double reference) noexcept { zpetc_.current().prime(reference); }
  // Realtime: switches to blocks from makeAxisBlocks(), blending over `blend_cycles` (Crossfade);
  // `next` receives the retired blocks.
  void adopt(AxisBlocks& next, std::size_t blend_cycles) noexcept {
    zpetc_.adopt(next.zpetc, blend_cycles);
    feedback_.adopt(next.feedback, blend_cycles);
    ddob_.adopt(next.ddob, blend_cycles);
  }
  std::size_t maxPreview() const noexcept { return max_preview_; }
  const DdobBlock& ddob() const noexcept { return ddob_.current(); }

 private:
  AxisController(AxisBlocks blocks, std::size_t max_preview);

  std::size_t max_preview_;
  Crossfade<ZpetcBlock> zpetc_;
  Crossfade<FeedbackBlock> feedback_;
  Crossfade<DdobBlock> ddob_;
};

}  // namespace pmfbc_motion
