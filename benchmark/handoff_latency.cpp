// The floor under the ROS pipeline's latency on this machine: one thread waking another through a
// condition variable, which is what every message between nodelets costs at least (a callback
// queue's condition variable and a worker thread). Measured from notify to the woken thread
// running, (paced) once per 1 ms period like the realtime cycle, the woken thread idle in between,
// and (back to back) as fast as the two threads can ping-pong, as in lockstep. Also what the
// notify itself costs the notifying thread (p50): the system call that wakes the other one, which
// the bridge's cycle thread pays for every thread it wakes (src/ros/deferred_wakes.hpp).
//   handoff_latency [CYCLES (100000)] [CPU_DMA_LATENCY (0 us; -1: no request)]
// With permission, the notifier runs SCHED_FIFO 80 and the woken thread 70, like the realtime
// bridge and the nodelet manager (cell.launch), holding the bridge's CPU wake-up latency request
// (cpu_latency_request.hpp). Prints one markdown table row per mode.
#include <pthread.h>
#include <sched.h>

#include <condition_variable>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <mutex>
#include <string>
#include <thread>

#include "pmfbc_motion/drive/cycle_statistics.hpp"
#include "pmfbc_motion/drive/monotonic_clock.hpp"
#include "pmfbc_motion/realtime/cpu_latency_request.hpp"

namespace {

bool setFifo(int priority) {
  sched_param sp{};
  sp.sched_priority = priority;
  return pthread_setschedparam(pthread_self(), SCHED_FIFO, &sp) == 0;
}

struct Handoff {
  std::mutex mutex;
  std::condition_variable wake;
  std::condition_variable done;
  std::uint64_t sent = 0;
  std::uint64_t taken = 0;
  double stamp = 0.0;
  bool stop = false;
};

// The woken thread's latency; `notify` gets the notifier's cost of each notify.
pmfbc_motion::CycleStatistics measure(std::uint64_t cycles, bool paced, bool* fifo,
                                      pmfbc_motion::CycleStatistics* notify) {
  Handoff h;
  pmfbc_motion::CycleStatistics stats;
  std::thread woken([&] {
    setFifo(70);
    std::unique_lock<std::mutex> lock(h.mutex);
    for (;;) {
      h.wake.wait(lock, [&] { return h.sent != h.taken || h.stop; });
      if (h.stop) return;
      stats.add(pmfbc_motion::monotonicNow() - h.stamp);
      h.taken = h.sent;
      h.done.notify_one();
    }
  });
  *fifo = setFifo(80);
  double next = pmfbc_motion::monotonicNow() + 1e-3;
  for (std::uint64_t k = 0; k < cycles; ++k) {
    if (paced) {
      pmfbc_motion::sleepUntil(next);
      next += 1e-3;
    }
    std::unique_lock<std::mutex> lock(h.mutex);
    h.stamp = pmfbc_motion::monotonicNow();
    ++h.sent;
    h.wake.notify_one();
    notify->add(pmfbc_motion::monotonicNow() - h.stamp);
    h.done.wait(lock, [&] { return h.taken == h.sent; });
  }
  {
    std::lock_guard<std::mutex> lock(h.mutex);
    h.stop = true;
  }
  h.wake.notify_one();
  woken.join();
  sched_param sp{};
  pthread_setschedparam(pthread_self(), SCHED_OTHER, &sp);
  return stats;
}

}  // namespace

int main(int argc, char** argv) {
  const std::uint64_t cycles = argc > 1 ? std::strtoull(argv[1], nullptr, 10) : 100000;
  if (cycles == 0) {
    std::fprintf(stderr, "handoff_latency: CYCLES must be a positive integer, got '%s'\n", argv[1]);
    return 2;
  }
  std::int32_t latency = 0;
  if (argc > 2 && !pmfbc_motion::CpuLatencyRequest::parse(argv[2], &latency)) {
    std::fprintf(stderr,
                 "handoff_latency: CPU_DMA_LATENCY must be -1 or in [0, 1000000] us, got '%s'\n",
                 argv[2]);
    return 2;
  }
  const pmfbc_motion::CpuLatencyRequest request(latency);
  const std::string cpus = request.held()
                               ? "CPU latency " + std::to_string(request.microseconds()) + " us"
                               : "no CPU latency request";
  for (const bool paced : {true, false}) {
    bool fifo = false;
    pmfbc_motion::CycleStatistics notify;
    const pmfbc_motion::CycleStatistics s = measure(cycles, paced, &fifo, &notify);
    std::printf("| %s | %s, %s | %llu | %.0f us | %.0f us | %.0f us | %.0f us | %.0f us |\n",
                paced ? "paced, 1 kHz" : "back to back", fifo ? "SCHED_FIFO" : "normal",
                cpus.c_str(), static_cast<unsigned long long>(s.count()), s.quantile(0.5) * 1e6,
                s.quantile(0.99) * 1e6, s.quantile(0.999) * 1e6, s.max() * 1e6,
                notify.quantile(0.5) * 1e6);
  }
  return 0;
}
