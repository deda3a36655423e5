// Per-cycle messages reused once nobody holds them any more (issue: performance). A block's output,
// the bridge's feedback: one message per cycle, allocated on the cycle's critical path and freed
// after its observers took it, where malloc and free, cold after each period's sleep, were about a
// tenth of the realtime window (perf, at 93a2f05).
//
// take() hands out the next of a few messages in turn, reset to its defaults, if the pool holds the
// only reference left to it (every subscriber's queue, roscpp's intra-process delivery and the held
// publishes of DeferObservers have let it go); otherwise it allocates a new one in its place, as
// make_shared does. A message is never changed while someone else can see it: use_count() == 1
// means no other owner exists, and none can appear but through the pool. Its read is an acquire, so
// the last owner's reads of the message come before the pool's writes.
//
// The caller fills the message take() returned, then publishes taken(): the pool's own pointer to
// it, by reference. Neither takes a reference count: each count is a locked instruction on a line
// other threads' releases touched, and a shared_ptr handed out, converted to one of const M, then
// dropped took four of them per message (perf, at bde68c9: the costliest instructions of the
// realtime window were such counts). taken() stays that message until the next take().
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
  M& take() {
    Slot& slot = ring_[next_];
    taken_ = next_;
    next_ = (next_ + 1) % N;
    if (slot.message && slot.message.use_count() == 1) {
      *slot.writable = M();
    } else {
      boost::shared_ptr<M> fresh = boost::make_shared<M>();
      slot.writable = fresh.get();
      slot.message = std::move(fresh);
    }
    return *slot.writable;
  }
  // The message take() returned last (empty before the first take()).
  const boost::shared_ptr<const M>& taken() const { return ring_[taken_].message; }

 private:
  // A message the pool made (so not const itself) and may change while it holds the only pointer.
  struct Slot {
    boost::shared_ptr<const M> message;
    M* writable = nullptr;
  };
  std::array<Slot, N> ring_;
  std::size_t next_ = 0;
  std::size_t taken_ = 0;
};

}  // namespace pmfbc_motion
