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
// that may lag by `poll` (the contour monitor).
#pragma once

#include <pthread.h>
#include <ros/callback_queue.h>
#include <ros/ros.h>
#include <sched.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <thread>

namespace pmfbc_motion {

class OwnCallbackQueue {
 public:
  explicit OwnCallbackQueue(ros::NodeHandle& nh, int below = 0,
                            std::chrono::microseconds poll = std::chrono::microseconds(0)) {
    nh.setCallbackQueue(&queue_);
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
          queue_.callAvailable(ros::WallDuration(0));
          std::this_thread::sleep_for(poll);
        }
        return;
      }
      while (running_ && ros::ok()) queue_.callAvailable(ros::WallDuration(0.01));
    });
  }
  ~OwnCallbackQueue() {
    running_ = false;
    thread_.join();
  }
  OwnCallbackQueue(const OwnCallbackQueue&) = delete;
  OwnCallbackQueue& operator=(const OwnCallbackQueue&) = delete;

 private:
  ros::CallbackQueue queue_;
  std::atomic<bool> running_{true};
  std::thread thread_;
};

}  // namespace pmfbc_motion
