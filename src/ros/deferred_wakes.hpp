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
// A Doorbell is shared (std::shared_ptr): a scope notes weak references, so a queue destroyed
// meanwhile (a nodelet unloaded) is simply not rung.
#pragma once

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <memory>
#include <mutex>
#include <vector>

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
};

// Holds the calling thread's Doorbell::ring()s until its end (scopes nest: the outermost rings).
class DeferWakes {
 public:
  DeferWakes() { ++state().depth; }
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
      if (const auto bell = weak.lock()) bell->ringNow();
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
    std::vector<std::weak_ptr<Doorbell>> noted;
  };
  static State& state() {
    thread_local State s;
    return s;
  }
};

inline void Doorbell::ring() {
  if (DeferWakes::note(shared_from_this())) return;
  ringNow();
}

}  // namespace pmfbc_motion
