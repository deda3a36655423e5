// The rostests' wait: processes this node's callbacks until `done()` or `timeout` wall seconds.
#pragma once

#include <ros/callback_queue.h>
#include <ros/ros.h>

namespace pmfbc_motion::test {

template <typename Done>
bool spinUntil(Done done, double timeout, double poll = 0.0005) {
  const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(timeout);
  while (!done()) {
    if (ros::WallTime::now() > end || !ros::ok()) return false;
    ros::getGlobalCallbackQueue()->callAvailable(ros::WallDuration(poll));
  }
  return true;
}

}  // namespace pmfbc_motion::test
