// MessagePool (message_pool.hpp): a message comes back from take() only once the pool holds the
// only reference to it, reset to its defaults; one still held elsewhere (a subscriber's queue, a
// held publish) is never changed, and a new one takes its place. taken() is the message take()
// returned, the pool's pointer to it, without a count of its own.
#include <gtest/gtest.h>

#include <set>

#include "../../src/ros/message_pool.hpp"

namespace pmfbc_motion {
namespace {

struct Message {
  unsigned long cycle = 0;
  double value = 0.0;
};

TEST(MessagePool, TakenIsTheMessageJustFilledAndCountsNoOwner) {
  MessagePool<Message, 2> pool;
  EXPECT_FALSE(pool.taken());
  Message& m = pool.take();
  m.cycle = 3;
  ASSERT_TRUE(pool.taken());
  EXPECT_EQ(pool.taken().get(), &m);
  EXPECT_EQ(pool.taken()->cycle, 3u);
  EXPECT_EQ(pool.taken().use_count(), 1);  // the pool's only: reused once its turn comes again
  Message& n = pool.take();
  EXPECT_EQ(pool.taken().get(), &n);
  EXPECT_NE(&n, &m);
}

TEST(MessagePool, ReusesAMessageNobodyElseHoldsResetToItsDefaults) {
  MessagePool<Message, 2> pool;
  Message* const first = &pool.take();
  {
    Message& m = pool.take();
    m.cycle = 7;
    m.value = 1.5;
  }
  // Two messages in turn, nobody else holding either: the first comes back, then the second,
  // with nothing of the values written before.
  EXPECT_EQ(&pool.take(), first);
  const Message& again = pool.take();
  EXPECT_NE(&again, first);
  EXPECT_EQ(again.cycle, 0u);
  EXPECT_EQ(again.value, 0.0);
}

TEST(MessagePool, NeverChangesAMessageStillHeldAndAllocatesInItsPlace) {
  MessagePool<Message, 2> pool;
  boost::shared_ptr<const Message> held;
  {
    Message& m = pool.take();
    m.cycle = 42;
    held = pool.taken();  // as a subscriber's queue would
  }
  std::set<const Message*> seen;
  for (int i = 0; i < 6; ++i) {
    Message& m = pool.take();
    EXPECT_NE(&m, held.get()) << "take " << i;
    m.cycle = 1000 + i;
    seen.insert(&m);
  }
  EXPECT_EQ(held->cycle, 42u);
  // Its slot got a message of its own, the other slot's was reused: two messages in all, and they
  // go on being reused once the held one is released (the pool had let it go).
  EXPECT_EQ(seen.size(), 2u);
  held.reset();
  for (int i = 0; i < 4; ++i) seen.insert(&pool.take());
  EXPECT_EQ(seen.size(), 2u);
}

}  // namespace
}  // namespace pmfbc_motion
