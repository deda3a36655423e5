// The one interface between the drive bridge and the drives. The simulated DYNA 1007 axes
// implement it; a real backend (e.g. LinuxCNC HAL) replaces the simulation without touching the
// bridge. Units are SI: positions [m], velocities [m/s].
//
// The bridge calls, every cycle k: read() (sample every axis at once), then write() with every
// axis's velocity command of cycle k, which the drives apply together; stop() whenever it stops.
// Non-realtime: construction, configuration. Realtime: read(), write(), enable(), stop() —
// noexcept, no allocation.
#pragma once

#include <string>
#include <vector>

namespace pmfbc_motion {

struct AxisReading {
  double position = 0.0;  // measured [m]
  double velocity = 0.0;  // measured [m/s]
  bool fault = false;     // the drive reports a fault
};

class Drive {
 public:
  virtual ~Drive() = default;
  // Samples every axis; `out` has one entry per axis.
  virtual void read(std::vector<AxisReading>& out) noexcept = 0;
  // Applies every axis's velocity command [m/s] (all finite: the bridge checks) together.
  virtual void write(const std::vector<double>& velocity) noexcept = 0;
  // Enables or disables the power stages (disabled drives ignore commands).
  virtual void enable(bool on) noexcept = 0;
  // The bridge stops (unloaded, shut down, its cycle thread failed): every command zero and every
  // drive disabled at once, and the backend told that the bridge stopped in order (a real
  // backend's watchdog then waits for the next bridge instead of faulting). Nothing is written
  // after it. Idempotent; realtime: noexcept, no allocation.
  virtual void stop() noexcept = 0;
  // Why the drives are faulted ("" when they are not): what the bridge publishes.
  virtual std::string faultReason() const = 0;
  // Whether a fault condition is still present (recover is refused while it is).
  virtual bool faultPresent() const = 0;
  // Asked on recover, before faultPresent(): a backend with a latched fault of its own (the HAL
  // component's watchdog) clears it if its cause is gone. Non-realtime.
  virtual void clearFault() {}
};

}  // namespace pmfbc_motion
