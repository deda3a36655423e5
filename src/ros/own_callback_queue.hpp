// A callback queue with a thread of its own, for a class that must not share the nodelet
// manager's worker threads with the cycle's critical path (feedback -> PMFBC -> DDOB -> bridge):
// the trajectory generator (it runs a cycle ahead), the contour monitor, the identifier. Its
// callbacks run one at a time, in arrival order. Construct it after the node handle and before
// any subscription.
//
// Scheduling: kInherit keeps the manager's (SCHED_FIFO in realtime mode, launch/cell.launch);
// kNormal puts the thread back to SCHED_OTHER, for work off the cycle (the monitor's markers, the
// identifier's fits) that must not compete with the controllers at realtime priority.
#pragma once

#include <pthread.h>
#include <ros/callback_queue.h>
#include <ros/ros.h>
#include <sched.h>

#include <atomic>
#include <thread>

namespace pmfbc_motion {

class OwnCallbackQueue {
 public:
  enum class Scheduling { kInherit, kNormal };

  explicit OwnCallbackQueue(ros::NodeHandle& nh, Scheduling scheduling = Scheduling::kInherit) {
    nh.setCallbackQueue(&queue_);
    thread_ = std::thread([this, scheduling] {
      if (scheduling == Scheduling::kNormal) {
        sched_param sp{};
        sp.sched_priority = 0;
        pthread_setschedparam(pthread_self(), SCHED_OTHER, &sp);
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
