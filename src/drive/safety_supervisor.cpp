#include "pmfbc_motion/drive/safety_supervisor.hpp"

#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <stdexcept>

namespace pmfbc_motion {

const char* toString(BridgeState s) {
  switch (s) {
    case BridgeState::kRunning:
      return "running";
    case BridgeState::kHalted:
      return "halted";
    case BridgeState::kFaulted:
      return "faulted";
  }
  return "?";
}

SafetySupervisor::SafetySupervisor(std::vector<std::string> axes, std::vector<AxisLimits> limits,
                                   double sample_time)
    : axes_(std::move(axes)),
      limits_(std::move(limits)),
      ts_(sample_time),
      last_(axes_.size(), 0.0) {
  if (axes_.size() != limits_.size())
    throw std::invalid_argument("safety: one set of limits per axis");
  for (std::size_t i = 0; i < axes_.size(); ++i) {
    const AxisLimits& l = limits_[i];
    for (double v : {l.max_velocity, l.max_acceleration, l.ferror, l.min_ferror})
      if (!(v > 0.0) || !std::isfinite(v))
        throw std::invalid_argument("safety: limits of axis " + axes_[i] +
                                    " must be finite and > 0");
    if (l.min_ferror > l.ferror)
      throw std::invalid_argument("safety: axis " + axes_[i] + ": min_ferror above ferror");
  }
  if (!(sample_time > 0.0)) throw std::invalid_argument("safety: sample_time must be > 0");
}

void SafetySupervisor::setReason(const char* fmt, ...) noexcept {
  va_list args;
  va_start(args, fmt);
  std::vsnprintf(reason_.data(), reason_.size(), fmt, args);
  va_end(args);
}

void SafetySupervisor::fault(const char* reason) noexcept {
  if (state_ == BridgeState::kFaulted) return;  // the first cause is the one reported
  state_ = BridgeState::kFaulted;
  fault_cycle_ = cycle_;
  ++counters_.faults;
  setReason("%s", reason);
}

void SafetySupervisor::halt(const char* reason) noexcept {
  if (state_ != BridgeState::kRunning) return;
  state_ = BridgeState::kHalted;
  fault_cycle_ = cycle_;
  setReason("%s", reason);
}

bool SafetySupervisor::recover(const std::string& cause_present, std::string* why) {
  if (!cause_present.empty()) {
    *why =
        "refused: " + cause_present + " (state " + toString(state_) + ": " + reason_.data() + ")";
    return false;
  }
  state_ = BridgeState::kRunning;
  reason_[0] = '\0';
  std::fill(last_.begin(), last_.end(), 0.0);
  *why = "running";
  return true;
}

void SafetySupervisor::process(std::uint64_t cycle, const std::vector<AxisReading>& feedback,
                               const std::vector<double>& reference,
                               std::vector<double>& commands) noexcept {
  cycle_ = cycle;
  char buf[200];
  for (std::size_t i = 0; i < axes_.size() && state_ == BridgeState::kRunning; ++i) {
    double& c = commands[i];
    if (!std::isfinite(c)) {
      std::snprintf(buf, sizeof(buf), "axis %s: non-finite command at cycle %llu", axes_[i].c_str(),
                    static_cast<unsigned long long>(cycle));
      fault(buf);
      break;
    }
    if (feedback[i].fault) {
      std::snprintf(buf, sizeof(buf), "axis %s: drive fault at cycle %llu", axes_[i].c_str(),
                    static_cast<unsigned long long>(cycle));
      fault(buf);
      break;
    }
    const AxisLimits& l = limits_[i];
    if (std::abs(c) > l.max_velocity) {
      c = std::copysign(l.max_velocity, c);
      ++counters_.velocity_saturated;
    }
    const double dv = l.max_acceleration * ts_;
    if (std::abs(c - last_[i]) > dv) {
      c = last_[i] + std::copysign(dv, c - last_[i]);
      ++counters_.acceleration_limited;
    }
    if (std::isfinite(reference[i])) {
      const double error = std::abs(reference[i] - feedback[i].position);
      counters_.max_following_error = std::max(counters_.max_following_error, error);
      const double limit =
          l.min_ferror + (l.ferror - l.min_ferror) * std::min(1.0, std::abs(c) / l.max_velocity);
      if (error > limit) {
        std::snprintf(buf, sizeof(buf),
                      "axis %s: following error %.3f mm above the limit %.3f mm at cycle %llu",
                      axes_[i].c_str(), error * 1e3, limit * 1e3,
                      static_cast<unsigned long long>(cycle));
        fault(buf);
        break;
      }
    }
  }
  if (state_ != BridgeState::kRunning) std::fill(commands.begin(), commands.end(), 0.0);
  last_ = commands;
}

}  // namespace pmfbc_motion
