// The drive bridge's queue for the commands that come to it directly (intra_topic.hpp). A command
// delivered on the bridge's own cycle thread (a controller dispatched inline, computing inside the
// feedback's publish) is taken at once, in the delivery; one delivered on another thread goes to
// the bridge's command queue, which the cycle thread runs while it waits for the commands, and
// which wakes it. Taking it at once spares the cycle thread a trip through a ros::CallbackQueue
// (its removal-id table, deque and condition variable) for each axis, inside the window from
// feedback to commands.
#pragma once

#include <ros/callback_queue_interface.h>

#include <atomic>
#include <cstdint>
#include <thread>

#include "direct_call_queue.hpp"

namespace pmfbc_motion {

class CycleThreadQueue : public ros::CallbackQueueInterface, public DirectCallQueue {
 public:
  explicit CycleThreadQueue(ros::CallbackQueueInterface& others) : others_(others) {}
  // Called by the cycle thread before its first cycle.
  void setCycleThread() { cycle_thread_ = std::this_thread::get_id(); }

  void addCallback(const ros::CallbackInterfacePtr& callback, std::uint64_t owner_id) override {
    if (onCycleThread()) {
      callback->call();
      return;
    }
    others_.addCallback(callback, owner_id);
  }
  // A direct link's delivery (direct_call_queue.hpp) on the cycle thread: at once, nothing
  // allocated.
  bool callNow(std::uint64_t /*owner_id*/, void (*call)(void*), void* context) override {
    if (!onCycleThread()) return false;
    call(context);
    return true;
  }
  // A callback run at once has returned before a subscriber can be cut (IntraChannel::unlink).
  void removeByID(std::uint64_t owner_id) override { others_.removeByID(owner_id); }

 private:
  bool onCycleThread() const { return std::this_thread::get_id() == cycle_thread_.load(); }
  ros::CallbackQueueInterface& others_;
  std::atomic<std::thread::id> cycle_thread_{};
};

}  // namespace pmfbc_motion
