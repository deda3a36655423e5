#include "intra_topic.hpp"

#include <algorithm>
#include <chrono>
#include <map>
#include <mutex>
#include <thread>
#include <vector>

#include "thread_state.hpp"

namespace pmfbc_motion {

namespace {

// Every thread's DeferObservers state, for drain(). Never destroyed: threads may end after the
// process's statics are gone.
struct StateList {
  std::mutex mutex;
  std::vector<const void*> states;
};
StateList& stateList() {
  static StateList* list = new StateList;
  return *list;
}

}  // namespace

DeferObservers::State::State() {
  StateList& l = stateList();
  std::lock_guard<std::mutex> lock(l.mutex);
  l.states.push_back(this);
}

DeferObservers::State::~State() {
  StateList& l = stateList();
  std::lock_guard<std::mutex> lock(l.mutex);
  l.states.erase(std::find(l.states.begin(), l.states.end(), this));
}

DeferObservers::State& DeferObservers::state() {
  return threadState<State>();
}

void DeferObservers::flush() {
  State& s = state();
  const OwnPublish mark;
  for (std::size_t i = 0; i < s.held.size(); ++i) {
    Held h = std::move(s.held[i]);
    if (h.run != nullptr)
      h.run(h.owner.get());
    else if (h.borrowed != nullptr)
      h.publish(*h.borrowed, h.message);
    else if (*h.copy)
      h.publish(*h.copy, h.message);  // not if its nodelet was unloaded meanwhile
  }
  s.held.clear();  // keeps the capacity
}

void DeferObservers::drain() {
  const State* self = &state();  // made, if it must be, before the list is locked
  StateList& l = stateList();
  std::lock_guard<std::mutex> lock(l.mutex);
  for (const void* p : l.states) {
    const State* s = static_cast<const State*>(p);
    const std::uint64_t at = s->scopes.load(std::memory_order_acquire);
    if (at % 2 == 0) continue;  // no scope open: what it held is published
    // The calling thread's own open scope is not waited for (it would never close): an
    // IntraPublisher must not go inside a scope that holds its publishes.
    if (s == self) continue;
    while (s->scopes.load(std::memory_order_acquire) == at)
      std::this_thread::sleep_for(std::chrono::microseconds(100));
  }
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
