// Joins N inputs by cycle index (DESIGN.md, The cycle): a block computes cycle k only when every
// input for cycle k is there, never by arrival order. Per input, a message for a cycle already
// computed is stale, one for a cycle already waiting is a duplicate, one older than the cycle
// waiting on that input is out of order; all three are counted and dropped. A cycle that can no
// longer complete (another input has moved past it) is dropped and counted as missed.
//
// A cycle number far from the last one computed (more than kMaxDistance either way; before any,
// far ahead of what another input waits with) is refused: far ahead, it would move the join to
// where no real input follows (far); far behind, it is stale. Only a run of kResyncAfter
// consecutive far cycles on one input is taken, as a new numbering (resync; the block resets its
// state): the cycle master went on while this input stalled (a block whose other input stopped
// for a while), or the join had taken a far cycle before any real one. One message from a sender
// gone wrong (another process, 2^64 - 1) therefore never moves the join.
// Realtime: offer() is noexcept and never allocates.
#pragma once

#include <array>
#include <cstdint>

namespace pmfbc_motion {

struct JoinCounters {
  std::uint64_t joined = 0;
  std::uint64_t stale = 0;
  std::uint64_t duplicate = 0;
  std::uint64_t out_of_order = 0;
  std::uint64_t missed = 0;
  std::uint64_t far = 0;      // refused: a cycle far from the one being computed
  std::uint64_t resyncs = 0;  // new numberings taken from runs of far inputs
  std::uint64_t dropped() const { return stale + duplicate + out_of_order + missed + far; }
};

enum class JoinResult { kWaiting, kComplete, kStale, kDuplicate, kOutOfOrder, kFar };

// One input's far cycles (CycleJoin's rule, and the observers' that follow the cycle master: the
// trajectory generator, the contour monitor).
class FarCycles {
 public:
  // One second at a 1 ms period: far beyond every lead of the cell (the references' preview and
  // lead, the held inputs), while a cycle master's numbering moves by one per cycle.
  static constexpr std::uint64_t kMaxDistance = 1000;
  static constexpr std::uint64_t kResyncAfter = 16;

  static bool far(std::uint64_t from, std::uint64_t cycle) noexcept {
    return cycle > from ? cycle - from > kMaxDistance : from - cycle > kMaxDistance;
  }
  // A far `cycle`: true when it makes kResyncAfter consecutive far cycles (take it, a new
  // numbering), false while it does not (refuse it).
  bool resyncs(std::uint64_t cycle) noexcept {
    run_ = run_ > 0 && cycle == last_ + 1 ? run_ + 1 : 1;
    last_ = cycle;
    if (run_ < kResyncAfter) return false;
    run_ = 0;
    return true;
  }
  // A cycle that is not far: the run is broken.
  void near() noexcept { run_ = 0; }

 private:
  std::uint64_t last_ = 0;
  std::uint64_t run_ = 0;
};

template <std::size_t N, typename Value>
class CycleJoin {
 public:
  static constexpr std::uint64_t kMaxDistance = FarCycles::kMaxDistance;
  static constexpr std::uint64_t kResyncAfter = FarCycles::kResyncAfter;

  // Offers input `slot` for `cycle`. kComplete means every input for `cycle` is there: read them
  // with value(i) and the cycle with cycle().
  JoinResult offer(std::size_t slot, std::uint64_t cycle, const Value& v) noexcept {
    if (have_done_) {
      if (FarCycles::far(last_done_, cycle)) {
        if (!far_[slot].resyncs(cycle)) {
          if (cycle > last_done_) {
            ++counters_.far;
            return JoinResult::kFar;
          }
          ++counters_.stale;
          return JoinResult::kStale;
        }
        restart();  // a new numbering: this input is its first
        ++counters_.resyncs;
      } else {
        far_[slot].near();
        if (cycle <= last_done_) {
          ++counters_.stale;
          return JoinResult::kStale;
        }
      }
    }
    // An input waiting far ahead of this one (before any cycle was computed) is a far cycle.
    for (Slot& other : slots_) {
      if (other.pending && other.cycle > cycle && other.cycle - cycle > kMaxDistance) {
        other.pending = false;
        ++counters_.far;
      }
    }
    Slot& s = slots_[slot];
    if (s.pending) {
      if (cycle == s.cycle) {
        ++counters_.duplicate;
        return JoinResult::kDuplicate;
      }
      if (cycle < s.cycle) {
        ++counters_.out_of_order;
        return JoinResult::kOutOfOrder;
      }
    }
    for (const Slot& other : slots_) {
      if (other.pending && other.cycle > cycle) {  // another input is already past this cycle
        s.pending = false;
        ++counters_.missed;
        return JoinResult::kWaiting;
      }
    }
    s = Slot{true, cycle, v};
    // Cycles waiting on other inputs that are older than this one can never complete.
    bool complete = true;
    for (Slot& other : slots_) {
      if (!other.pending) {
        complete = false;
      } else if (other.cycle < cycle) {
        other.pending = false;
        ++counters_.missed;
        complete = false;
      } else if (other.cycle != cycle) {
        complete = false;
      }
    }
    if (!complete) return JoinResult::kWaiting;
    for (Slot& other : slots_) other.pending = false;
    have_done_ = true;
    last_done_ = cycle;
    ++counters_.joined;
    return JoinResult::kComplete;
  }

  const Value& value(std::size_t slot) const noexcept { return slots_[slot].value; }
  // The cycle input `slot` holds while it waits for the others (false: it holds none).
  bool waiting(std::size_t slot, std::uint64_t* cycle) const noexcept {
    *cycle = slots_[slot].cycle;
    return slots_[slot].pending;
  }
  std::uint64_t cycle() const noexcept { return last_done_; }
  const JoinCounters& counters() const noexcept { return counters_; }
  // Forgets the cycle numbering (a restarted cycle master), keeping the counters.
  void restart() noexcept {
    for (Slot& s : slots_) s.pending = false;
    for (FarCycles& f : far_) f.near();
    have_done_ = false;
  }

 private:
  struct Slot {
    bool pending = false;
    std::uint64_t cycle = 0;
    Value value{};
  };
  std::array<Slot, N> slots_{};
  std::array<FarCycles, N> far_{};
  bool have_done_ = false;
  std::uint64_t last_done_ = 0;
  JoinCounters counters_;
};

// An input that runs ahead of the others (references, sent `lead` cycles early) would displace the
// one its slot still waits with: CycleJoin holds one input per slot, so that cycle could then never
// complete. HeldAhead keeps such an input, up to kCycles cycles ahead, until the cycle before it is
// done, for the block to offer then (take()).
template <typename Value, std::size_t kCycles = 16>
class HeldAhead {
 public:
  // True when `cycle` was kept: input `slot` of `join` waits with an earlier cycle, less than
  // kCycles before it. Otherwise the input is for the join now.
  template <std::size_t N>
  bool hold(const CycleJoin<N, Value>& join, std::size_t slot, std::uint64_t cycle,
            const Value& v) noexcept {
    std::uint64_t waiting = 0;
    if (!join.waiting(slot, &waiting) || cycle <= waiting || cycle >= waiting + kCycles)
      return false;
    slots_[cycle % kCycles] = Slot{true, cycle, v};
    return true;
  }
  // The input kept for `cycle`, now to be offered (false: none).
  bool take(std::uint64_t cycle, Value* v) noexcept {
    Slot& s = slots_[cycle % kCycles];
    if (!s.held || s.cycle != cycle) return false;
    s.held = false;
    *v = s.value;
    return true;
  }
  // Forgets every kept input (a restarted cycle master: they are of the old numbering).
  void clear() noexcept {
    for (Slot& s : slots_) s.held = false;
  }

 private:
  struct Slot {
    bool held = false;
    std::uint64_t cycle = 0;
    Value value{};
  };
  std::array<Slot, kCycles> slots_{};
};

}  // namespace pmfbc_motion
