// The cycle master's clock (POSIX, CLOCK_MONOTONIC): the time now and an absolute sleep until a
// time on it, in seconds. Shared by the drive bridge's realtime loop and the hand-off benchmark.
#pragma once

#include <cerrno>
#include <cmath>
#include <ctime>

namespace pmfbc_motion {

inline double monotonicNow() noexcept {
  timespec t{};
  clock_gettime(CLOCK_MONOTONIC, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

// Sleeps until monotonicNow() reaches `seconds` (at once if it has), resuming after signals.
inline void sleepUntil(double seconds) noexcept {
  timespec t{};
  t.tv_sec = static_cast<time_t>(std::floor(seconds));
  t.tv_nsec = static_cast<long>((seconds - std::floor(seconds)) * 1e9);
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &t, nullptr) == EINTR) {
  }
}

}  // namespace pmfbc_motion
