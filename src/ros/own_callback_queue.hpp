// A callback queue with a thread of its own, for a class that must not share the nodelet
// manager's worker threads with the cycle's critical path (feedback -> PMFBC -> DDOB -> bridge):
// the trajectory generator (it runs a cycle ahead) and the contour monitor. Its callbacks run one
// at a time, in arrival order. Construct it after the node handle and before any subscription.
#pragma once

#include <ros/callback_queue.h>
#include <ros/ros.h>

namespace pmfbc_motion {

class OwnCallbackQueue {
 public:
  explicit OwnCallbackQueue(ros::NodeHandle& nh) {
    nh.setCallbackQueue(&queue_);
    spinner_.start();
  }
  ~OwnCallbackQueue() { spinner_.stop(); }
  OwnCallbackQueue(const OwnCallbackQueue&) = delete;
  OwnCallbackQueue& operator=(const OwnCallbackQueue&) = delete;

 private:
  ros::CallbackQueue queue_;
  ros::AsyncSpinner spinner_{1, &queue_};
};

}  // namespace pmfbc_motion
