// The per-cycle topics between nodelets of one process (feedback -> the controllers -> the
// commands), delivered directly; everybody else gets them through ROS, after the cycle's critical
// path.
//
// roscpp's delivery costs the publishing thread, per message: its process-wide publication lock,
// the topic looked up by name, the subscriber links, and per subscriber a deserializer and a queue
// item allocated. On the realtime bridge's thread, cold after each period's sleep, that was most of
// the time from publishing feedback(k) to holding the commands (16 us for the first axis, 6 us for
// the second, against ~1.5 us for the computation alone: benchmark/pipeline_core).
//
// Within a DeferObservers scope on the publishing thread (the realtime and HAL bridge opens one
// around publishing feedback(k) and taking the commands), an IntraPublisher hands each message
// first to the IntraSubscribers of its topic in this process (a process-wide table by topic name
// and message type), into each one's callback queue: the same message, no copy, no serialization.
// A block dispatched inline (SerialInlineQueue) computes it at once on the publisher's thread; the
// bridge's command queue takes it when the cycle thread runs it. Where the subscriber's queue can
// run the callback at once (DirectCallQueue: an idle inline queue, the bridge's on its cycle
// thread), the delivery calls it directly, with no callback object allocated or queued; otherwise
// it queues one. The message's ROS publish, for every other subscriber (the observers in this
// process: contour monitor, trajectory generator; rostopic, rosbag, other processes), waits for the
// scope's end. Outside a scope an IntraPublisher
// is a ros::Publisher: in lockstep, where the whole cycle is one thread's serial work and
// throughput counts, the direct delivery plus roscpp's copy (below) cost more than roscpp alone
// (lockstep 16,900 -> 13,800 cycles/s, three pairs, when the bridge opened the scope in lockstep
// too).
//
// An IntraSubscriber takes its topic through ROS as usual (IntraLinks::kRos), or directly from the
// IntraPublishers in this process and through ROS from everyone else (kDirectAndRos: a controller
// dispatched inline, the drive bridge's commands). The copy roscpp then delivers of a message the
// subscriber already had directly (the same message object) is dropped, so each message is taken
// once, whoever publishes it (a relay, rostopic pub, a test, a process of its own). The ROS graph
// is as without the direct links; what they cost is roscpp's delivery of that copy, after the
// critical path.
//
// Lifetime: a subscriber's link is cut once no delivery is adding to the subscriber's queue (each
// counts itself on the link); then the queue forgets what is left (removeByID, which for
// SerialInlineQueue also waits for a callback running elsewhere). So no callback of a subscriber
// runs once shutdown() (or its destructor) has returned. A publisher's ROS publishes held in a
// scope use it in place (no copy of the ros::Publisher): its destructor waits until the scopes
// open then have closed (DeferObservers::drain).
#pragma once

#include <ros/callback_queue.h>
#include <ros/callback_queue_interface.h>
#include <ros/ros.h>

#include <boost/make_shared.hpp>
#include <boost/shared_ptr.hpp>

#include <array>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <type_traits>
#include <vector>

#include "direct_call_queue.hpp"
#include "own_publish.hpp"

namespace pmfbc_motion {

// Holds the calling thread's observer publishes (IntraPublisher, publishObserved) until its end;
// scopes nest, the outermost publishes, in order. Nothing is allocated per cycle once the thread's
// list has grown to the cycle's size.
class DeferObservers {
 public:
  DeferObservers() {
    State& s = state();
    if (s.depth++ == 0) s.count();
  }
  ~DeferObservers() {
    State& s = state();
    if (s.depth == 1) flush();
    if (--s.depth == 0) s.count();
  }
  DeferObservers(const DeferObservers&) = delete;
  DeferObservers& operator=(const DeferObservers&) = delete;

  // Publishes `m` on `pub` now, or at the end of the calling thread's scope (on a copy of `pub`).
  template <typename M>
  static void publish(const ros::Publisher& pub, const boost::shared_ptr<const M>& m) {
    State& s = state();
    if (s.depth == 0) return publishOwn(pub, m);
    s.held.emplace_back(pub, m, &publishAs<M>);
  }
  // The same for an IntraPublisher's `pub`, and within a scope deliver(m) first, at once: one
  // look at the thread's state for both. The held publish borrows `pub` (no copy: a copy is a call
  // into roscpp and a cold reference count per hop, a few per cent of the realtime window), which
  // stays until the publish is done: its IntraPublisher waits for drain() before it goes.
  template <typename M, typename Deliver>
  static void publishBorrowed(const ros::Publisher& pub, const boost::shared_ptr<const M>& m,
                              const Deliver& deliver) {
    State& s = state();
    if (s.depth == 0) return pub.publish(m);
    deliver(m);  // may add held publishes of its own (the blocks computed inline): before this one
    s.held.emplace_back(&pub, m, &publishAs<M>);
  }
  // Runs run(owner.get()) now, or at the end of the calling thread's scope, keeping `owner` alive
  // until then: for observers' messages built from values their owner keeps, so that neither the
  // messages nor their publishes are paid for inside the scope.
  static void later(const std::shared_ptr<void>& owner, void (*run)(void*)) {
    State& s = state();
    if (s.depth == 0) return run(owner.get());
    s.held.emplace_back(owner, run);
  }
  // Returns once no scope open when it was called, on any thread, still holds publishes: the
  // borrowed publishers of those scopes may go then (an IntraPublisher's destructor; its owner
  // publishes nothing more by then). Not to be called inside a scope: it waits holding the list
  // of threads, and another thread draining meanwhile would wait for this one's scope. (The
  // publishers go with their nodelets, on the manager's threads, which open no scope.)
  static void drain();

 private:
  // Publishes what this thread holds, and what those publishes add meanwhile (called at depth 1,
  // so they are appended, not flushed again).
  static void flush();
  template <typename M>
  static void publishAs(const ros::Publisher& p, const boost::shared_ptr<const void>& v) {
    p.publish(boost::static_pointer_cast<const M>(v));
  }
  // A message to publish, on a borrowed publisher or a copy of one, or work to run (later()).
  // Made in place: ros::Publisher has no move constructor.
  struct Held {
    using Publish = void (*)(const ros::Publisher&, const boost::shared_ptr<const void>&);
    Held(const ros::Publisher* p, const boost::shared_ptr<const void>& m, Publish f)
        : borrowed(p), message(m), publish(f) {}
    Held(const ros::Publisher& p, const boost::shared_ptr<const void>& m, Publish f)
        : copy(p), message(m), publish(f) {}
    Held(const std::shared_ptr<void>& o, void (*r)(void*)) : owner(o), run(r) {}
    const ros::Publisher* borrowed = nullptr;
    std::optional<ros::Publisher> copy;
    boost::shared_ptr<const void> message;
    Publish publish = nullptr;
    std::shared_ptr<void> owner;
    void (*run)(void*) = nullptr;
  };
  // A thread's scopes. `scopes` counts the openings and closings of its outermost scope (odd while
  // one is open), for drain() on other threads; written by this thread only, a plain store on
  // x86. Every State is listed (intra_topic.cpp) while its thread lives.
  struct State {
    State();
    ~State();
    State(const State&) = delete;
    State& operator=(const State&) = delete;
    void count() {  // the outermost scope opens or closes
      scopes.store(scopes.load(std::memory_order_relaxed) + 1, std::memory_order_release);
    }
    int depth = 0;
    std::atomic<std::uint64_t> scopes{0};
    std::vector<Held> held;
  };
  // The calling thread's state: a function call and one initial-exec TLS load (thread_state.hpp).
  static State& state();
};

// A publish for observers (a block's state, an intermediate signal): now, or at the end of the
// calling thread's DeferObservers scope.
template <typename M>
void publishObserved(const ros::Publisher& pub, const boost::shared_ptr<M>& m) {
  DeferObservers::publish<typename std::remove_const<M>::type>(pub, m);
}

// What the table of channels holds: one per resolved topic name and message type.
class IntraChannelBase {
 public:
  virtual ~IntraChannelBase() = default;
};

// The table of channels, process-wide (intra_topic.cpp): the channel of `key`, made by `make` when
// there is none (a channel lives while a publisher or subscriber holds it).
std::shared_ptr<IntraChannelBase> intraChannel(
    const std::string& key, const std::function<std::shared_ptr<IntraChannelBase>()>& make);

template <typename M>
class IntraChannel : public IntraChannelBase {
 public:
  using Callback = std::function<void(const boost::shared_ptr<const M>&)>;
  // A subscriber's link. A delivery counts itself in `deliveries` while it adds to `queue`, and
  // adds nothing once `alive` is false; unlink() clears `alive`, then waits for the count to be 0.
  // (A mutex held by each delivery took two calls into libc per hop; each side here stores, then
  // loads the other's word, sequentially consistent, so one of them sees the other.)
  struct Link {
    std::atomic<int> deliveries{0};
    std::atomic<bool> alive{true};
    ros::CallbackQueueInterface* queue = nullptr;
    DirectCallQueue* direct = nullptr;  // `queue`, where it can run the callback at once
    Callback callback;
  };
  using LinkList = std::vector<std::shared_ptr<Link>>;

  IntraChannel() { publishList(std::make_unique<LinkList>()); }

  static std::shared_ptr<IntraChannel> of(const std::string& resolved_topic) {
    const std::string key =
        resolved_topic + " " + ros::message_traits::MD5Sum<M>::value();  // a type of its own
    return std::static_pointer_cast<IntraChannel>(
        intraChannel(key, [] { return std::make_shared<IntraChannel>(); }));
  }

  void link(const std::shared_ptr<Link>& l) {
    std::lock_guard<std::mutex> lock(mutex_);
    auto next = std::make_unique<LinkList>(*lists_.back());
    next->push_back(l);
    publishList(std::move(next));
  }
  void unlink(const std::shared_ptr<Link>& l) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      auto next = std::make_unique<LinkList>();
      for (const auto& other : *lists_.back())
        if (other != l) next->push_back(other);
      publishList(std::move(next));
    }
    l->alive.store(false);
    while (l->deliveries.load() != 0)  // a delivery adding to its queue: sleeps, never spins (a
      std::this_thread::sleep_for(std::chrono::microseconds(100));  // realtime one may wait)
  }

  void deliver(const boost::shared_ptr<const M>& m) const {
    for (const auto& l : *links_.load(std::memory_order_acquire)) {
      l->deliveries.fetch_add(1);
      if (l->alive.load()) {
        const auto owner = reinterpret_cast<std::uint64_t>(l.get());
        DirectCall call{l.get(), &m};
        if (l->direct == nullptr || !l->direct->callNow(owner, &DirectCall::run, &call))
          l->queue->addCallback(boost::make_shared<Delivery>(l, m), owner);
      }
      l->deliveries.fetch_sub(1);
    }
  }

 private:
  // A delivery run at once (DirectCallQueue): the link and the message, on the caller's stack.
  struct DirectCall {
    Link* link;
    const boost::shared_ptr<const M>* message;
    static void run(void* self) {
      const auto* c = static_cast<const DirectCall*>(self);
      c->link->callback(*c->message);
    }
  };
  class Delivery : public ros::CallbackInterface {
   public:
    Delivery(std::shared_ptr<Link> link, boost::shared_ptr<const M> m)
        : link_(std::move(link)), message_(std::move(m)) {}
    CallResult call() override {
      link_->callback(message_);
      return Success;
    }

   private:
    std::shared_ptr<Link> link_;
    boost::shared_ptr<const M> message_;
  };

  // The links, copied on write: deliver() reads the current list with one atomic load, no lock and
  // no reference count (a shared_ptr snapshot under the mutex cost a lock and two atomic counts per
  // delivery, four deliveries per axis and cycle). Every list made stays until the channel goes,
  // so one being read is never freed (nor the links of subscribers gone meanwhile, which a
  // delivery skips: not alive): lists change only when a subscriber (a nodelet) comes or goes, a
  // few times per process.
  void publishList(std::unique_ptr<LinkList> next) {  // mutex_ held
    links_.store(next.get(), std::memory_order_release);
    lists_.push_back(std::move(next));
  }
  std::mutex mutex_;  // guards lists_ (link, unlink)
  std::vector<std::unique_ptr<LinkList>> lists_;
  std::atomic<const LinkList*> links_{nullptr};
};

// A ros::Publisher that first delivers to the direct subscribers of its topic in this process.
template <typename M>
class IntraPublisher {
 public:
  IntraPublisher() = default;
  IntraPublisher(ros::NodeHandle& nh, const std::string& topic, std::uint32_t queue_size)
      : pub_(nh.advertise<M>(topic, queue_size)), channel_(IntraChannel<M>::of(pub_.getTopic())) {}
  IntraPublisher(const IntraPublisher&) = default;
  IntraPublisher& operator=(const IntraPublisher& other) {
    if (pub_) DeferObservers::drain();  // publishes still held borrow this pub_
    pub_ = other.pub_;
    channel_ = other.channel_;
    return *this;
  }
  // Its publishes held in open scopes borrow pub_ (DeferObservers::publishBorrowed).
  ~IntraPublisher() {
    if (pub_) DeferObservers::drain();
  }

  // Within a DeferObservers scope: to the direct subscribers at once, through ROS at its end.
  // Outside: through ROS only.
  void publish(const boost::shared_ptr<const M>& m) const {
    const OwnPublish mark;  // the direct deliveries and roscpp's may run their callbacks here
    DeferObservers::publishBorrowed(
        pub_, m, [this](const boost::shared_ptr<const M>& d) { channel_->deliver(d); });
  }
  // Through ROS (every direct subscriber is one there too).
  std::uint32_t getNumSubscribers() const { return pub_.getNumSubscribers(); }
  std::string getTopic() const { return pub_.getTopic(); }

 private:
  ros::Publisher pub_;
  std::shared_ptr<IntraChannel<M>> channel_;
};

// How an IntraSubscriber takes its topic (the file's header).
enum class IntraLinks { kRos, kDirectAndRos };

// The subscriber side: through ROS, or directly and through ROS (the file's header).
template <typename M>
class IntraSubscriber {
 public:
  using Callback = typename IntraChannel<M>::Callback;

  IntraSubscriber() = default;
  IntraSubscriber(const IntraSubscriber&) = delete;
  IntraSubscriber& operator=(const IntraSubscriber&) = delete;
  ~IntraSubscriber() { shutdown(); }

  // Whether a message that came through ROS from the publisher named so is taken (the direct ones
  // are: they are this process's); a refused one is counted (refused()).
  using Accept = std::function<bool(const std::string& publisher)>;

  // Subscribes (once); the callbacks run on `queue` (nullptr: nh's), the direct ones on
  // `direct_queue` (nullptr: `queue`; it must run them on the thread that runs `queue`, or at
  // once: the two kinds share state unlocked). The topic is resolved in nh.
  void subscribe(ros::NodeHandle& nh, const std::string& topic, std::uint32_t queue_size,
                 Callback callback, IntraLinks links, const ros::TransportHints& hints,
                 ros::CallbackQueueInterface* queue = nullptr,
                 ros::CallbackQueueInterface* direct_queue = nullptr, Accept accept = nullptr) {
    state_ = std::make_shared<State>();
    state_->callback = std::move(callback);
    state_->accept = std::move(accept);
    if (queue == nullptr) queue = nh.getCallbackQueue();
    if (queue == nullptr) queue = ros::getGlobalCallbackQueue();
    const bool direct = links == IntraLinks::kDirectAndRos;
    ros::SubscribeOptions o;
    const std::shared_ptr<State> s = state_;
    o.initByFullCallbackType<const ros::MessageEvent<const M>&>(
        topic, queue_size, [s, direct](const ros::MessageEvent<const M>& event) {
          const boost::shared_ptr<const M>& m = event.getConstMessage();
          if (direct && s->tookDirectly(m)) return;
          if (s->accept && !s->accept(event.getPublisherName())) {
            s->refused.fetch_add(1, std::memory_order_relaxed);
            return;
          }
          s->callback(m);
        });
    o.transport_hints = hints;
    o.callback_queue = queue;
    sub_ = nh.subscribe(o);
    if (direct) {
      channel_ = IntraChannel<M>::of(nh.resolveName(topic));
      link_ = std::make_shared<typename IntraChannel<M>::Link>();
      link_->queue = direct_queue != nullptr ? direct_queue : queue;
      link_->direct = dynamic_cast<DirectCallQueue*>(link_->queue);
      const std::shared_ptr<State> s = state_;
      link_->callback = [s](const boost::shared_ptr<const M>& m) {
        s->noteDirect(m);
        s->callback(m);
      };
      channel_->link(link_);
    }
  }

  // No callback runs after this returns.
  void shutdown() {
    if (link_) {
      channel_->unlink(link_);
      link_->queue->removeByID(reinterpret_cast<std::uint64_t>(link_.get()));
      link_.reset();
    }
    sub_.shutdown();
  }
  // Publishers of the topic, through ROS (the direct ones too).
  std::uint32_t getNumPublishers() const { return sub_.getNumPublishers(); }
  std::string getTopic() const { return sub_.getTopic(); }
  // Messages taken directly, and the copies roscpp then delivered and this dropped (for the tests;
  // read from the subscriber's queue, or once it is quiet).
  std::uint64_t takenDirectly() const { return state_ ? state_->direct : 0; }
  std::uint64_t droppedCopies() const { return state_ ? state_->dropped : 0; }
  // Messages refused for their publisher (from any thread).
  std::uint64_t refused() const { return state_ ? state_->refused.load() : 0; }

 private:
  // The callback and the messages taken directly that roscpp may deliver again. Both deliveries
  // run on the subscriber's queue, one at a time: no lock.
  struct State {
    static constexpr std::size_t kRecent = 16;
    Callback callback;
    Accept accept;
    std::atomic<std::uint64_t> refused{0};
    std::array<boost::shared_ptr<const M>, kRecent> recent;
    std::size_t next = 0;
    std::uint64_t direct = 0;
    std::uint64_t dropped = 0;
    void noteDirect(const boost::shared_ptr<const M>& m) {
      ++direct;
      recent[next] = m;
      next = (next + 1) % kRecent;
    }
    bool tookDirectly(const boost::shared_ptr<const M>& m) {
      for (auto& r : recent)
        if (r == m) {
          r.reset();
          ++dropped;
          return true;
        }
      return false;
    }
  };
  std::shared_ptr<State> state_;
  std::shared_ptr<IntraChannel<M>> channel_;
  std::shared_ptr<typename IntraChannel<M>::Link> link_;
  ros::Subscriber sub_;
};

}  // namespace pmfbc_motion
