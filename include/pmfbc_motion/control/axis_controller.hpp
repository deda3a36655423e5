// One axis's whole controller, ZPETC -> feedback -> DDOB, in one object: the reference the nodelets
// must reproduce sample for sample, and what a single-threaded deployment would run.
//   r_f(k) = ZPETC(r(k + max_preview)),  u(k) = K·(r_f(k) - a(k)) + F·r_f(k),
//   e(k) = DDOB(u(k), v(k))
// (F: the pid_ff baseline's feedforward, zero for the paper's cases; u also carries the friction
// feedforward T·f(Δr_f / T) where a design has one, design/friction_ff.hpp)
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
  TransferFunction feedback{{0.0}, {1.0}, 1.0};     // K
  TransferFunction feedforward{{0.0}, {1.0}, 1.0};  // F
  bool ddob = false;
  TransferFunction q{{1.0}, {1.0}, 1.0};             // DDOB Q
  TransferFunction nominal{{0.0, 1.0}, {1.0}, 1.0};  // DDOB N_n / D_n
  bool zpetc = false;
  std::size_t preview = 0;
  Polynomial fir{1.0};
  TransferFunction causal{{1.0}, {1.0}, 1.0};   // ZPETC A / B^a
  std::optional<FrictionFeedforward> friction;  // added by the feedback block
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

// What one step of an axis computed, per sample [m]: r_f(k), u(k) and the command e(k).
struct AxisStep {
  double reference_filtered = 0.0;
  double control = 0.0;
  double command = 0.0;
};

class AxisController {
 public:
  AxisController(const AxisRuntimeDesign& design, std::size_t max_preview);
  // From blocks made off-cycle by makeAxisBlocks() (the fused chain nodelet's first design).
  AxisController(AxisBlocks blocks, std::size_t max_preview);

  double step(double reference_ahead, double position, double velocity_per_sample) noexcept {
    return stepTraced(reference_ahead, position, velocity_per_sample).command;
  }
  AxisStep stepTraced(double reference_ahead, double position,
                      double velocity_per_sample) noexcept {
    AxisStep s;
    s.reference_filtered = zpetc_.step(reference_ahead);
    s.control = feedback_.step(s.reference_filtered, position);
    s.command = ddob_.step(s.control, velocity_per_sample, feedback_.current().frictionPart());
    return s;
  }
  void prime(double reference) noexcept { zpetc_.current().prime(reference); }
  // The command the drive really applied last cycle (a halt, a saturation): the DDOB's N_n·e must
  // see it (DdobBlock::applied).
  void applied(double command) noexcept { ddob_.applied(command); }
  // The cycle restarted: feedback and DDOB back to rest (no error history, no disturbance
  // estimate); prime() the ZPETC at the new first reference.
  void reset() noexcept {
    feedback_.reset();
    ddob_.reset();
  }
  // Realtime: switches to blocks from makeAxisBlocks(), blending over `blend_cycles` (Crossfade);
  // `next` receives the retired blocks.
  void adopt(AxisBlocks& next, std::size_t blend_cycles) noexcept {
    zpetc_.adopt(next.zpetc, blend_cycles);
    feedback_.adopt(next.feedback, blend_cycles);
    ddob_.adopt(next.ddob, blend_cycles);
  }
  std::size_t maxPreview() const noexcept { return max_preview_; }
  const ZpetcBlock& zpetc() const noexcept { return zpetc_.current(); }
  const FeedbackBlock& feedback() const noexcept { return feedback_.current(); }
  const DdobBlock& ddob() const noexcept { return ddob_.current(); }

 private:
  std::size_t max_preview_;
  Crossfade<ZpetcBlock> zpetc_;
  Crossfade<FeedbackBlock> feedback_;
  Crossfade<DdobBlock> ddob_;
};

}  // namespace pmfbc_motion
