// The direct links between nodelets of one process (src/ros/intra_topic.hpp), in one node with a
// master: what an IntraPublisher hands an IntraSubscriber directly (within a DeferObservers scope)
// runs at once on the publishing thread (inline queue) and is taken once although roscpp delivers
// it too; outside a scope and from a plain publisher messages come through ROS; observers'
// publishes wait for the scope's end; no callback runs after shutdown(), which waits for one
// running on another thread; a publisher goes only after the scopes holding its publishes end.
#include <gtest/gtest.h>
#include <pmfbc_motion/AxisCommand.h>
#include <pmfbc_motion/AxisFeedback.h>
#include <ros/ros.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "../../src/ros/intra_topic.hpp"
#include "../../src/ros/serial_inline_queue.hpp"

namespace pmfbc_motion {
namespace {

using Command = AxisCommand;
using Sub = IntraSubscriber<Command>;

boost::shared_ptr<Command> command(std::uint64_t cycle) {
  auto m = boost::make_shared<Command>();
  m->cycle = cycle;
  m->velocity = 1e-3 * static_cast<double>(cycle);
  return m;
}

// Until `done` or 10 s (roscpp connects and delivers on its own threads).
template <typename Done>
bool waitFor(Done done) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  while (!done() && std::chrono::steady_clock::now() < end)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  return done();
}

// What a subscriber took, under a lock (ROS delivers on the poll thread).
struct Taken {
  std::mutex mutex;
  std::vector<std::uint64_t> cycles;
  std::vector<const Command*> messages;
  std::thread::id thread;
  void add(const Command::ConstPtr& m) {
    std::lock_guard<std::mutex> lock(mutex);
    cycles.push_back(m->cycle);
    messages.push_back(m.get());
    thread = std::this_thread::get_id();
  }
  std::size_t size() {
    std::lock_guard<std::mutex> lock(mutex);
    return cycles.size();
  }
};

// Holds one thread at a point until the test lets it go: the thread arrive()s and waits, the test
// waits until it has arrived, checks, then open()s.
struct Gate {
  void arrive() {
    std::unique_lock<std::mutex> lock(mutex);
    arrived = true;
    cv.notify_all();
    cv.wait(lock, [&] { return opened; });
  }
  void waitArrived() {
    std::unique_lock<std::mutex> lock(mutex);
    cv.wait(lock, [&] { return arrived; });
  }
  void open() {
    {
      std::lock_guard<std::mutex> lock(mutex);
      opened = true;
    }
    cv.notify_all();
  }
  std::mutex mutex;
  std::condition_variable cv;
  bool arrived = false;
  bool opened = false;
};

class IntraTopic : public ::testing::Test {
 protected:
  // `sub` takes `topic` directly and through ROS into `taken`, on queue_.
  void take(Sub& sub, const std::string& topic, std::uint32_t queue_size, Taken& taken) {
    sub.subscribe(
        nh_, topic, queue_size, [&taken](const Command::ConstPtr& m) { taken.add(m); },
        IntraLinks::kDirectAndRos, ros::TransportHints(), &queue_);
  }
  // A plain subscriber of `topic` in this process, into `observed`, on `queue`.
  ros::Subscriber observe(const std::string& topic, std::uint32_t queue_size, Taken& observed,
                          ros::CallbackQueueInterface* queue) {
    ros::SubscribeOptions o;
    o.initByFullCallbackType<const Command::ConstPtr&>(
        topic, queue_size, [&observed](const Command::ConstPtr& m) { observed.add(m); });
    o.callback_queue = queue;
    return nh_.subscribe(o);
  }

  ros::NodeHandle nh_{"~"};
  SerialInlineQueue queue_{ros::getGlobalCallbackQueue()};  // the spinner's: outside publishes
};

TEST_F(IntraTopic, ChannelsAreOnePerTopicAndType) {
  EXPECT_EQ(IntraChannel<Command>::of("/intra/a"), IntraChannel<Command>::of("/intra/a"));
  EXPECT_NE(IntraChannel<Command>::of("/intra/a"), IntraChannel<Command>::of("/intra/b"));
  EXPECT_NE(static_cast<const void*>(IntraChannel<Command>::of("/intra/a").get()),
            static_cast<const void*>(IntraChannel<AxisFeedback>::of("/intra/a").get()));
}

TEST_F(IntraTopic, ADirectMessageIsComputedOnThePublishersThreadBeforePublishReturns) {
  IntraPublisher<Command> pub(nh_, "direct", 10);
  Taken taken;
  Sub sub;
  take(sub, "direct", 10, taken);
  const auto m = command(7);
  {
    DeferObservers scope;
    pub.publish(m);
    ASSERT_EQ(taken.size(), 1u);  // before publish() returned, with no ROS link needed
  }
  EXPECT_EQ(taken.messages[0], m.get());
  EXPECT_EQ(taken.thread, std::this_thread::get_id());
  EXPECT_EQ(sub.takenDirectly(), 1u);
}

TEST_F(IntraTopic, OutsideAScopeMessagesGoThroughRosOnly) {
  IntraPublisher<Command> pub(nh_, "outside", 100);
  Taken taken;
  Sub sub;
  take(sub, "outside", 100, taken);
  ASSERT_TRUE(waitFor([&] { return pub.getNumSubscribers() > 0; })) << "no ROS link";
  for (std::uint64_t k = 0; k < 10; ++k) pub.publish(command(k));
  EXPECT_TRUE(waitFor([&] { return taken.size() == 10; })) << taken.size();
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  EXPECT_EQ(taken.size(), 10u);
  EXPECT_EQ(sub.takenDirectly(), 0u);
  EXPECT_EQ(sub.droppedCopies(), 0u);
}

TEST_F(IntraTopic, EachMessageIsTakenOnceThoughRosDeliversItToo) {
  IntraPublisher<Command> pub(nh_, "once", 1000);
  Taken taken;
  Taken observed;  // a plain subscriber in this process: when it has all, ROS delivered all
  Sub sub;
  take(sub, "once", 1000, taken);
  // On queue_, after the subscriber's own ROS copy, in the same order.
  ros::Subscriber observer = observe("once", 1000, observed, &queue_);
  ASSERT_TRUE(waitFor([&] { return pub.getNumSubscribers() > 0; })) << "no ROS link";
  for (std::uint64_t k = 0; k < 100; ++k) {
    DeferObservers scope;
    pub.publish(command(k));
  }
  ASSERT_TRUE(waitFor([&] { return observed.size() == 100; })) << observed.size();
  std::lock_guard<std::mutex> lock(taken.mutex);
  ASSERT_EQ(taken.cycles.size(), 100u);
  for (std::uint64_t k = 0; k < 100; ++k) EXPECT_EQ(taken.cycles[k], k);
  EXPECT_EQ(sub.takenDirectly(), 100u);
  EXPECT_EQ(sub.droppedCopies(), 100u);
}

TEST_F(IntraTopic, APlainPublishersMessagesComeThroughRos) {
  ros::Publisher plain = nh_.advertise<Command>("plain", 100);
  Taken taken;
  Sub sub;
  take(sub, "plain", 100, taken);
  ASSERT_TRUE(waitFor([&] { return plain.getNumSubscribers() > 0; })) << "no ROS link";
  for (std::uint64_t k = 0; k < 10; ++k) plain.publish(command(k));
  EXPECT_TRUE(waitFor([&] { return taken.size() == 10; })) << taken.size();
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  EXPECT_EQ(taken.size(), 10u);  // no more either
}

TEST_F(IntraTopic, ObserversGetTheMessageAtTheScopesEnd) {
  IntraPublisher<Command> pub(nh_, "deferred", 10);
  Taken taken;
  Taken observed;
  Sub sub;
  take(sub, "deferred", 10, taken);
  SerialInlineQueue observer_queue(
      ros::getGlobalCallbackQueue());  // runs the observer inside roscpp's publish
  ros::Subscriber observer = observe("deferred", 10, observed, &observer_queue);
  ASSERT_TRUE(waitFor([&] { return pub.getNumSubscribers() > 0; })) << "no ROS link";
  {
    DeferObservers scope;
    pub.publish(command(1));
    pub.publish(command(2));
    EXPECT_EQ(taken.size(), 2u);
    EXPECT_EQ(observed.size(), 0u);  // held
  }
  ASSERT_EQ(observed.size(), 2u);  // published in the scope's end, in order, on this thread
  EXPECT_EQ(observed.cycles[0], 1u);
  EXPECT_EQ(observed.cycles[1], 2u);
  EXPECT_EQ(taken.size(), 2u);  // the ROS copies dropped
  EXPECT_EQ(sub.droppedCopies(), 2u);
}

// DeferObservers::later (the fused chain's intermediate signals): work run at the scope's end, in
// order with the held publishes, its owner kept alive until then; outside a scope at once.
TEST_F(IntraTopic, LaterWorkRunsAtTheScopesEndInOrderKeepingItsOwner) {
  IntraPublisher<Command> pub(nh_, "later", 10);
  Taken observed;
  SerialInlineQueue observer_queue(
      ros::getGlobalCallbackQueue());  // runs the observer inside roscpp's publish
  ros::Subscriber observer = observe("later", 10, observed, &observer_queue);
  ASSERT_TRUE(waitFor([&] { return pub.getNumSubscribers() > 0; })) << "no ROS link";
  struct Owner {
    Taken* observed;
    std::vector<std::size_t>* seen;  // what the observer had when the work ran
  };
  std::vector<std::size_t> seen;
  const auto run = [](void* p) {
    auto* o = static_cast<Owner*>(p);
    o->seen->push_back(o->observed->size());
  };
  std::weak_ptr<Owner> weak;
  {
    DeferObservers scope;
    pub.publish(command(1));  // the observer's copy held, ahead of the work
    {
      auto owner = std::make_shared<Owner>(Owner{&observed, &seen});
      weak = owner;
      DeferObservers::later(owner, run);
    }
    EXPECT_FALSE(weak.expired()) << "the scope does not keep the work's owner";
    EXPECT_TRUE(seen.empty()) << "the work ran inside the scope";
  }
  EXPECT_EQ(seen, (std::vector<std::size_t>{1})) << "not run, or before the message held ahead";
  EXPECT_TRUE(weak.expired()) << "the owner outlived its work";
  DeferObservers::later(std::make_shared<Owner>(Owner{&observed, &seen}), run);
  EXPECT_EQ(seen, (std::vector<std::size_t>{1, 1})) << "outside a scope the work runs at once";
}

TEST_F(IntraTopic, NoCallbackAfterShutdown) {
  IntraPublisher<Command> pub(nh_, "shutdown", 10);
  Taken taken;
  Sub sub;
  take(sub, "shutdown", 10, taken);
  DeferObservers scope;
  pub.publish(command(1));
  sub.shutdown();
  pub.publish(command(2));
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  ASSERT_EQ(taken.size(), 1u);
  EXPECT_EQ(taken.cycles[0], 1u);
}

TEST_F(IntraTopic, ShutdownWaitsForACallbackRunningOnAnotherThread) {
  IntraPublisher<Command> pub(nh_, "busy", 10);
  Gate running;
  Sub sub;
  sub.subscribe(
      nh_, "busy", 10, [&](const Command::ConstPtr&) { running.arrive(); },
      IntraLinks::kDirectAndRos, ros::TransportHints(), &queue_);
  std::thread publisher([&] {
    DeferObservers scope;
    pub.publish(command(1));
  });
  running.waitArrived();
  std::atomic<bool> shut{false};
  std::thread closer([&] {
    sub.shutdown();
    shut = true;
  });
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  EXPECT_FALSE(shut) << "shutdown() returned while the callback ran";
  running.open();
  closer.join();
  publisher.join();
  EXPECT_TRUE(shut);
}

// A held publish borrows its IntraPublisher's ros::Publisher: the IntraPublisher, going while
// another thread's scope holds one of its messages, waits for that scope's end, where the message
// is published through ROS (to an observer in this process, on an inline queue).
TEST_F(IntraTopic, APublisherGoingWaitsForTheScopesThatHoldItsPublishes) {
  auto pub = std::make_unique<IntraPublisher<Command>>(nh_, "borrowed", 10);
  Taken observed;
  SerialInlineQueue observer_queue(ros::getGlobalCallbackQueue());
  ros::Subscriber observer = observe("borrowed", 10, observed, &observer_queue);
  ASSERT_TRUE(waitFor([&] { return pub->getNumSubscribers() > 0; })) << "no ROS link";
  Gate held;
  std::thread publisher([&] {
    DeferObservers scope;
    pub->publish(command(3));
    held.arrive();
  });  // the scope ends: the held publish
  held.waitArrived();
  std::atomic<bool> gone{false};
  std::thread closer([&] {
    pub.reset();
    gone = true;
  });
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  EXPECT_FALSE(gone) << "the IntraPublisher went while a scope held its publish";
  EXPECT_EQ(observed.size(), 0u);
  held.open();
  publisher.join();
  closer.join();
  EXPECT_TRUE(gone);
  ASSERT_EQ(observed.size(), 1u) << "the held publish was not made";
  EXPECT_EQ(observed.cycles[0], 3u);
  // With no scope open, it goes at once.
  auto idle = std::make_unique<IntraPublisher<Command>>(nh_, "borrowed", 10);
  const auto before = std::chrono::steady_clock::now();
  idle.reset();
  EXPECT_LT(std::chrono::steady_clock::now() - before, std::chrono::seconds(1));
}

}  // namespace
}  // namespace pmfbc_motion

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_intra_topic");
  ros::AsyncSpinner spinner(
      1);  // the global queue (the inline queues' fallback), roscpp's own work
  spinner.start();
  const int result = RUN_ALL_TESTS();
  ros::shutdown();
  return result;
}
