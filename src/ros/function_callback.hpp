// A roscpp callback that runs a function: the work SerialInlineQueue::post() queues, and the
// callbacks the queues' unit tests add.
#pragma once

#include <ros/callback_queue_interface.h>

#include <boost/make_shared.hpp>

#include <functional>
#include <utility>

namespace pmfbc_motion {

class FunctionCallback : public ros::CallbackInterface {
 public:
  explicit FunctionCallback(std::function<CallResult()> f) : f_(std::move(f)) {}
  // `work`, answered with Success.
  static ros::CallbackInterfacePtr of(std::function<void()> work) {
    return boost::make_shared<FunctionCallback>([work = std::move(work)] {
      work();
      return Success;
    });
  }
  CallResult call() override { return f_(); }

 private:
  std::function<CallResult()> f_;
};

}  // namespace pmfbc_motion
