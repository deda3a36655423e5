// A callback queue that runs each callback at once on the thread that adds it (the publisher's,
// for an intra-process message: no hand-off to another thread), one callback at a time and in
// arrival order, like a nodelet's single-threaded queue.
//
// A thread never waits here for another one: a callback added while another thread is running
// this queue's callbacks is left to that thread, which runs it before it leaves. (Waiting would
// deadlock: roscpp holds its process-wide publication lock while it delivers an intra-process
// message, so the bridge's thread arrives here holding it, while a callback started from a TCP
// message on the poll thread needs that lock to publish its command.)
//
// What a callback costs is paid by the publisher's thread: meant for a few microseconds of work
// per message (a controller's cycle), not for blocking calls.
//
// Not for timers: roscpp's timer thread adds a timer's callback holding the timer lock that the
// callback takes again when it reschedules itself. A timer on another queue can post() its work.
#pragma once

#include <ros/callback_queue_interface.h>
#include <ros/console.h>

#include <condition_variable>
#include <cstdint>
#include <deque>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>

#include "direct_call_queue.hpp"
#include "function_callback.hpp"

namespace pmfbc_motion {

class SerialInlineQueue : public ros::CallbackQueueInterface, public DirectCallQueue {
 public:
  SerialInlineQueue() = default;
  SerialInlineQueue(const SerialInlineQueue&) = delete;
  SerialInlineQueue& operator=(const SerialInlineQueue&) = delete;

  void addCallback(const ros::CallbackInterfacePtr& callback, std::uint64_t owner_id) override {
    std::unique_lock<std::mutex> lock(mutex_);
    pending_.push_back(Item{callback, owner_id});
    if (running_) {  // the running thread takes it (it empties pending_ before it leaves)
      if (runner_ != std::this_thread::get_id()) ++handed_over_;
      return;
    }
    running_ = true;
    runner_ = std::this_thread::get_id();
    runPending(lock);
  }

  // A direct link's delivery (direct_call_queue.hpp): at once when the queue is idle (nothing
  // pending, no thread running it), with no callback object or queue entry; then what other
  // threads added meanwhile, as addCallback() would.
  bool callNow(std::uint64_t owner_id, void (*call)(void*), void* context) override {
    std::unique_lock<std::mutex> lock(mutex_);
    if (running_ || !pending_.empty()) return false;  // queued behind what runs or waits
    running_ = true;
    runner_ = std::this_thread::get_id();
    running_owner_ = owner_id;
    lock.unlock();
    invoke([&] {
      call(context);
      return ros::CallbackInterface::Success;
    });
    lock.lock();
    finished();
    runPending(lock);
    return true;
  }

  // Runs `work` in this queue's serial order (at once, or on the thread running the queue).
  void post(std::function<void()> work, std::uint64_t owner_id) {
    addCallback(FunctionCallback::of(std::move(work)), owner_id);
  }

  // Callbacks added while another thread ran this queue, and run by that thread: their adder
  // (a publisher, the bridge's cycle thread) did not get its answer at once.
  std::uint64_t handedOver() {
    std::lock_guard<std::mutex> lock(mutex_);
    return handed_over_;
  }

  // Forgets the owner's callbacks not yet run and waits for one running on another thread (the
  // subscription or timer is going away).
  void removeByID(std::uint64_t owner_id) override {
    std::unique_lock<std::mutex> lock(mutex_);
    for (auto it = pending_.begin(); it != pending_.end();)
      it = it->owner_id == owner_id ? pending_.erase(it) : std::next(it);
    if (running_ && runner_ == std::this_thread::get_id()) return;  // from inside a callback
    ++removers_;
    idle_.wait(lock, [&] { return running_owner_ != owner_id; });
    --removers_;
  }

 private:
  // With `lock` held and running_ set: runs pending_ until it is empty (other threads' additions
  // meanwhile too), then leaves the queue idle.
  void runPending(std::unique_lock<std::mutex>& lock) {
    while (!pending_.empty()) {
      Item item = std::move(pending_.front());
      pending_.pop_front();
      running_owner_ = item.owner_id;
      lock.unlock();
      const ros::CallbackInterface::CallResult result =
          invoke([&] { return item.callback->call(); });
      lock.lock();
      finished();
      if (result == ros::CallbackInterface::TryAgain) {
        // Only a callback running elsewhere says so, which this queue's serial order rules out;
        // kept for the next arrival rather than spun on.
        pending_.push_front(std::move(item));
        break;
      }
    }
    running_ = false;
  }
  // Runs a callback without the lock; one that throws is logged and answers Invalid.
  template <typename Call>
  static ros::CallbackInterface::CallResult invoke(const Call& call) {
    try {
      return call();
    } catch (const std::exception& e) {
      ROS_ERROR("serial inline queue: a callback threw: %s", e.what());
      return ros::CallbackInterface::Invalid;
    }
  }
  // A callback has returned (mutex_ held): wakes a removeByID() waiting for its owner.
  void finished() {
    running_owner_ = kNone;
    if (removers_ > 0) idle_.notify_all();
  }

  static constexpr std::uint64_t kNone = UINT64_MAX;
  struct Item {
    ros::CallbackInterfacePtr callback;
    std::uint64_t owner_id = 0;
  };
  std::mutex mutex_;
  std::condition_variable idle_;
  std::deque<Item> pending_;
  bool running_ = false;
  std::thread::id runner_;
  std::uint64_t running_owner_ = kNone;
  std::uint64_t handed_over_ = 0;
  int removers_ = 0;  // threads waiting in removeByID()
};

}  // namespace pmfbc_motion
