// Publishes /clock from a thread of its own, at most every kPeriod of wall-clock time. The lockstep
// bridge's cycle thread leaves each cycle's time here (set(): no wake-up of another thread) and
// goes on, instead of sending /clock over TCP to every sim-time process itself (one send per
// process and cycle, on the cycle's critical path, and a wake-up of each of them). Only the newest
// time goes out: sim time moves forward only, and nothing in the cell waits for a particular tick
// (the controllers, the generator and the monitor count cycles, not sim time).
#pragma once

#include <ros/ros.h>
#include <rosgraph_msgs/Clock.h>

#include <chrono>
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
    std::lock_guard<std::mutex> lock(mutex_);
    pending_ = t;
    fresh_ = true;
  }

  // Each /clock wakes every sim-time process of the cell (9): at 1 ms the lockstep cell ran 18,400
  // cycles/s, at 5 ms 22,700 (scripts/lockstep_rate, 4 runs each, the blocks). Sim time then moves
  // in steps of about 100 cycles; nothing in the cell times itself by it.
  static constexpr std::chrono::milliseconds kPeriod{5};

 private:
  void run() {
    std::unique_lock<std::mutex> lock(mutex_);
    for (;;) {
      wake_.wait_for(lock, kPeriod, [this] { return stop_; });
      if (stop_) return;
      if (!fresh_) continue;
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
