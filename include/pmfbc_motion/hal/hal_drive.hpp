// The drive bridge's `hal` backend: the drives are LinuxCNC HAL pins, reached through the shared
// memory of our realtime component (hal/pmfbc_bridge.comp, exchange.h). HAL's servo thread is the
// clock: waitFeedback() returns when the component has published a new period's feedback, the
// bridge computes, and write() hands the commands back for the component to apply in the next
// period (one sample of transport delay, which the config's transport_delay puts into the designs).
// Safety stays on the realtime side: without new commands for its watchdog periods the component
// zeroes the commands, drops enable and raises its fault pin by itself; a bridge that stops in
// order zeroes and disables them first (stop()).
//
// Linux only (SysV shared memory); no ROS. read(), write(), enable() are realtime: noexcept, no
// allocation, never block.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "pmfbc_motion/drive/drive.hpp"
#include "pmfbc_motion/hal/exchange.h"

namespace pmfbc_motion {

class HalError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// One period's feedback as the component published it.
struct HalFeedback {
  std::uint64_t cycle = 0;  // the servo period
  std::vector<AxisReading> axes;
  std::vector<double> applied;  // [m/s] the command put out in the period before this one
  unsigned fault = PMFBC_HAL_OK;
  unsigned fault_axis = 0;
  std::uint64_t fault_cycle = 0;
  std::uint64_t late_commands = 0;
  bool enabled = false;
};

class HalDrive : public Drive {
 public:
  // Attaches to the component's segment under `key`, waiting up to `timeout` [s] for it to appear
  // (HAL may start after the bridge). Throws HalError naming the key when it does not, or when it
  // is not the component's (magic, version) or its axis count is not axes.size().
  explicit HalDrive(std::vector<std::string> axes, int key = PMFBC_HAL_KEY, double timeout = 10.0);
  ~HalDrive() override;
  HalDrive(const HalDrive&) = delete;
  HalDrive& operator=(const HalDrive&) = delete;

  // Waits (polling every 20 us) for a period newer than the last one taken, up to `timeout` [s];
  // false when none came (the servo thread stopped). The new feedback is then what read() gives.
  bool waitFeedback(double timeout) noexcept;
  const HalFeedback& feedback() const noexcept { return fb_; }
  double period() const noexcept;  // [s] the servo thread's, as the component measured it
  unsigned watchdogPeriods() const noexcept;
  // Why the component faulted ("" when it has not), naming the axis for a drive fault.
  std::string componentFault() const;

  void read(std::vector<AxisReading>& out) noexcept override;
  // The commands of the cycle of the last feedback taken.
  void write(const std::vector<double>& velocity) noexcept override;
  void enable(bool on) noexcept override { enable_ = on; }
  // The last command: zero, disabled and marked as the bridge's stop (exchange.h), newer than any
  // written, so the component takes it in its next period. write() does nothing after it.
  void stop() noexcept override;
  std::string faultReason() const override;
  bool faultPresent() const override { return !faultReason().empty(); }
  // Asks the component to clear its latched fault and waits up to 0.2 s for it to act; it clears
  // only when no drive-fault pin is up and commands come again.
  void clearFault() override;

 private:
  bool copyFeedback(HalFeedback& out) const noexcept;  // false for a torn copy

  std::vector<std::string> axes_;
  int shm_id_ = -1;
  pmfbc_hal_exchange* x_ = nullptr;
  HalFeedback fb_;
  HalFeedback scratch_;
  bool have_ = false;
  bool enable_ = false;
  bool stopped_ = false;
};

}  // namespace pmfbc_motion
