// Wake-ups of other threads held back while a thread computes the cycle's critical path.
//
// Waking a sleeping thread costs the waker a system call and, on this VM, an inter-processor
// interrupt: 13-16 us p50 from a SCHED_FIFO thread, the realtime bridge's cycle thread
// (benchmark/handoff_latency, "the notify's own cost"). The bridge's feedback is delivered to every
// subscriber inside publish(): the controllers (computed inline, no wake-up) and the observers with
// queues of their own, the trajectory generator first (OwnCallbackQueue). Without this, the first
// feedback of every cycle paid for waking the generator before the controllers could compute, and
// the woken generator then contended roscpp's publication lock with the rest of the cycle.
//
// Within a DeferWakes scope on a thread, a Doorbell rung by that thread is only noted; the scope's
// end (or flush()) rings the noted ones. The bridge opens one around publishing feedback(k) and
// taking the commands computed meanwhile, and ends it before it waits for anything (a command that
// needs an observer's output, e.g. a reference at start-up, is then not held up).
//
// In lockstep the bridge's scope runs the noted consumers' work at its end, on its own thread
// (DeferWakes::kRun), instead of waking them: the cycle has no deadline there, only a rate, and a
// woken generator's thread would run into the next cycle, contending with the bridge's thread for
// the PMFBC blocks' queues and roscpp's publication lock (about a quarter fewer cycles/s,
// scripts/lockstep_rate). A consumer busy on its own thread (the generator in its run service) is
// rung as usual: the scope never waits for it. In realtime the consumers are woken: running their
// work on the cycle thread made neither p50 nor p99.9 better there.
//
// A Doorbell is shared (std::shared_ptr): a scope notes weak references, so a queue destroyed
// meanwhile (a nodelet unloaded) is simply not rung.
#pragma once

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <functional>
#include <memory>
#include <mutex>
#include <vector>

#include "thread_state.hpp"

namespace pmfbc_motion {

// A thread's wake-up: ring() from producers, wait() in the consumer.
class Doorbell : public std::enable_shared_from_this<Doorbell> {
 public:
  // Rings now, or at the end of the calling thread's DeferWakes scope.
  void ring();
  // Rings now, whatever the calling thread's scope.
  void ringNow() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      rung_ = true;
    }
    cv_.notify_one();
  }
  // The consumer's work, for a scope that runs it on the ringing thread instead of waking the
  // consumer (DeferWakes::kRun). The consumer runs it through runWork() too: never twice at once.
  void setWork(std::function<void()> work) {
    std::lock_guard<std::mutex> lock(work_mutex_);
    work_ = std::move(work);
  }
  // Runs the work (true); false when there is none.
  bool runWork() {
    std::lock_guard<std::mutex> lock(work_mutex_);
    if (!work_) return false;
    work_();
    return true;
  }
  // Runs the work if nobody is running it (true); false, at once, when there is none or it is
  // running elsewhere (the consumer's thread, which may be in a long callback: a service).
  bool tryRunWork() {
    std::unique_lock<std::mutex> lock(work_mutex_, std::try_to_lock);
    if (!lock.owns_lock() || !work_) return false;
    work_();
    return true;
  }
  // Until rung (true; the ring is consumed) or `timeout` (false).
  template <typename Duration>
  bool wait(Duration timeout) {
    std::unique_lock<std::mutex> lock(mutex_);
    const bool rung = cv_.wait_for(lock, timeout, [this] { return rung_; });
    rung_ = false;
    return rung;
  }

 private:
  std::mutex mutex_;
  std::condition_variable cv_;
  bool rung_ = false;
  std::mutex work_mutex_;
  std::function<void()> work_;
};

// Holds the calling thread's Doorbell::ring()s until its end (scopes nest: the outermost rings).
class DeferWakes {
 public:
  // kRing: the scope's end wakes the noted consumers. kRun: it runs their work on this thread
  // instead (Doorbell::setWork; lockstep, where one thread doing the cycle's work in order beats
  // two contending for the same blocks and roscpp's publication lock). The outermost scope's rules.
  enum Mode { kRing, kRun };
  explicit DeferWakes(Mode mode = kRing) {
    State& s = state();
    if (s.depth++ == 0) s.run = mode == kRun;
  }
  ~DeferWakes() {
    if (--state().depth == 0) flush();
  }
  DeferWakes(const DeferWakes&) = delete;
  DeferWakes& operator=(const DeferWakes&) = delete;

  // Rings what this thread noted so far (each doorbell once) and goes on deferring.
  static void flush() {
    State& s = state();
    std::vector<std::weak_ptr<Doorbell>> noted;
    noted.swap(s.noted);
    for (const auto& weak : noted)
      if (const auto bell = weak.lock(); bell && !(s.run && bell->tryRunWork())) bell->ringNow();
    noted.clear();
    s.noted.swap(noted);  // keeps the capacity: no allocation per cycle
  }
  // True (and `bell` noted) when the calling thread is in a scope.
  static bool note(const std::shared_ptr<Doorbell>& bell) {
    State& s = state();
    if (s.depth == 0) return false;
    const bool known = std::any_of(s.noted.begin(), s.noted.end(), [&](const auto& w) {
      return !w.owner_before(bell) && !bell.owner_before(w);
    });
    if (!known) s.noted.push_back(bell);
    return true;
  }
  static bool active() { return state().depth > 0; }

 private:
  struct State {
    int depth = 0;
    bool run = false;  // kRun
    std::vector<std::weak_ptr<Doorbell>> noted;
  };
  static State& state() { return threadState<State>(); }  // one initial-exec TLS load
};

inline void Doorbell::ring() {
  if (DeferWakes::note(shared_from_this())) return;
  ringNow();
}

}  // namespace pmfbc_motion
