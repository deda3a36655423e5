// A callback queue with a thread of its own, for a class that must not share the nodelet
// manager's worker threads with the cycle's critical path (feedback -> PMFBC -> DDOB -> bridge):
// the trajectory generator (it runs a cycle ahead), the contour monitor, the identifier. Its
// callbacks run one at a time, in arrival order. Construct it after the node handle and before
// any subscription.
//
// Scheduling: the thread starts with the manager's (SCHED_FIFO in realtime mode: cell.launch).
// With `below` > 0 and SCHED_FIFO, it runs that many priority levels lower: work off the cycle
// (the monitor's markers, the identifier's fits) then never holds a core the controllers' worker
// threads need, and still runs before normal processes (the bridge takes this queue's lock when it
// publishes feedback: a thread preempted by any busy process would hold the bridge up).
//
// With `poll` > 0 the thread does not sleep on the queue but looks at it every `poll`: a message
// then wakes nobody (each wake-up costs its publisher, the bridge's cycle thread, a system call and
// this VM an inter-processor interrupt), and what came meanwhile is run in one go. For observers
// that may lag by `poll` (the contour monitor). Without `poll` the thread sleeps on a Doorbell that
// each message rings: from within the bridge's DeferWakes scope (publishing feedback until the
// commands are in), only at the scope's end, off the cycle's critical path (deferred_wakes.hpp);
// in lockstep that scope's end runs the queue itself, unless this thread is running it.
#pragma once

#include <pthread.h>
#include <ros/callback_queue.h>
#include <ros/ros.h>
#include <sched.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <memory>
#include <thread>

#include "deferred_wakes.hpp"

namespace pmfbc_motion {

// A ros::CallbackQueue whose consumer sleeps on a Doorbell, rung by each added callback, and takes
// what is there without waiting (the queue's own condition has no waiter: notifying it is free).
class DoorbellQueue : public ros::CallbackQueueInterface {
 public:
  DoorbellQueue() {
    bell_->setWork([this] { queue_.callAvailable(ros::WallDuration(0)); });
  }
  ~DoorbellQueue() override { stop(); }
  DoorbellQueue(const DoorbellQueue&) = delete;
  DoorbellQueue& operator=(const DoorbellQueue&) = delete;
  void addCallback(const ros::CallbackInterfacePtr& callback, std::uint64_t owner_id) override {
    queue_.addCallback(callback, owner_id);
    if (ring_) bell_->ring();
  }
  void removeByID(std::uint64_t owner_id) override { queue_.removeByID(owner_id); }
  // Until a callback was added since the last call (true) or `timeout` has passed (false).
  bool waitForRing(std::chrono::microseconds timeout) { return bell_->wait(timeout); }
  // Runs the callbacks there are (never while a DeferWakes::kRun scope runs them elsewhere).
  void callAvailable() { bell_->runWork(); }
  // false: a polling consumer, nobody to ring.
  void setRing(bool ring) { ring_ = ring; }
  // Runs nothing more, here or on a ringing thread; returns once work running elsewhere is done.
  void stop() { bell_->setWork(nullptr); }

 private:
  ros::CallbackQueue queue_;
  std::shared_ptr<Doorbell> bell_ = std::make_shared<Doorbell>();
  bool ring_ = true;
};

class OwnCallbackQueue {
 public:
  explicit OwnCallbackQueue(ros::NodeHandle& nh, int below = 0,
                            std::chrono::microseconds poll = std::chrono::microseconds(0)) {
    nh.setCallbackQueue(&queue_);
    queue_.setRing(poll.count() == 0);
    thread_ = std::thread([this, below, poll] {
      int policy = SCHED_OTHER;
      sched_param sp{};
      if (below > 0 && pthread_getschedparam(pthread_self(), &policy, &sp) == 0 &&
          policy == SCHED_FIFO) {
        sp.sched_priority = std::max(1, sp.sched_priority - below);
        pthread_setschedparam(pthread_self(), SCHED_FIFO, &sp);
      }
      if (poll.count() > 0) {
        while (running_ && ros::ok()) {
          queue_.callAvailable();
          std::this_thread::sleep_for(poll);
        }
        return;
      }
      while (running_ && ros::ok()) {
        queue_.waitForRing(std::chrono::milliseconds(10));
        queue_.callAvailable();
      }
    });
  }
  ~OwnCallbackQueue() { stop(); }
  // Runs no callback any more, on its thread or another: the owner calls it first in its
  // destructor, before the publishers and the state its callbacks use go (a callback publishing
  // on a publisher being destroyed aborted the manager). Subscriptions may still add callbacks
  // until they go; none of them runs.
  void stop() {
    running_ = false;
    if (thread_.joinable()) thread_.join();
    queue_.stop();
  }
  OwnCallbackQueue(const OwnCallbackQueue&) = delete;
  OwnCallbackQueue& operator=(const OwnCallbackQueue&) = delete;

 private:
  DoorbellQueue queue_;
  std::atomic<bool> running_{true};
  std::thread thread_;
};

}  // namespace pmfbc_motion
