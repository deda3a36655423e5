// Bumpless switch of a per-cycle block to a new design. The new block takes over the old one's
// signal history (initializeFrom), then for `cycles` cycles both run and the output moves linearly
// from the old block's to the new one's. A feedback gain that changes while the axis moves would
// otherwise step the command (for an FIR controller there is no state to absorb the difference).
// Every axis blends alike, so during the blend every axis still has the same loop gain
// w·L_new + (1 - w)·L_old. Block needs step(...), initializeFrom(const Block&) and applied(output).
// Realtime: step() and adopt() are noexcept and never allocate.
#pragma once

#include <cstddef>
#include <optional>
#include <utility>

namespace pmfbc_motion {

template <typename Block>
class Crossfade {
 public:
  explicit Crossfade(Block initial) : current_(std::move(initial)), previous_(current_) {}

  // Switches to `next`, which receives the retired block (to be dropped off-cycle).
  void adopt(Block& next, std::size_t cycles) noexcept {
    next.initializeFrom(current_);
    std::swap(previous_, current_);
    std::swap(current_, next);
    fade_length_ = cycles;
    fade_done_ = 0;
  }

  template <typename... Args>
  double step(Args... args) noexcept {
    const double y = current_.step(args...);
    if (fade_done_ >= fade_length_) return y;
    const double y_old = previous_.step(args...);
    ++fade_done_;
    const double w = static_cast<double>(fade_done_) / static_cast<double>(fade_length_ + 1);
    const double blended = w * y + (1.0 - w) * y_old;
    current_.applied(blended);  // a block that feeds back its own output must see the blend
    previous_.applied(blended);
    return blended;
  }

  // Tells both blocks what was really applied last cycle (see DdobBlock::applied).
  void applied(double output) noexcept {
    current_.applied(output);
    previous_.applied(output);
  }

  // Both blocks back to rest (Block::reset), any blend ended: after a restart of the cycle.
  void reset() noexcept {
    current_.reset();
    previous_.reset();
    fade_done_ = fade_length_;
  }

  Block& current() noexcept { return current_; }
  const Block& current() const noexcept { return current_; }

 private:
  Block current_;
  Block previous_;
  std::size_t fade_length_ = 0;
  std::size_t fade_done_ = 0;
};

// Makes `next` the block in force in `slot`: the first design simply becomes it (that one
// allocates: nothing runs yet), later ones cross-fade over `cycles` (and `next` gets the retired
// block).
template <typename Block>
void adoptInto(std::optional<Crossfade<Block>>& slot, Block& next, std::size_t cycles) {
  if (!slot) {
    slot.emplace(std::move(next));
  } else {
    slot->adopt(next, cycles);
  }
}

}  // namespace pmfbc_motion
