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

}  // namespace
}  // namespace pmfbc_motion
