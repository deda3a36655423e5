// MessagePool (message_pool.hpp): a message comes back from take() only once the pool holds the
// only reference to it, reset to its defaults; one still held elsewhere (a subscriber's queue, a
// ring of recent messages) is never changed, and a new one takes its place.
#include <gtest/gtest.h>

#include <set>

#include "../../src/ros/message_pool.hpp"

namespace pmfbc_motion {
namespace {

struct Message {
  unsigned long cycle = 0;
  double value = 0.0;
};

TEST(MessagePool, ReusesAMessageNobodyElseHoldsResetToItsDefaults) {
  MessagePool<Message, 2> pool;
  Message* const first = pool.take().get();
  {
    auto m = pool.take();
    m->cycle = 7;
    m->value = 1.5;
  }
  // Two messages in turn, both released by their takers: the first comes back, then the second,
  // with nothing of the values written before.
  EXPECT_EQ(pool.take().get(), first);
  const auto again = pool.take();
  EXPECT_NE(again.get(), first);
  EXPECT_EQ(again->cycle, 0u);
  EXPECT_EQ(again->value, 0.0);
}

TEST(MessagePool, NeverChangesAMessageStillHeldAndAllocatesInItsPlace) {
  MessagePool<Message, 2> pool;
  boost::shared_ptr<const Message> held;
  {
    auto m = pool.take();
    m->cycle = 42;
    held = m;  // as a subscriber's queue would
  }
  std::set<const Message*> seen;
  for (int i = 0; i < 6; ++i) {
    auto m = pool.take();
    EXPECT_NE(m.get(), held.get()) << "take " << i;
    m->cycle = 1000 + i;
    seen.insert(m.get());
  }
  EXPECT_EQ(held->cycle, 42u);
  // Its slot got a message of its own, the other slot's was reused: two messages in all, and they
  // go on being reused once the held one is released (the pool had let it go).
  EXPECT_EQ(seen.size(), 2u);
  held.reset();
  for (int i = 0; i < 4; ++i) seen.insert(pool.take().get());
  EXPECT_EQ(seen.size(), 2u);
}

}  // namespace
}  // namespace pmfbc_motion
