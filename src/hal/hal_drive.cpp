#include "pmfbc_motion/hal/hal_drive.hpp"

#include <sys/ipc.h>
#include <sys/shm.h>
#include <time.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <thread>

namespace pmfbc_motion {
namespace {

std::string hex(int key) {
  char buf[16];
  std::snprintf(buf, sizeof(buf), "0x%08x", static_cast<unsigned>(key));
  return buf;
}

}  // namespace

HalDrive::HalDrive(std::vector<std::string> axes, int key, double timeout)
    : axes_(std::move(axes)) {
  if (axes_.empty() || axes_.size() > PMFBC_HAL_MAX_AXES)
    throw HalError("hal backend: 1 to " + std::to_string(PMFBC_HAL_MAX_AXES) + " axes, got " +
                   std::to_string(axes_.size()));
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout);
  while ((shm_id_ = shmget(key, 0, 0)) < 0) {
    if (std::chrono::steady_clock::now() > end)
      throw HalError("hal backend: no shared memory under key " + hex(key) +
                     " (is HAL running with pmfbc_bridge loaded?): " + std::strerror(errno));
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  void* p = shmat(shm_id_, nullptr, 0);
  if (p == reinterpret_cast<void*>(-1))
    throw HalError("hal backend: cannot attach key " + hex(key) + ": " + std::strerror(errno));
  x_ = static_cast<pmfbc_hal_exchange*>(p);
  // The component fills the header in its setup, before the thread runs.
  while (__atomic_load_n(&x_->magic, __ATOMIC_ACQUIRE) != PMFBC_HAL_MAGIC) {
    if (std::chrono::steady_clock::now() > end) {
      shmdt(x_);
      throw HalError("hal backend: key " + hex(key) + " is not pmfbc_bridge's (magic)");
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  if (x_->version != PMFBC_HAL_VERSION || x_->axes != axes_.size()) {
    const std::string why =
        "hal backend: pmfbc_bridge has version " + std::to_string(x_->version) + " and " +
        std::to_string(x_->axes) + " axes; expected version " + std::to_string(PMFBC_HAL_VERSION) +
        " and " + std::to_string(axes_.size()) +
        " axes (loadrt pmfbc_bridge personality=" + std::to_string(axes_.size()) + ")";
    shmdt(x_);
    throw HalError(why);
  }
  fb_.axes.resize(axes_.size());
  fb_.applied.resize(axes_.size());
  scratch_ = fb_;
}

HalDrive::~HalDrive() {
  if (x_ != nullptr) {
    stop();  // the axes held before the segment goes
    shmdt(x_);
  }
}

bool HalDrive::copyFeedback(HalFeedback& out) const noexcept {
  const unsigned long long s1 = __atomic_load_n(&x_->feedback_seq, __ATOMIC_ACQUIRE);
  if (s1 & 1u) return false;
  out.cycle = x_->feedback_cycle;
  for (std::size_t i = 0; i < axes_.size(); ++i) {
    out.axes[i].position = x_->position[i];
    out.axes[i].velocity = x_->velocity[i];
    out.axes[i].fault = x_->drive_fault[i] != 0;
    out.applied[i] = x_->applied[i];
  }
  out.fault = x_->fault_code;
  out.fault_axis = x_->fault_on_axis;
  out.fault_cycle = x_->fault_cycle;
  out.late_commands = x_->late_count;
  out.enabled = x_->enabled != 0;
  __atomic_thread_fence(__ATOMIC_ACQUIRE);
  return __atomic_load_n(&x_->feedback_seq, __ATOMIC_RELAXED) == s1;
}

bool HalDrive::waitFeedback(double timeout) noexcept {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout);
  for (;;) {
    if (copyFeedback(scratch_) && (!have_ || scratch_.cycle > fb_.cycle)) {
      std::swap(fb_, scratch_);
      have_ = true;
      return true;
    }
    if (std::chrono::steady_clock::now() > end) return false;
    const timespec pause{0, 20000};
    nanosleep(&pause, nullptr);
  }
}

double HalDrive::period() const noexcept {
  return x_->period;
}
unsigned HalDrive::watchdogPeriods() const noexcept {
  return x_->watchdog;
}

void HalDrive::read(std::vector<AxisReading>& out) noexcept {
  for (std::size_t i = 0; i < axes_.size() && i < out.size(); ++i) out[i] = fb_.axes[i];
}

void HalDrive::write(const std::vector<double>& velocity) noexcept {
  if (stopped_) return;
  const unsigned long long s = x_->command_seq;
  __atomic_store_n(&x_->command_seq, s + 1, __ATOMIC_RELAXED);
  __atomic_thread_fence(__ATOMIC_RELEASE);
  x_->command_cycle = fb_.cycle;
  for (std::size_t i = 0; i < axes_.size() && i < velocity.size(); ++i)
    x_->command[i] = velocity[i];
  x_->command_enable = enable_ ? 1u : 0u;
  x_->command_stopped = 0u;
  __atomic_store_n(&x_->command_seq, s + 2, __ATOMIC_RELEASE);
}

void HalDrive::stop() noexcept {
  if (stopped_) return;
  enable_ = false;
  const unsigned long long s = x_->command_seq;
  __atomic_store_n(&x_->command_seq, s + 1, __ATOMIC_RELAXED);
  __atomic_thread_fence(__ATOMIC_RELEASE);
  x_->command_cycle = fb_.cycle + 1;  // newer than every command written (those of fb_.cycle)
  for (std::size_t i = 0; i < axes_.size(); ++i) x_->command[i] = 0.0;
  x_->command_enable = 0u;
  x_->command_stopped = 1u;
  __atomic_store_n(&x_->command_seq, s + 2, __ATOMIC_RELEASE);
  stopped_ = true;
}

std::string HalDrive::componentFault() const {
  // The live values (a status text, not a cycle's sample): a fault cleared on recover shows at
  // once.
  const unsigned fault = __atomic_load_n(&x_->fault_code, __ATOMIC_ACQUIRE);
  if (fault == PMFBC_HAL_OK) return "";  // the bridge asks every cycle: no strings built then
  const unsigned axis = x_->fault_on_axis;
  const std::string period = std::to_string(x_->fault_cycle);
  const std::string name = axis < axes_.size() ? axes_[axis] : std::string("?");
  switch (fault) {
    case PMFBC_HAL_WATCHDOG:
      return "HAL pmfbc_bridge watchdog: no command for " + std::to_string(x_->watchdog) +
             " servo periods (period " + period + ")";
    case PMFBC_HAL_DRIVE_FAULT:
      return "HAL pmfbc_bridge: axis " + name + ": drive fault (drive-fault pin up, period " +
             period + ")";
    case PMFBC_HAL_BAD_COMMAND:
      return "HAL pmfbc_bridge: axis " + name +
             ": command not finite or beyond max-velocity (period " + period + ")";
    default:
      return "HAL pmfbc_bridge: fault " + std::to_string(fault);
  }
}

std::string HalDrive::faultReason() const {
  for (std::size_t i = 0; i < axes_.size(); ++i)
    if (__atomic_load_n(&x_->drive_fault[i], __ATOMIC_ACQUIRE) != 0)
      return "axis " + axes_[i] + ": drive fault (HAL drive-fault pin up)";
  return componentFault();
}

void HalDrive::clearFault() {
  const unsigned count = __atomic_add_fetch(&x_->reset_count, 1u, __ATOMIC_ACQ_REL);
  const auto end = std::chrono::steady_clock::now() + std::chrono::milliseconds(200);
  while (__atomic_load_n(&x_->reset_seen, __ATOMIC_ACQUIRE) != count &&
         std::chrono::steady_clock::now() < end)
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
}

}  // namespace pmfbc_motion
