// Publishes /clock from a thread of its own. The lockstep bridge's cycle thread hands each cycle's
// time over (set()) and goes on to wait for the commands, instead of sending /clock over TCP to
// every sim-time process itself (one send per process and cycle, on the cycle's critical path).
// Only the newest time goes out: one superseded before it was sent is skipped (sim time moves
// forward only, and nothing in the cell waits for a particular tick).
#pragma once

#include <ros/ros.h>
#include <rosgraph_msgs/Clock.h>

#include <condition_variable>
#include <mutex>
#include <thread>

namespace pmfbc_motion {

class ClockThread {
 public:
  explicit ClockThread(ros::NodeHandle& nh)
      : pub_(nh.advertise<rosgraph_msgs::Clock>("/clock", 10)), thread_([this] { run(); }) {}
  ~ClockThread() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stop_ = true;
    }
    wake_.notify_one();
    thread_.join();
  }
  ClockThread(const ClockThread&) = delete;
  ClockThread& operator=(const ClockThread&) = delete;

  void set(ros::Time t) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      pending_ = t;
      fresh_ = true;
    }
    wake_.notify_one();
  }

 private:
  void run() {
    std::unique_lock<std::mutex> lock(mutex_);
    for (;;) {
      wake_.wait(lock, [this] { return fresh_ || stop_; });
      if (stop_) return;
      auto clock = boost::make_shared<rosgraph_msgs::Clock>();
      clock->clock = pending_;
      fresh_ = false;
      lock.unlock();
      pub_.publish(clock);
      lock.lock();
    }
  }

  ros::Publisher pub_;
  std::mutex mutex_;
  std::condition_variable wake_;
  ros::Time pending_;
  bool fresh_ = false;
  bool stop_ = false;
  std::thread thread_;
};

}  // namespace pmfbc_motion
