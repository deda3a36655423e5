#include "stop_signals.hpp"

#include <ros/ros.h>
#include <signal.h>

#include <atomic>
#include <mutex>

namespace pmfbc_motion {
namespace {

std::atomic<int> g_signal{0};   // the first signal taken, 0 for none
std::atomic<int> g_running{0};  // cycle threads running
struct sigaction g_previous_int {};
struct sigaction g_previous_term {};
static_assert(std::atomic<int>::is_always_lock_free, "atomics in a signal handler");

// What the signal did before: its previous handler, or for one left at its default (SIGTERM) an
// orderly shutdown.
void passOn(int sig) {
  const struct sigaction& previous = sig == SIGINT ? g_previous_int : g_previous_term;
  if ((previous.sa_flags & SA_SIGINFO) == 0 && previous.sa_handler != SIG_DFL &&
      previous.sa_handler != SIG_IGN) {
    previous.sa_handler(sig);
  } else if (previous.sa_handler != SIG_IGN) {
    ros::requestShutdown();  // sets a flag: async-signal-safe
  }
}

void onSignal(int sig) {
  int none = 0;
  g_signal.compare_exchange_strong(none, sig);
  if (g_running.load() == 0) passOn(sig);
}

}  // namespace

void StopSignals::install() {
  static std::once_flag once;
  std::call_once(once, [] {
    struct sigaction take {};
    take.sa_handler = &onSignal;
    sigemptyset(&take.sa_mask);
    sigaction(SIGINT, &take, &g_previous_int);
    sigaction(SIGTERM, &take, &g_previous_term);
  });
}

bool StopSignals::requested() {
  return g_signal.load(std::memory_order_relaxed) != 0;
}

void StopSignals::enter() {
  ++g_running;
}

void StopSignals::leave() {
  if (--g_running == 0 && g_signal.load() != 0) passOn(g_signal.load());
}

}  // namespace pmfbc_motion
