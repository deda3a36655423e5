// A callback queue that runs each callback at once on the thread that adds it (the publisher's,
// for an intra-process message: no hand-off to another thread), one callback at a time and in
// arrival order, like a nodelet's single-threaded queue.
//
// A thread never waits here for another one: a callback added while another thread is running
// this queue's callbacks is left to that thread, which runs it before it leaves. (Waiting would
// deadlock: roscpp holds its process-wide publication lock while it delivers an intra-process
// message, so the bridge's thread arrives here holding it, while a callback that runs elsewhere
// may need that lock to publish its output.)
//
// roscpp adds a subscription's callback holding that subscription's lock. Inside one of this
// stack's own publishes (OwnPublish) the adding thread holds the publication lock already, and the
// callback runs at once. Anywhere else (roscpp's poll thread with a message from another process,
// a latched message at subscription) a callback that publishes would take the publication lock
// after the subscription's, the reverse of every intra-process publish: such a callback is not
// run there but handed to the fallback queue (a nodelet manager's worker threads), which runs this
// queue's pending callbacks in their order, holding no roscpp lock. So no message from outside
// can make the poll thread run, or be handed, a callback of the cycle.
//
// What a callback costs is paid by the publisher's thread: meant for a few microseconds of work
// per message (a controller's cycle), not for blocking calls.
//
// Not for timers: roscpp's timer thread adds a timer's callback holding the timer lock that the
// callback takes again when it reschedules itself. A timer on another queue can post() its work.
#pragma once

#include <ros/callback_queue_interface.h>
#include <ros/console.h>

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>

#include "direct_call_queue.hpp"
#include "function_callback.hpp"
#include "own_publish.hpp"

namespace pmfbc_motion {

class SerialInlineQueue : public ros::CallbackQueueInterface, public DirectCallQueue {
 public:
  // `fallback` runs what may not run where it is added (the file's header); it must outlive this
  // queue and be run by threads that hold no roscpp lock (a nodelet's queue, the global queue).
  explicit SerialInlineQueue(ros::CallbackQueueInterface* fallback) : fallback_(fallback) {}
  ~SerialInlineQueue() override {
    fallback_->removeByID(drainOwner());  // waits for a drain running on a worker
  }
  SerialInlineQueue(const SerialInlineQueue&) = delete;
  SerialInlineQueue& operator=(const SerialInlineQueue&) = delete;

  // roscpp's entry: at once inside this stack's own publish, otherwise on the fallback queue.
  void addCallback(const ros::CallbackInterfacePtr& callback, std::uint64_t owner_id) override {
    add(callback, owner_id, OwnPublish::active());
  }

  // Runs `work` in this queue's serial order: at once, or on the thread running the queue. The
  // caller holds no roscpp lock (a timer's callback on another queue).
  void post(std::function<void()> work, std::uint64_t owner_id) {
    add(FunctionCallback::of(std::move(work)), owner_id, true);
  }

  // A direct link's delivery (direct_call_queue.hpp): at once when the queue is idle (nothing
  // pending, no thread running it), with no callback object or queue entry; then what other
  // threads added meanwhile, as addCallback() would. The idle case takes no lock: it is every
  // hop of the realtime window (three per axis and cycle), where a lock/unlock pair per hop is a
  // measurable share of the window (perf).
  bool callNow(std::uint64_t owner_id, void (*call)(void*), void* context) override {
    if (pending_count_.load() != 0 || !acquire()) return false;  // queued behind what runs or waits
    if (pending_count_.load() != 0) {  // added between the two looks: it goes first
      release(true);
      return false;
    }
    running_owner_.store(owner_id);
    invoke([&] {
      call(context);
      return ros::CallbackInterface::Success;
    });
    finished(false);
    release(true);
    return true;
  }

  // Callbacks added while another thread ran this queue, and run by that thread: their adder
  // (a publisher, the bridge's cycle thread) did not get its answer at once.
  std::uint64_t handedOver() {
    std::lock_guard<std::mutex> lock(mutex_);
    return handed_over_;
  }
  // Callbacks added outside this stack's publishes (a message from another process), run by the
  // fallback queue.
  std::uint64_t fromOutside() {
    std::lock_guard<std::mutex> lock(mutex_);
    return from_outside_;
  }

  // Forgets the owner's callbacks not yet run and waits for one running on another thread (the
  // subscription or timer is going away).
  void removeByID(std::uint64_t owner_id) override {
    std::unique_lock<std::mutex> lock(mutex_);
    for (auto it = pending_.begin(); it != pending_.end();)
      it = it->owner_id == owner_id ? pending_.erase(it) : std::next(it);
    pending_count_.store(pending_.size());
    if (running_.load() && runner_.load() == std::this_thread::get_id()) return;  // from inside
    ++removers_;
    idle_.wait(lock, [&] { return running_owner_.load() != owner_id; });
    --removers_;
  }

 private:
  void add(const ros::CallbackInterfacePtr& callback, std::uint64_t owner_id, bool here) {
    {
      std::unique_lock<std::mutex> lock(mutex_);
      pending_.push_back(Item{callback, owner_id});
      pending_count_.store(pending_.size());
      if (!here) {
        ++from_outside_;
        if (!drain_scheduled_) {
          drain_scheduled_ = true;
          fallback_->addCallback(FunctionCallback::of([this] { drain(); }), drainOwner());
        }
        return;
      }
      if (!acquire()) {  // the running thread takes it (it empties pending_ before it leaves)
        if (runner_.load() != std::this_thread::get_id()) ++handed_over_;
        return;
      }
      if (!runPending(lock)) return release(false);
    }
    release(true);
  }
  // On the fallback queue: runs what is pending, unless another thread runs the queue (it takes
  // what is pending before it leaves).
  void drain() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      drain_scheduled_ = false;
    }
    if (pending_count_.load() == 0 || !acquire()) return;
    bool recheck = true;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      recheck = runPending(lock);
    }
    release(recheck);
  }
  std::uint64_t drainOwner() const { return reinterpret_cast<std::uint64_t>(this); }

  // The queue is the calling thread's to run (running_ was false), or false: another thread runs
  // it.
  bool acquire() {
    bool idle = false;
    if (!running_.compare_exchange_strong(idle, true)) return false;
    runner_.store(std::this_thread::get_id());
    return true;
  }
  // Leaves the queue idle; then, if `recheck`, takes it again for what was added meanwhile by
  // threads that saw it running (and left their callbacks to this one). Sequentially consistent:
  // either this thread sees their pending_count_, or they see running_ false and run it
  // themselves.
  void release(bool recheck) {
    for (;;) {
      runner_.store(std::thread::id());
      running_.store(false);
      if (!recheck || pending_count_.load() == 0 || !acquire()) return;
      std::unique_lock<std::mutex> lock(mutex_);
      recheck = runPending(lock);
    }
  }
  // With `lock` held and the queue acquired: runs pending_ until it is empty (other threads'
  // additions meanwhile too). False when a callback asked to be run again: it is kept, first,
  // for the next arrival rather than spun on.
  bool runPending(std::unique_lock<std::mutex>& lock) {
    while (!pending_.empty()) {
      Item item = std::move(pending_.front());
      pending_.pop_front();
      pending_count_.store(pending_.size());
      running_owner_.store(item.owner_id);
      lock.unlock();
      const ros::CallbackInterface::CallResult result =
          invoke([&] { return item.callback->call(); });
      lock.lock();
      finished(true);
      if (result == ros::CallbackInterface::TryAgain) {
        // Only a callback running elsewhere says so, which this queue's serial order rules out.
        pending_.push_front(std::move(item));
        pending_count_.store(pending_.size());
        return false;
      }
    }
    return true;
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

  // A callback has returned: wakes a removeByID() waiting for its owner. With mutex_ held
  // (`locked`), or, after a direct call, taken for the notify only when a remover waits, so that
  // one between its look at running_owner_ and its wait is not missed.
  void finished(bool locked) {
    running_owner_.store(kNone);
    if (removers_.load() == 0) return;
    if (locked) return idle_.notify_all();
    std::lock_guard<std::mutex> lock(mutex_);
    idle_.notify_all();
  }

  static constexpr std::uint64_t kNone = UINT64_MAX;
  struct Item {
    ros::CallbackInterfacePtr callback;
    std::uint64_t owner_id = 0;
  };
  // What the idle direct call reads and writes, on one line, lock-free (sequentially consistent
  // throughout: the hand-over between release() and an adder is a store-then-load on each side).
  std::atomic<bool> running_{false};                 // a thread runs this queue's callbacks
  std::atomic<std::size_t> pending_count_{0};        // pending_.size(), written under mutex_
  std::atomic<std::thread::id> runner_{};            // that thread (none between runs)
  std::atomic<std::uint64_t> running_owner_{kNone};  // whose callback runs now
  std::atomic<int> removers_{0};                     // threads waiting in removeByID()
  std::mutex mutex_;              // guards pending_, handed_over_, from_outside_, drain_scheduled_
  std::condition_variable idle_;  // a callback returned, for removeByID()
  std::deque<Item> pending_;
  std::uint64_t handed_over_ = 0;
  std::uint64_t from_outside_ = 0;
  bool drain_scheduled_ = false;  // a drain() is on the fallback queue
  ros::CallbackQueueInterface* fallback_;
};

}  // namespace pmfbc_motion
