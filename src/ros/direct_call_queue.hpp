// What a direct link (intra_topic.hpp) asks of its subscriber's queue to deliver a message with
// nothing allocated: run the subscriber's callback at once, on the delivering thread, when the
// queue's order allows it (nothing of it pending or running elsewhere). Otherwise the link queues
// a callback object as for any other queue. Both queues a direct link meets in the window from
// feedback to commands implement it: a block's inline queue (SerialInlineQueue) and the drive
// bridge's command queue on its cycle thread (CycleThreadQueue).
#pragma once

#include <cstdint>

namespace pmfbc_motion {

class DirectCallQueue {
 public:
  // Runs call(context) now, as a callback of `owner_id` in the queue's order, and returns true;
  // false, having run nothing, when the caller must queue it instead.
  virtual bool callNow(std::uint64_t owner_id, void (*call)(void*), void* context) = 0;

 protected:
  ~DirectCallQueue() = default;
};

}  // namespace pmfbc_motion
