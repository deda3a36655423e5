// Marks the calling thread while it is inside a publish made by this stack's own code.
//
// roscpp delivers an intra-process message inside publish(), on the publisher's thread, holding
// its process-wide publication lock and then the subscription's callback lock, in that order
// (TopicManager::publish, Subscription::getPublishTypes and handleMessage). A message from another
// process is delivered by roscpp's poll thread holding only the subscription's callback lock. A
// callback that publishes may therefore run inline, in the queue's addCallback(), only where the
// adding thread already holds the publication lock: inside a publish. Run on the poll thread it
// would take the two locks in the other order, and deadlock against any publish in this process
// that reaches the same subscription (SerialInlineQueue hands such callbacks to a worker).
//
// The mark nests (a callback run inline publishes in turn) and costs a thread-local increment.
#pragma once

#include "thread_state.hpp"

namespace pmfbc_motion {

class OwnPublish {
 public:
  OwnPublish() { ++depth().value; }
  ~OwnPublish() { --depth().value; }
  OwnPublish(const OwnPublish&) = delete;
  OwnPublish& operator=(const OwnPublish&) = delete;

  // True while the calling thread is inside an OwnPublish scope.
  static bool active() { return depth().value > 0; }

 private:
  struct Depth {
    int value = 0;
  };
  static Depth& depth() { return threadState<Depth>(); }
};

// pub.publish(m), marked as this stack's own publish.
template <typename Publisher, typename Message>
void publishOwn(const Publisher& pub, const Message& m) {
  const OwnPublish mark;
  pub.publish(m);
}

}  // namespace pmfbc_motion
