#include "intra_topic.hpp"

#include <map>

#include "thread_state.hpp"

namespace pmfbc_motion {

DeferObservers::State& DeferObservers::state() {
  return threadState<State>();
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
