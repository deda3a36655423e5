// This machine's floor for the realtime cell: a bare thread that only wakes at the period, as the
// drive bridge's cycle thread does (SCHED_FIFO, absolute sleeps on CLOCK_MONOTONIC, the CPU
// wake-up latency request, memory locked), and does nothing else. Counts its wake-ups later than
// a period after their due time, and the events that would fault the bridge by its own rule:
// more than HOLD consecutive late cycles (the bridge's ~overrun_hold, 3). What the stack faults
// beyond these events is its own. scripts/stress runs it under the same CPU hog as the cell.
//   wake_floor SECONDS [PERIOD_US (1000)] [PRIORITY (80)] [HOLD (3)] [CPU_DMA_LATENCY (0 us)]
// Prints one line: key=value pairs (cycles, late, events, jitter_p99_us, jitter_p999_us,
// jitter_max_us, fifo, cpu_latency).
#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "pmfbc_motion/drive/cycle_statistics.hpp"
#include "pmfbc_motion/drive/monotonic_clock.hpp"
#include "pmfbc_motion/realtime/cpu_latency_request.hpp"

namespace {

bool number(const char* text, double lo, double hi, double* out) {
  char* end = nullptr;
  const double v = std::strtod(text, &end);
  if (end == text || *end != '\0' || !(v >= lo && v <= hi)) return false;
  *out = v;
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  double seconds = 0.0, period_us = 1000.0, priority = 80.0, hold = 3.0;
  if (argc < 2 || !number(argv[1], 1e-3, 1e6, &seconds) ||
      (argc > 2 && !number(argv[2], 10.0, 1e6, &period_us)) ||
      (argc > 3 && !number(argv[3], 1.0, 99.0, &priority)) ||
      (argc > 4 && !number(argv[4], 0.0, 1e6, &hold))) {
    std::fprintf(stderr,
                 "usage: wake_floor SECONDS [PERIOD_US (1000)] [PRIORITY (80)] [HOLD (3)] "
                 "[CPU_DMA_LATENCY (0 us; -1: none)]\n");
    return 2;
  }
  std::int32_t latency = 0;
  if (argc > 5 && !pmfbc_motion::CpuLatencyRequest::parse(argv[5], &latency)) {
    std::fprintf(stderr, "wake_floor: CPU_DMA_LATENCY must be -1 or in [0, 1000000] us, got '%s'\n",
                 argv[5]);
    return 2;
  }
  const pmfbc_motion::CpuLatencyRequest request(latency);
  sched_param sp{};
  sp.sched_priority = static_cast<int>(priority);
  const bool fifo = pthread_setschedparam(pthread_self(), SCHED_FIFO, &sp) == 0;
  mlockall(MCL_CURRENT | MCL_FUTURE);

  const double period = period_us * 1e-6;
  const auto cycles = static_cast<std::uint64_t>(seconds / period);
  pmfbc_motion::CycleStatistics jitter;
  std::uint64_t late = 0, events = 0;
  int consecutive = 0;
  double next = pmfbc_motion::monotonicNow() + period;
  for (std::uint64_t k = 0; k < cycles; ++k) {
    pmfbc_motion::sleepUntil(next);
    const double lateness = pmfbc_motion::monotonicNow() - next;
    jitter.add(lateness);
    if (lateness > period) {
      ++late;
      if (++consecutive == static_cast<int>(hold) + 1) ++events;  // the bridge would fault here
    } else {
      consecutive = 0;
    }
    next += period;
    if (pmfbc_motion::monotonicNow() > next) next = pmfbc_motion::monotonicNow() + period;
  }
  std::printf(
      "cycles=%llu late=%llu events=%llu jitter_p99_us=%.0f jitter_p999_us=%.0f "
      "jitter_max_us=%.0f fifo=%d cpu_latency=%s\n",
      static_cast<unsigned long long>(cycles), static_cast<unsigned long long>(late),
      static_cast<unsigned long long>(events), jitter.quantile(0.99) * 1e6,
      jitter.quantile(0.999) * 1e6, jitter.max() * 1e6, fifo ? 1 : 0,
      request.held() ? (std::to_string(request.microseconds()) + "us").c_str() : "none");
  return 0;
}
