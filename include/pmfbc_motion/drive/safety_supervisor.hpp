// The drive bridge's safety logic, per cycle and ROS-free: command checks (a non-finite command
// faults the axis set), velocity and acceleration limits (saturate and count), the following-error
// limit that grows with the commanded speed (as LinuxCNC's MIN_FERROR / FERROR):
//   limit = min_ferror + (ferror - min_ferror) · min(1, |v_cmd| / max_velocity),
// soft travel limits (an axis beyond [min_position, max_position] faults the set; recovered, a
// command that would take it further out is zero, one back in passes), a loop that keeps the
// limits busy while it follows a reference (velocity saturated or acceleration limited in more
// than max_limited of the last limited_window cycles: unstable or oscillating) faults, and the
// state machine running ->
// halted / faulted -> (recover) running. Halted or faulted, every command is zero and the drives
// are disabled. Realtime: process(), fault(), halt() are noexcept and never allocate (reasons go to
// a fixed buffer, the windows are made at construction).
#pragma once

#include <array>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "pmfbc_motion/drive/drive.hpp"

namespace pmfbc_motion {

struct AxisLimits {
  double max_velocity = 0.15;      // [m/s]
  double max_acceleration = 20.0;  // [m/s^2] of the velocity command
  double ferror = 0.005;           // [m] following-error limit at max_velocity
  double min_ferror = 0.001;       // [m] following-error limit at rest
  double min_position = -std::numeric_limits<double>::infinity();  // [m] soft travel limits
  double max_position = std::numeric_limits<double>::infinity();
  std::uint32_t max_limited = 100;      // cycles limited in a window; 0: no such fault
  std::uint32_t limited_window = 1000;  // [cycles]
};

enum class BridgeState { kRunning, kHalted, kFaulted };
const char* toString(BridgeState s);

struct SafetyCounters {
  std::uint64_t velocity_saturated = 0;
  std::uint64_t acceleration_limited = 0;
  std::uint64_t travel_limited = 0;  // commands outward beyond the travel, zeroed
  double max_following_error = 0.0;  // [m] over the run
};

class SafetySupervisor {
 public:
  // Throws std::invalid_argument naming the axis for limits that are not finite and > 0, or
  // min_ferror > ferror.
  SafetySupervisor(std::vector<std::string> axes, std::vector<AxisLimits> limits,
                   double sample_time);

  // Checks and limits the commands of cycle `cycle` in place. `reference` holds r(k) per axis, or
  // NaN where none is known (no following-error check then). After it, commands are what may be
  // written: all zero unless running.
  void process(std::uint64_t cycle, const std::vector<AxisReading>& feedback,
               const std::vector<double>& reference, std::vector<double>& commands) noexcept;
  void fault(const char* reason) noexcept;
  void halt(const char* reason) noexcept;
  // Back to running when `cause_present` is empty; otherwise refused with that as the reason.
  // The rate limit goes on from the last command written (a halt and recover between two cycles
  // must not step the command).
  bool recover(const std::string& cause_present, std::string* why);

  BridgeState state() const noexcept { return state_; }
  bool running() const noexcept { return state_ == BridgeState::kRunning; }
  const char* reason() const noexcept { return reason_.data(); }
  const SafetyCounters& counters() const noexcept { return counters_; }
  std::uint64_t faultCycle() const noexcept { return fault_cycle_; }
  const std::vector<AxisLimits>& limits() const noexcept { return limits_; }

 private:
  void setReason(const char* fmt, ...) noexcept;

  std::vector<std::string> axes_;
  std::vector<AxisLimits> limits_;
  double ts_;
  std::vector<double> last_;  // last commands written
  // Per axis, the last limited_window cycles: 1 where the command was limited; their count.
  struct Window {
    std::vector<std::uint8_t> limited;
    std::size_t next = 0;
    std::uint32_t count = 0;
  };
  std::vector<Window> windows_;
  std::vector<bool> outside_;  // beyond the travel, counted as a fault already
  BridgeState state_ = BridgeState::kRunning;
  std::array<char, 256> reason_{};
  SafetyCounters counters_;
  std::uint64_t cycle_ = 0;
  std::uint64_t fault_cycle_ = 0;
};

}  // namespace pmfbc_motion
