// Per-cycle messages reused once nobody holds them any more. A block's output, the bridge's
// feedback: one message per cycle, allocated on the cycle's critical path and freed after its
// observers took it, where malloc and free, cold after each period's sleep, cost about a tenth of
// the realtime window (perf).
//
// take() hands out the next of a few messages in turn, reset to its defaults, if the pool holds the
// only reference left to it (every subscriber's queue, roscpp's intra-process delivery and
// IntraSubscriber's ring of recent messages have let it go); otherwise it allocates a new one in
// its place, as make_shared does. A message is never changed while someone else can see it:
// use_count() == 1 means no other owner exists, and none can appear but through the pool. Its
// read is an acquire, so the last owner's reads of the message come before the pool's writes.
//
// Not thread-safe: each pool belongs to one publisher, taken from one thread at a time (a block's
// serial queue, the bridge's cycle thread).
#pragma once

#include <boost/make_shared.hpp>
#include <boost/shared_ptr.hpp>

#include <array>
#include <cstddef>

namespace pmfbc_motion {

template <typename M, std::size_t N = 8>
class MessagePool {
 public:
  boost::shared_ptr<M> take() {
    boost::shared_ptr<M>& slot = ring_[next_];
    next_ = (next_ + 1) % N;
    if (slot && slot.use_count() == 1)
      *slot = M();
    else
      slot = boost::make_shared<M>();
    return slot;
  }

 private:
  std::array<boost::shared_ptr<M>, N> ring_;
  std::size_t next_ = 0;
};

}  // namespace pmfbc_motion
