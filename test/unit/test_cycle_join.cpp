#include <gtest/gtest.h>

#include "pmfbc_motion/control/cycle_join.hpp"

namespace pmfbc_motion {
namespace {

TEST(CycleJoin, CompletesOnlyWhenEveryInputOfTheCycleIsThere) {
  CycleJoin<2, double> j;
  EXPECT_EQ(j.offer(0, 5, 1.0), JoinResult::kWaiting);
  EXPECT_EQ(j.offer(1, 5, 2.0), JoinResult::kComplete);
  EXPECT_EQ(j.cycle(), 5u);
  EXPECT_EQ(j.value(0), 1.0);
  EXPECT_EQ(j.value(1), 2.0);
  // Arrival order does not matter.
  EXPECT_EQ(j.offer(1, 6, 4.0), JoinResult::kWaiting);
  EXPECT_EQ(j.offer(0, 6, 3.0), JoinResult::kComplete);
  EXPECT_EQ(j.value(0), 3.0);
  EXPECT_EQ(j.counters().joined, 2u);
  EXPECT_EQ(j.counters().dropped(), 0u);
}

TEST(CycleJoin, CountsAndDropsStaleDuplicateOutOfOrderAndMissed) {
  CycleJoin<2, double> j;
  j.offer(0, 10, 1.0);
  j.offer(1, 10, 1.0);
  EXPECT_EQ(j.offer(0, 10, 9.0), JoinResult::kStale);
  EXPECT_EQ(j.offer(0, 3, 9.0), JoinResult::kStale);
  EXPECT_EQ(j.offer(0, 12, 1.0), JoinResult::kWaiting);
  EXPECT_EQ(j.offer(0, 12, 7.0), JoinResult::kDuplicate);
  EXPECT_EQ(j.offer(0, 11, 7.0), JoinResult::kOutOfOrder);
  // Input 1 skips 12: cycle 12 can never complete and is missed; 13 waits for input 0.
  EXPECT_EQ(j.offer(1, 13, 2.0), JoinResult::kWaiting);
  EXPECT_EQ(j.counters().missed, 1u);
  // A late 12 on input 1 is hopeless (input 1 is at 13), and is dropped.
  EXPECT_EQ(j.offer(0, 13, 5.0), JoinResult::kComplete);
  EXPECT_EQ(j.value(0), 5.0) << "the duplicate's 7.0 was never mixed into a cycle";
  EXPECT_EQ(j.offer(1, 12, 2.0), JoinResult::kStale);
  EXPECT_EQ(j.counters().stale, 3u);
  EXPECT_EQ(j.counters().duplicate, 1u);
  EXPECT_EQ(j.counters().out_of_order, 1u);
  EXPECT_EQ(j.counters().joined, 2u);
}

TEST(CycleJoin, AnInputBehindAnotherIsMissedNotKept) {
  CycleJoin<2, double> j;
  j.offer(0, 20, 1.0);
  EXPECT_EQ(j.offer(1, 19, 1.0), JoinResult::kWaiting);
  EXPECT_EQ(j.counters().missed, 1u);
  EXPECT_EQ(j.offer(1, 20, 2.0), JoinResult::kComplete);
}

// What the fused chain reads to hold a reference that runs ahead: the cycle an input waits with.
TEST(CycleJoin, TellsTheCycleAnInputWaitsWith) {
  CycleJoin<2, double> j;
  std::uint64_t cycle = 99;
  EXPECT_FALSE(j.waiting(0, &cycle));
  EXPECT_EQ(j.offer(0, 4, 1.0), JoinResult::kWaiting);
  ASSERT_TRUE(j.waiting(0, &cycle));
  EXPECT_EQ(cycle, 4u);
  EXPECT_FALSE(j.waiting(1, &cycle));
  EXPECT_EQ(j.offer(1, 4, 2.0), JoinResult::kComplete);
  EXPECT_FALSE(j.waiting(0, &cycle)) << "a completed cycle holds nothing";
}

TEST(HeldAhead, KeepsAnInputThatWouldDisplaceTheOneItsSlotWaitsWith) {
  CycleJoin<2, double> j;
  HeldAhead<double, 4> ahead;
  EXPECT_FALSE(ahead.hold(j, 0, 5, 1.0)) << "nothing waits on the slot: for the join";
  EXPECT_EQ(j.offer(0, 5, 1.0), JoinResult::kWaiting);
  EXPECT_FALSE(ahead.hold(j, 0, 5, 1.0)) << "the same cycle: the join counts the duplicate";
  EXPECT_TRUE(ahead.hold(j, 0, 6, 2.0));
  EXPECT_TRUE(ahead.hold(j, 0, 8, 4.0));
  EXPECT_FALSE(ahead.hold(j, 0, 9, 5.0)) << "beyond kCycles ahead: for the join";
  EXPECT_FALSE(ahead.hold(j, 1, 6, 2.0)) << "the other slot waits with nothing";
  EXPECT_EQ(j.offer(1, 5, 0.5), JoinResult::kComplete) << "cycle 5 was not displaced";
  double v = 0.0;
  EXPECT_FALSE(ahead.take(7, &v));
  ASSERT_TRUE(ahead.take(6, &v));
  EXPECT_EQ(v, 2.0);
  EXPECT_FALSE(ahead.take(6, &v)) << "taken once";
  ahead.clear();
  EXPECT_FALSE(ahead.take(8, &v)) << "cleared";
}

TEST(HeldAhead, WithoutItTheCycleWaitedForIsMissed) {
  CycleJoin<2, double> j;
  EXPECT_EQ(j.offer(0, 5, 1.0), JoinResult::kWaiting);
  EXPECT_EQ(j.offer(0, 6, 2.0), JoinResult::kWaiting);  // displaces cycle 5's input
  EXPECT_EQ(j.offer(1, 5, 0.5), JoinResult::kWaiting) << "cycle 5 can no longer complete";
  EXPECT_EQ(j.counters().missed, 1u);
}

TEST(CycleJoin, RestartAcceptsANewNumbering) {
  CycleJoin<1, int> j;
  EXPECT_EQ(j.offer(0, 100, 1), JoinResult::kComplete);
  EXPECT_EQ(j.offer(0, 0, 1), JoinResult::kStale);
  j.restart();
  EXPECT_EQ(j.offer(0, 0, 2), JoinResult::kComplete);
  EXPECT_EQ(j.counters().joined, 2u);
}

// One message with an absurd cycle (another process's, 2^64 - 1 or 10^6 ahead) must not move the
// join to where no real input follows it.
TEST(CycleJoin, RefusesACycleFarAheadOfTheOneComputedLast) {
  using Join = CycleJoin<2, double>;
  Join j;
  j.offer(0, 500, 1.0);
  j.offer(1, 500, 1.0);
  EXPECT_EQ(j.offer(0, UINT64_MAX, 9.0), JoinResult::kFar);
  EXPECT_EQ(j.offer(1, 500 + 1000000, 9.0), JoinResult::kFar);
  EXPECT_EQ(j.offer(0, 501 + Join::kMaxDistance, 9.0), JoinResult::kFar);
  EXPECT_EQ(j.counters().far, 3u);
  // The boundary is taken, and the cell's next cycle completes as if nothing had come.
  EXPECT_EQ(j.offer(0, 500 + Join::kMaxDistance, 9.0), JoinResult::kWaiting);
  EXPECT_EQ(j.offer(0, 501, 2.0), JoinResult::kOutOfOrder);  // behind what slot 0 waits with
  Join k;
  k.offer(0, 500, 1.0);
  k.offer(1, 500, 1.0);
  k.offer(0, UINT64_MAX, 9.0);
  EXPECT_EQ(k.offer(0, 501, 2.0), JoinResult::kWaiting);
  EXPECT_EQ(k.offer(1, 501, 3.0), JoinResult::kComplete);
  EXPECT_EQ(k.value(0), 2.0);
  EXPECT_EQ(k.counters().dropped(), 1u);
}

// Before any cycle is computed there is nothing to measure against: a far cycle waiting on one
// input is dropped by the next input far behind it (the cell's), on either slot.
TEST(CycleJoin, BeforeAnyCycleAnInputWaitingFarAheadIsDroppedByTheCellsInputs) {
  CycleJoin<2, double> j;
  EXPECT_EQ(j.offer(0, UINT64_MAX, 9.0), JoinResult::kWaiting);
  EXPECT_EQ(j.offer(1, 300, 1.0), JoinResult::kWaiting) << "the far one is dropped, not this";
  EXPECT_EQ(j.counters().far, 1u);
  EXPECT_EQ(j.offer(0, 300, 2.0), JoinResult::kComplete);
  CycleJoin<1, double> one;
  EXPECT_EQ(one.offer(0, 1000000, 9.0), JoinResult::kComplete);  // nothing to tell it from
  // ... but the cell's cycles that follow, far behind it, take the join back (resync).
  JoinResult r = JoinResult::kStale;
  std::uint64_t k = 300;
  for (; k < 300 + CycleJoin<1, double>::kResyncAfter; ++k) r = one.offer(0, k, 1.0);
  EXPECT_EQ(r, JoinResult::kComplete) << "after " << CycleJoin<1, double>::kResyncAfter;
  EXPECT_EQ(one.cycle(), k - 1);
  EXPECT_EQ(one.counters().resyncs, 1u);
  const std::uint64_t runs_stale = CycleJoin<1, double>::kResyncAfter - 1;
  EXPECT_EQ(one.counters().stale, runs_stale);
  EXPECT_EQ(one.offer(0, k, 1.0), JoinResult::kComplete) << "the new numbering goes on";
}

// A block whose other input stopped for a while (the references, with the generator unloaded)
// sees the cycle master's feedback run on far ahead of the last cycle it computed: a run of
// consecutive cycles, taken as a new numbering once long enough, so the block computes again when
// its other input is back.
TEST(CycleJoin, ARunOfConsecutiveCyclesFarAheadIsANewNumbering) {
  using Join = CycleJoin<2, double>;
  Join j;
  j.offer(0, 100, 1.0);
  j.offer(1, 100, 1.0);
  // Only the feedback (slot 1) goes on; the reference (slot 0) stopped at 100.
  std::uint64_t k = 101;
  for (; k <= 100 + Join::kMaxDistance; ++k) j.offer(1, k, 1.0);
  JoinResult r = JoinResult::kWaiting;
  for (std::uint64_t i = 0; i + 1 < Join::kResyncAfter; ++i, ++k) {
    r = j.offer(1, k, 1.0);
    EXPECT_EQ(r, JoinResult::kFar) << "cycle " << k;
  }
  EXPECT_EQ(j.counters().resyncs, 0u);
  EXPECT_EQ(j.offer(1, k, 1.0), JoinResult::kWaiting) << "the run's last: taken, waiting";
  EXPECT_EQ(j.counters().resyncs, 1u);
  // The references come back, at the master's cycle.
  EXPECT_EQ(j.offer(1, k + 1, 2.0), JoinResult::kWaiting);
  EXPECT_EQ(j.offer(0, k + 1, 3.0), JoinResult::kComplete);
  EXPECT_EQ(j.cycle(), k + 1);
}

// An old input now and then is stale, never a new numbering: only a run of consecutive cycles is.
TEST(CycleJoin, OnlyARunOfConsecutiveFarCyclesResyncs) {
  using Join = CycleJoin<1, double>;
  Join j;
  j.offer(0, 100000, 1.0);
  for (std::uint64_t i = 0; i < 3 * Join::kResyncAfter; ++i) {
    EXPECT_EQ(j.offer(0, 10 + 2 * i, 1.0), JoinResult::kStale) << "not consecutive";
    if (i % 4 == 0) {
      EXPECT_EQ(j.offer(0, 100001 + i / 4, 1.0), JoinResult::kComplete);
    }
  }
  EXPECT_EQ(j.counters().resyncs, 0u);
  // Near the last cycle computed, old inputs never resync however many come in a row.
  const std::uint64_t last = j.cycle();
  for (std::uint64_t i = 0; i < 2 * Join::kResyncAfter; ++i)
    EXPECT_EQ(j.offer(0, last - 100 + i, 1.0), JoinResult::kStale);
  EXPECT_EQ(j.counters().resyncs, 0u);
}

}  // namespace
}  // namespace pmfbc_motion
