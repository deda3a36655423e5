// SerialInlineQueue (the controllers' inline dispatch): callbacks run at once on the adding thread,
// one at a time in arrival order, and no thread ever waits for another one in addCallback (the
// deadlock the queue exists to avoid: roscpp delivers intra-process messages holding its
// publication lock, which a callback running elsewhere may need). And the direct links' call at
// once (callNow, direct_call_queue.hpp) on it and on the bridge's CycleThreadQueue.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <functional>
#include <future>
#include <mutex>
#include <stdexcept>
#include <thread>
#include <vector>

#include <ros/callback_queue.h>

#include "../../src/ros/cycle_thread_queue.hpp"
#include "../../src/ros/function_callback.hpp"
#include "../../src/ros/serial_inline_queue.hpp"

namespace pmfbc_motion {
namespace {

using namespace std::chrono_literals;

// roscpp's addCallback inside one of the stack's own publishes (own_publish.hpp), where the queue
// runs callbacks at once: what every test below but the outside ones does.
void addInPublish(SerialInlineQueue& q, const ros::CallbackInterfacePtr& callback,
                  std::uint64_t owner) {
  const OwnPublish mark;
  q.addCallback(callback, owner);
}

class SerialInlineQueueTest : public testing::Test {
 protected:
  ros::CallbackQueue fallback_;  // plays the nodelet manager's queue
  SerialInlineQueue q{&fallback_};
};

TEST_F(SerialInlineQueueTest, RunsACallbackAtOnceOnTheThreadThatAddsIt) {
  std::thread::id ran_on;
  addInPublish(q, FunctionCallback::of([&] { ran_on = std::this_thread::get_id(); }), 1);
  EXPECT_EQ(ran_on, std::this_thread::get_id());
}

TEST_F(SerialInlineQueueTest, NeverWaitsForAnotherThreadThatThreadRunsTheCallback) {
  std::mutex publication_lock;  // plays roscpp's: held by the adder, needed by the running callback
  std::promise<void> first_started;
  std::vector<int> order;
  std::thread::id second_ran_on;
  // Held before the runner starts, so that its callback is still running when the second comes.
  std::unique_lock<std::mutex> held(publication_lock);
  std::thread runner([&] {
    addInPublish(q, FunctionCallback::of([&] {
                   first_started.set_value();
                   std::lock_guard<std::mutex> lock(publication_lock);  // publishes its output
                   order.push_back(1);
                 }),
                 1);
  });
  first_started.get_future().wait();
  auto added = std::async(std::launch::async, [&] {
    addInPublish(q, FunctionCallback::of([&] {
                   second_ran_on = std::this_thread::get_id();
                   order.push_back(2);
                 }),
                 2);
  });
  // A queue that waited for the running callback would deadlock here (it waits for our lock).
  ASSERT_EQ(added.wait_for(5s), std::future_status::ready) << "addCallback waited for the runner";
  EXPECT_TRUE(order.empty()) << "the second callback ran before the first finished";
  held.unlock();
  const std::thread::id runner_id = runner.get_id();
  runner.join();
  EXPECT_EQ(order, (std::vector<int>{1, 2}));
  EXPECT_EQ(second_ran_on, runner_id) << "the running thread takes what arrived meanwhile";
  EXPECT_EQ(q.handedOver(), 1u) << "the second callback, run by the runner, is counted";
}

TEST_F(SerialInlineQueueTest, ACallbackAddedFromInsideACallbackIsNotCountedAsHandedOver) {
  int ran = 0;
  addInPublish(q, FunctionCallback::of([&] {
                 ++ran;
                 addInPublish(q, FunctionCallback::of([&] { ++ran; }), 2);  // runs after this one
               }),
               1);
  EXPECT_EQ(ran, 2);
  EXPECT_EQ(q.handedOver(), 0u) << "the same thread ran it";
}

// What the callbacks of several threads saw: how many ran at once at most, and each thread's in
// the order they ran (written only inside callbacks, which the queue serialises).
struct Serialised {
  explicit Serialised(int threads) : seen(threads) {}
  void take(int thread, int i) {
    const int now = ++inside;
    int m = most_inside.load();
    while (now > m && !most_inside.compare_exchange_weak(m, now)) {
    }
    seen[thread].push_back(i);
    --inside;
  }
  // One at a time, none lost, each thread's `each` in its order.
  void check(int each) {
    EXPECT_EQ(most_inside.load(), 1) << "two callbacks ran at once";
    for (std::size_t t = 0; t < seen.size(); ++t) {
      ASSERT_EQ(seen[t].size(), static_cast<std::size_t>(each)) << "callbacks lost, thread " << t;
      for (int i = 0; i < each; ++i) ASSERT_EQ(seen[t][i], i) << "out of order, thread " << t;
    }
  }
  std::atomic<int> inside{0};
  std::atomic<int> most_inside{0};
  std::vector<std::vector<int>> seen;
};

TEST_F(SerialInlineQueueTest, RunsCallbacksOneAtATimeAndEachThreadsInItsOrder) {
  constexpr int kThreads = 4;
  constexpr int kEach = 5000;
  Serialised ran(kThreads);
  std::vector<std::thread> threads;
  for (int t = 0; t < kThreads; ++t)
    threads.emplace_back([&, t] {
      for (int i = 0; i < kEach; ++i)
        addInPublish(q, FunctionCallback::of([&, t, i] { ran.take(t, i); }),
                     static_cast<std::uint64_t>(t + 1));
    });
  for (std::thread& th : threads) th.join();
  ran.check(kEach);
}

TEST_F(SerialInlineQueueTest, RemoveByIdForgetsWhatWaitsAndWaitsForWhatRuns) {
  std::promise<void> started;
  std::promise<void> release;
  std::shared_future<void> released = release.get_future().share();
  std::atomic<bool> first_done{false};
  std::atomic<bool> forgotten_ran{false};
  std::atomic<bool> kept_ran{false};
  std::thread runner([&] {
    addInPublish(q, FunctionCallback::of([&] {
                   started.set_value();
                   released.wait();
                   first_done = true;
                 }),
                 7);
  });
  started.get_future().wait();
  addInPublish(q, FunctionCallback::of([&] { forgotten_ran = true; }),
               8);  // left to the runner: pending
  addInPublish(q, FunctionCallback::of([&] { kept_ran = true; }), 9);
  q.removeByID(8);
  auto removed = std::async(std::launch::async, [&] { q.removeByID(7); });
  EXPECT_EQ(removed.wait_for(100ms), std::future_status::timeout)
      << "removeByID returned while its owner's callback still ran";
  release.set_value();
  ASSERT_EQ(removed.wait_for(5s), std::future_status::ready);
  EXPECT_TRUE(first_done);
  runner.join();
  EXPECT_FALSE(forgotten_ran) << "a removed owner's pending callback ran";
  EXPECT_TRUE(kept_ran);
}

TEST_F(SerialInlineQueueTest, ACallbackThatSaysTryAgainRunsAtTheNextArrival) {
  int calls = 0;
  addInPublish(q, boost::make_shared<FunctionCallback>([&] {
                 return ++calls == 1 ? ros::CallbackInterface::TryAgain
                                     : ros::CallbackInterface::Success;
               }),
               1);
  EXPECT_EQ(calls, 1);
  bool next_ran = false;
  addInPublish(q, FunctionCallback::of([&] { next_ran = true; }), 2);
  EXPECT_EQ(calls, 2);
  EXPECT_TRUE(next_ran);
}

TEST_F(SerialInlineQueueTest, ACallbackThatThrowsLeavesTheQueueUsable) {
  addInPublish(q, FunctionCallback::of([] { throw std::runtime_error("boom"); }), 1);
  bool ran = false;
  addInPublish(q, FunctionCallback::of([&] { ran = true; }), 2);
  EXPECT_TRUE(ran);
}

TEST_F(SerialInlineQueueTest, PostedWorkRunsInTheSameOrder) {
  std::vector<int> order;
  q.post([&] { order.push_back(1); }, 3);
  addInPublish(q, FunctionCallback::of([&] { order.push_back(2); }), 4);
  EXPECT_EQ(order, (std::vector<int>{1, 2}));
}

// A direct link's delivery (callNow): at once when the queue is idle, nothing when it is not.
void record(void* ran) {
  *static_cast<std::thread::id*>(ran) = std::this_thread::get_id();
}

// Outside this stack's own publishes (roscpp's poll thread with a message from another process):
// the callback is left to the fallback queue, not run on the adding thread.
TEST_F(SerialInlineQueueTest, ACallbackAddedOutsideAnOwnPublishRunsOnTheFallbackQueue) {
  std::thread::id ran_on;
  std::thread([&] {
    q.addCallback(FunctionCallback::of([&] { ran_on = std::this_thread::get_id(); }), 1);
  }).join();
  EXPECT_EQ(ran_on, std::thread::id()) << "ran on the thread that added it";
  fallback_.callAvailable();
  EXPECT_EQ(ran_on, std::this_thread::get_id()) << "not run by the fallback queue";
  EXPECT_EQ(q.fromOutside(), 1u);
  std::thread::id idle;
  EXPECT_TRUE(q.callNow(2, &record, &idle)) << "the queue was left busy";
}

// The deadlock of a callback run inline on roscpp's poll thread: the poll thread holds a
// subscription's lock while it adds the callback, which publishes (the publication lock); a
// publisher in this process holds the publication lock and then needs that subscription's lock
// (roscpp's order). The poll thread must come back at once, its callback run later where no lock is
// held. (Timed locks: a deadlock fails the test instead of hanging it.)
TEST_F(SerialInlineQueueTest, APollThreadHoldingASubscriptionLockNeverRunsACallbackThatPublishes) {
  std::timed_mutex publication;
  std::timed_mutex subscription;
  std::promise<void> publication_held;
  std::promise<void> subscription_held;
  std::atomic<bool> published{false};
  std::atomic<bool> callback_blocked{false};
  const auto callback = FunctionCallback::of([&] {
    if (!publication.try_lock_for(1s)) {
      callback_blocked = true;
      return;
    }
    published = true;
    publication.unlock();
  });
  bool publisher_got_subscription = false;
  std::thread publisher([&] {
    std::unique_lock<std::timed_mutex> pub(publication);
    publication_held.set_value();
    subscription_held.get_future().wait();
    std::unique_lock<std::timed_mutex> sub(subscription, 1s);
    publisher_got_subscription = sub.owns_lock();
  });
  publication_held.get_future().wait();
  std::thread poll([&] {
    std::lock_guard<std::timed_mutex> sub(subscription);
    subscription_held.set_value();
    q.addCallback(callback, 1);         // no OwnPublish: a message from another process
    std::this_thread::sleep_for(50ms);  // still holding the subscription, as roscpp may
  });
  poll.join();
  publisher.join();
  EXPECT_TRUE(publisher_got_subscription) << "the publisher waited for the poll thread";
  EXPECT_FALSE(callback_blocked) << "the callback ran on the poll thread, under its lock";
  EXPECT_FALSE(published) << "run before the fallback queue ran it";
  fallback_.callAvailable();
  EXPECT_TRUE(published);
}

// What came from outside and waits for the fallback runs first when the next callback comes from
// inside a publish: the order of arrival holds whichever thread runs the queue.
TEST_F(SerialInlineQueueTest, CallbacksFromOutsideAndInsideRunInArrivalOrder) {
  std::vector<int> order;
  std::thread([&] { q.addCallback(FunctionCallback::of([&] { order.push_back(1); }), 1); }).join();
  addInPublish(q, FunctionCallback::of([&] { order.push_back(2); }), 2);
  EXPECT_EQ(order, (std::vector<int>{1, 2}));
  fallback_.callAvailable();  // its drain finds nothing left
  EXPECT_EQ(order, (std::vector<int>{1, 2}));
}

// A queue that goes (its nodelet unloaded) before the fallback ran its drain leaves nothing
// behind on the fallback queue that would reach it.
TEST_F(SerialInlineQueueTest, AQueueGoneBeforeItsFallbackRanLeavesNothingThere) {
  bool ran = false;
  {
    SerialInlineQueue gone(&fallback_);
    gone.addCallback(FunctionCallback::of([&] { ran = true; }), 1);
  }
  fallback_.callAvailable();
  EXPECT_FALSE(ran);
  EXPECT_TRUE(fallback_.isEmpty());
}

TEST_F(SerialInlineQueueTest, CallNowRunsAtOnceWhenIdleAndThenWhatOthersAddedMeanwhile) {
  std::thread::id ran_on;
  EXPECT_TRUE(q.callNow(7, &record, &ran_on));
  EXPECT_EQ(ran_on, std::this_thread::get_id());
  // Another thread adds while the direct call runs: this thread runs it before callNow returns.
  struct Context {
    SerialInlineQueue* q;
    std::thread::id added_ran_on;
    int order = 0, direct_at = 0, added_at = 0;
  } c{&q, {}};
  auto call = [](void* p) {
    auto* c = static_cast<Context*>(p);
    c->direct_at = ++c->order;
    std::thread([c] {
      addInPublish(*c->q, FunctionCallback::of([c] {
        c->added_ran_on = std::this_thread::get_id();
        c->added_at = ++c->order;
      }),
                   8);
    }).join();
  };
  EXPECT_TRUE(q.callNow(7, call, &c));
  EXPECT_EQ(c.direct_at, 1);
  EXPECT_EQ(c.added_at, 2) << "the callback added meanwhile was not run before callNow returned";
  EXPECT_EQ(c.added_ran_on, std::this_thread::get_id());
  EXPECT_EQ(q.handedOver(), 1u);
}

TEST_F(SerialInlineQueueTest, CallNowRunsNothingWhileAnotherThreadRunsTheQueueOrACallbackWaits) {
  std::promise<void> started;
  std::promise<void> release;
  std::shared_future<void> released = release.get_future().share();
  std::thread runner([&] {
    addInPublish(q, FunctionCallback::of([&] {
                   started.set_value();
                   released.wait();
                 }),
                 1);
  });
  started.get_future().wait();
  std::thread::id ran_on;
  EXPECT_FALSE(q.callNow(2, &record, &ran_on)) << "ran beside the running callback";
  EXPECT_EQ(ran_on, std::thread::id()) << "callNow ran its call although it said no";
  release.set_value();
  runner.join();
  // A callback kept for later (it answered TryAgain) waits: a direct call must not overtake it.
  bool again = true;
  addInPublish(q, boost::make_shared<FunctionCallback>([&] {
                 return again ? ros::CallbackInterface::TryAgain : ros::CallbackInterface::Success;
               }),
               3);
  EXPECT_FALSE(q.callNow(2, &record, &ran_on)) << "overtook a waiting callback";
  again = false;
  EXPECT_FALSE(q.callNow(2, &record, &ran_on)) << "the kept callback waits for the next arrival";
  bool next_ran = false;
  addInPublish(q, FunctionCallback::of([&] { next_ran = true; }), 4);  // the kept one, then this
  EXPECT_TRUE(next_ran);
  EXPECT_TRUE(q.callNow(2, &record, &ran_on)) << "idle again";
  EXPECT_EQ(ran_on, std::this_thread::get_id());
}

// Direct calls and queued callbacks from several threads at once, as a link delivers (callNow,
// else addCallback): one at a time, none lost, each thread's in its order. The idle direct call
// takes no lock, so this is the race between its release and another thread's addition.
struct Mixed {
  Serialised* ran;
  int t, i;
  static void run(void* p) {
    auto* m = static_cast<Mixed*>(p);
    m->ran->take(m->t, m->i);
  }
};

TEST_F(SerialInlineQueueTest, DirectCallsAndQueuedCallbacksFromManyThreadsRunOneAtATimeInOrder) {
  constexpr int kThreads = 4;
  constexpr int kEach = 20000;
  Serialised ran(kThreads);
  std::atomic<int> direct{0};
  std::vector<std::thread> threads;
  for (int t = 0; t < kThreads; ++t)
    threads.emplace_back([&, t] {
      for (int i = 0; i < kEach; ++i) {
        Mixed m{&ran, t, i};
        const auto owner = static_cast<std::uint64_t>(t + 1);
        if (i % 3 != 0 && q.callNow(owner, &Mixed::run, &m)) {
          ++direct;
          continue;
        }
        addInPublish(q, FunctionCallback::of([m]() mutable { Mixed::run(&m); }), owner);
      }
    });
  for (std::thread& th : threads) th.join();
  ran.check(kEach);
  EXPECT_GT(direct.load(), 0) << "no direct call ran: the test did not test them";
  std::thread::id ran_on;
  EXPECT_TRUE(q.callNow(9, &record, &ran_on)) << "the queue was left busy";
}

// removeByID() waits for a direct call of its owner running on another thread, and returns at once
// from inside one.
TEST_F(SerialInlineQueueTest, RemoveByIdWaitsForADirectCallRunningElsewhere) {
  struct Context {
    SerialInlineQueue* q;
    std::promise<void> started;
    std::shared_future<void> released;
    std::atomic<bool> done{false};
    bool removed_inside = false;
  } c;
  c.q = &q;
  std::promise<void> release;
  c.released = release.get_future().share();
  auto call = [](void* p) {
    auto* c = static_cast<Context*>(p);
    c->q->removeByID(5);  // from inside its own call: returns
    c->removed_inside = true;
    c->started.set_value();
    c->released.wait();
    c->done = true;
  };
  std::thread runner([&] { EXPECT_TRUE(q.callNow(5, call, &c)); });
  c.started.get_future().wait();
  auto removed = std::async(std::launch::async, [&] { q.removeByID(5); });
  EXPECT_EQ(removed.wait_for(100ms), std::future_status::timeout)
      << "removeByID returned while its owner's direct call still ran";
  release.set_value();
  ASSERT_EQ(removed.wait_for(5s), std::future_status::ready);
  EXPECT_TRUE(c.done);
  EXPECT_TRUE(c.removed_inside);
  runner.join();
}

TEST(CycleThreadQueue, CallNowRunsAtOnceOnTheCycleThreadOnly) {
  ros::CallbackQueue others;
  CycleThreadQueue q(others);
  std::thread::id ran_on;
  std::thread([&] {
    q.setCycleThread();
    EXPECT_TRUE(q.callNow(1, &record, &ran_on));
    EXPECT_EQ(ran_on, std::this_thread::get_id());
  }).join();
  ran_on = std::thread::id();
  EXPECT_FALSE(q.callNow(1, &record, &ran_on)) << "ran on a thread that is not the cycle thread";
  EXPECT_EQ(ran_on, std::thread::id());
}

}  // namespace
}  // namespace pmfbc_motion
