// Joins N inputs by cycle index (DESIGN.md, The cycle): a block computes cycle k only when every
// input for cycle k is there, never by arrival order. Per input, a message for a cycle already
// computed is stale, one for a cycle already waiting is a duplicate, one older than the cycle
// waiting on that input is out of order; all three are counted and dropped. A cycle that can no
// longer complete (another input has moved past it) is dropped and counted as missed.
//
// A cycle number far from the cycle being computed (more than kMaxDistance ahead of the last one
// computed, or, before any, far ahead of what another input waits with) comes from a sender gone
// wrong, not from the cycle master: it is refused (far), so that one such message cannot move the
// join where no real input follows it. A run of kResyncAfter consecutive cycles, each far behind
// the last one computed, on one input is a new numbering (the join had taken a far cycle before
// any real one): the join starts again with it (resync; the block resets its state).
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

template <std::size_t N, typename Value>
class CycleJoin {
 public:
  // One second at a 1 ms period: far beyond every lead of the cell (the references' preview and
  // lead, the held inputs), and a cycle master's numbering moves by one per cycle.
  static constexpr std::uint64_t kMaxDistance = 1000;
  static constexpr std::uint64_t kResyncAfter = 16;

  // Offers input `slot` for `cycle`. kComplete means every input for `cycle` is there: read them
  // with value(i) and the cycle with cycle().
  JoinResult offer(std::size_t slot, std::uint64_t cycle, const Value& v) noexcept {
    if (have_done_ && cycle > last_done_ && cycle - last_done_ > kMaxDistance) {
      ++counters_.far;
      return JoinResult::kFar;
    }
    if (have_done_ && cycle <= last_done_) {
      if (!farBehind(slot, cycle)) {
        ++counters_.stale;
        return JoinResult::kStale;
      }
      restart();  // a new numbering: this input is its first
      ++counters_.resyncs;
    } else {
      runs_[slot].length = 0;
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
    for (Run& r : runs_) r.length = 0;
    have_done_ = false;
  }

 private:
  struct Slot {
    bool pending = false;
    std::uint64_t cycle = 0;
    Value value{};
  };
  // Consecutive cycles far behind the last one computed, on one input.
  struct Run {
    std::uint64_t last = 0;
    std::uint64_t length = 0;
  };
  // `cycle` (<= last_done_) extends its input's run of far-behind cycles to kResyncAfter.
  bool farBehind(std::size_t slot, std::uint64_t cycle) noexcept {
    Run& r = runs_[slot];
    if (last_done_ - cycle <= kMaxDistance) {
      r.length = 0;
      return false;
    }
    r.length = r.length > 0 && cycle == r.last + 1 ? r.length + 1 : 1;
    r.last = cycle;
    return r.length >= kResyncAfter;
  }
  std::array<Slot, N> slots_{};
  std::array<Run, N> runs_{};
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
