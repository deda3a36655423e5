#include "intra_topic.hpp"

#include <map>

namespace pmfbc_motion {

// A thread_local of a library loaded with dlopen (the nodelets) is reached through
// __tls_get_addr, a call that checks the thread's TLS generation: about 7 % of the realtime window
// (perf, at 93a2f05: a dozen lookups per cycle, cold after each period's sleep). A pointer of the
// initial-exec model is one load relative to the thread pointer; glibc keeps static TLS room for
// such variables of dlopen'ed libraries (a few hundred bytes; this takes 8), and dlopen fails
// loudly ("cannot allocate memory in static TLS block") where there is none. The state itself is
// made on the thread's first use.
DeferObservers::State& DeferObservers::state() {
  static thread_local State* current __attribute__((tls_model("initial-exec"))) = nullptr;
  if (current != nullptr) return *current;
  thread_local State s;
  current = &s;
  return s;
}

void DeferObservers::flush() {
  State& s = state();
  ++s.depth;  // what the publishes below publish is appended, and taken by this loop
  for (std::size_t i = 0; i < s.held.size(); ++i) {
    Held h = std::move(s.held[i]);
    if (h.run != nullptr)
      h.run(h.owner.get());
    else if (h.pub)
      h.publish(h.pub, h.message);  // not if its nodelet was unloaded meanwhile
  }
  s.held.clear();  // keeps the capacity
  --s.depth;
}

std::shared_ptr<IntraChannelBase> intraChannel(
    const std::string& key, const std::function<std::shared_ptr<IntraChannelBase>()>& make) {
  static std::mutex mutex;
  static std::map<std::string, std::weak_ptr<IntraChannelBase>> channels;
  std::lock_guard<std::mutex> lock(mutex);
  std::weak_ptr<IntraChannelBase>& slot = channels[key];
  std::shared_ptr<IntraChannelBase> channel = slot.lock();
  if (!channel) {
    channel = make();
    slot = channel;
  }
  return channel;
}

}  // namespace pmfbc_motion
