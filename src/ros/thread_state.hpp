// The calling thread's T, made on the thread's first use, for the per-thread scopes of the
// realtime window (DeferObservers, DeferWakes).
//
// A thread_local of a library loaded with dlopen (the nodelets) is reached through
// __tls_get_addr, a call that checks the thread's TLS generation: a few per cent of the realtime
// window per lookup (perf: cold after each period's sleep). A pointer of the initial-exec model is
// one load relative to the thread pointer. glibc keeps static TLS room for such variables of
// dlopen'ed libraries (a few hundred bytes; each T takes 8), and dlopen fails loudly ("cannot
// allocate memory in static TLS block") where there is none.
#pragma once

namespace pmfbc_motion {

template <typename T>
T& threadState() {
  static thread_local T* current __attribute__((tls_model("initial-exec"))) = nullptr;
  if (current != nullptr) return *current;
  thread_local T s;
  current = &s;
  return s;
}

}  // namespace pmfbc_motion
