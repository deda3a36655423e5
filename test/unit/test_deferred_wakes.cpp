// Doorbell and DeferWakes (deferred_wakes.hpp) and the DoorbellQueue of OwnCallbackQueue: a ring
// from within a DeferWakes scope wakes nobody until the scope's end (the bridge's cycle thread,
// publishing feedback until the commands are in), and is then not lost; in a kRun scope (lockstep)
// the consumer's work runs on the scope's thread at its end, never at once with the consumer's.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <future>
#include <memory>
#include <thread>

#include "../../src/ros/deferred_wakes.hpp"
#include "../../src/ros/function_callback.hpp"
#include "../../src/ros/own_callback_queue.hpp"

namespace pmfbc_motion {
namespace {

using namespace std::chrono_literals;

TEST(Doorbell, ARingOutsideAScopeWakesAWaiterAtOnce) {
  auto bell = std::make_shared<Doorbell>();
  auto woken = std::async(std::launch::async, [&] { return bell->wait(10s); });
  std::this_thread::sleep_for(10ms);
  bell->ring();
  EXPECT_TRUE(woken.get());
  EXPECT_FALSE(bell->wait(0ms)) << "a ring is consumed by the wait it ends";
}

TEST(Doorbell, ARingInAScopeIsHeldUntilTheScopeEnds) {
  auto bell = std::make_shared<Doorbell>();
  {
    DeferWakes defer;
    EXPECT_TRUE(DeferWakes::active());
    bell->ring();
    bell->ring();
    EXPECT_FALSE(std::async(std::launch::async, [&] { return bell->wait(0ms); }).get())
        << "rung within the scope";
  }
  EXPECT_FALSE(DeferWakes::active());
  EXPECT_TRUE(std::async(std::launch::async, [&] { return bell->wait(0ms); }).get())
      << "the scope's end did not ring";
  EXPECT_FALSE(bell->wait(0ms)) << "two rings within one scope rang twice";
}

TEST(Doorbell, NestedScopesRingAtTheOutermostEnd) {
  auto bell = std::make_shared<Doorbell>();
  {
    DeferWakes outer;
    {
      DeferWakes inner;
      bell->ring();
    }
    EXPECT_FALSE(bell->wait(0ms)) << "rung at the inner scope's end";
  }
  EXPECT_TRUE(bell->wait(0ms));
}

TEST(Doorbell, FlushRingsWhatWasNotedAndTheScopeGoesOnDeferring) {
  auto a = std::make_shared<Doorbell>();
  auto b = std::make_shared<Doorbell>();
  DeferWakes defer;
  a->ring();
  DeferWakes::flush();
  EXPECT_TRUE(a->wait(0ms));
  b->ring();
  EXPECT_FALSE(b->wait(0ms)) << "flush() ended the deferral";
  DeferWakes::flush();
  EXPECT_TRUE(b->wait(0ms));
  EXPECT_FALSE(a->wait(0ms)) << "flushed twice";
}

TEST(Doorbell, ANotedDoorbellIsHeldWeaklySoADestroyedOneIsSkipped) {
  std::weak_ptr<Doorbell> gone;
  auto kept = std::make_shared<Doorbell>();
  {
    DeferWakes defer;
    auto bell = std::make_shared<Doorbell>();
    gone = bell;
    bell->ring();
    kept->ring();
    bell.reset();  // its queue destroyed (a nodelet unloaded) before the scope ends
  }
  EXPECT_TRUE(gone.expired()) << "the scope kept the doorbell alive";
  EXPECT_TRUE(kept->wait(0ms)) << "the live doorbell noted with it was not rung";
}

TEST(Doorbell, AnotherThreadsScopeDoesNotDeferThisThreadsRing) {
  auto bell = std::make_shared<Doorbell>();
  std::promise<void> in_scope, done;
  std::thread other([&] {
    DeferWakes defer;
    in_scope.set_value();
    done.get_future().wait();
  });
  in_scope.get_future().wait();
  bell->ring();
  EXPECT_TRUE(bell->wait(0ms));
  done.set_value();
  other.join();
}

TEST(DoorbellQueue, ACallbackAddedInAScopeWakesTheConsumerOnlyAtTheScopesEnd) {
  DoorbellQueue q;
  std::atomic<int> ran{0};
  {
    DeferWakes defer;
    q.addCallback(FunctionCallback::of([&] { ++ran; }), 1);
    EXPECT_FALSE(std::async(std::launch::async, [&] { return q.waitForRing(0us); }).get());
  }
  EXPECT_TRUE(std::async(std::launch::async, [&] { return q.waitForRing(10s); }).get());
  q.callAvailable();
  EXPECT_EQ(ran, 1);
}

TEST(DoorbellQueue, APollingConsumersQueueRingsNobodyAndStillRunsItsCallbacks) {
  DoorbellQueue q;
  q.setRing(false);
  int ran = 0;
  q.addCallback(FunctionCallback::of([&] { ++ran; }), 1);
  EXPECT_FALSE(q.waitForRing(0us));
  q.callAvailable();
  EXPECT_EQ(ran, 1);
}

TEST(DoorbellQueue, RemoveByIdForgetsThatOwnersCallbacks) {
  DoorbellQueue q;
  int ran = 0;
  q.addCallback(FunctionCallback::of([&] { ran += 1; }), 1);
  q.addCallback(FunctionCallback::of([&] { ran += 10; }), 2);
  q.removeByID(1);
  q.callAvailable();
  EXPECT_EQ(ran, 10);
}

TEST(DoorbellQueue, AKRunScopeRunsTheCallbacksOnItsThreadAtItsEndAndWakesNobody) {
  DoorbellQueue q;
  std::thread::id ran_on;
  int ran = 0;
  {
    DeferWakes defer(DeferWakes::kRun);
    q.addCallback(FunctionCallback::of([&] {
                    ++ran;
                    ran_on = std::this_thread::get_id();
                  }),
                  1);
    EXPECT_EQ(ran, 0) << "run before the scope's end";
  }
  EXPECT_EQ(ran, 1);
  EXPECT_EQ(ran_on, std::this_thread::get_id());
  EXPECT_FALSE(std::async(std::launch::async, [&] { return q.waitForRing(0us); }).get())
      << "the consumer was woken as well";
  q.callAvailable();
  EXPECT_EQ(ran, 1) << "a callback ran twice";
}

TEST(DoorbellQueue, ANestedScopeKeepsTheOutermostScopesMode) {
  DoorbellQueue q;
  int ran = 0;
  {
    DeferWakes outer;  // kRing
    {
      DeferWakes inner(DeferWakes::kRun);
      q.addCallback(FunctionCallback::of([&] { ++ran; }), 1);
    }
  }
  EXPECT_EQ(ran, 0) << "run by a ring scope";
  EXPECT_TRUE(q.waitForRing(0us));
  q.callAvailable();
  EXPECT_EQ(ran, 1);
}

TEST(DoorbellQueue, AKRunScopeLeavesTheWorkToAConsumerRunningItElsewhereAndRingsIt) {
  DoorbellQueue q;
  std::promise<void> started;
  std::promise<void> release;
  std::atomic<int> running{0};
  std::atomic<int> most{0};
  std::atomic<int> second{0};
  q.addCallback(FunctionCallback::of([&] {
                  ++running;
                  started.set_value();
                  release.get_future().wait();  // a long callback: a service
                  --running;
                }),
                1);
  std::thread consumer([&] { q.callAvailable(); });
  started.get_future().wait();
  {
    DeferWakes defer(DeferWakes::kRun);
    q.addCallback(FunctionCallback::of([&] {
                    most = std::max(most.load(), ++running);
                    --running;
                    ++second;
                  }),
                  1);
  }  // does not wait for the consumer
  EXPECT_EQ(second, 0) << "run at once with the consumer's callback";
  release.set_value();
  consumer.join();
  EXPECT_TRUE(q.waitForRing(0us)) << "the consumer was not rung";
  q.callAvailable();
  EXPECT_EQ(second, 1);
  EXPECT_EQ(most, 1) << "two callbacks of the queue ran at once";
}

}  // namespace
}  // namespace pmfbc_motion
