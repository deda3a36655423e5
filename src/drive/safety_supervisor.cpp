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
      last_(axes_.size(), 0.0),
      outside_(axes_.size(), false) {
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
    if (!(l.min_position < l.max_position))
      throw std::invalid_argument("safety: axis " + axes_[i] + ": min_position not below " +
                                  "max_position");
    if (l.limited_window == 0 || l.max_limited > l.limited_window)
      throw std::invalid_argument("safety: axis " + axes_[i] +
                                  ": max_limited must be in [0, limited_window], the window > 0");
    windows_.push_back(Window{std::vector<std::uint8_t>(l.limited_window, 0), 0, 0});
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
  for (Window& w : windows_) {  // a fault of the limits' rule is not re-raised by its old cycles
    std::fill(w.limited.begin(), w.limited.end(), 0);
    w.count = 0;
  }
  *why = "running";
  return true;
}

void SafetySupervisor::process(std::uint64_t cycle, const std::vector<AxisReading>& feedback,
                               const std::vector<double>& reference,
                               std::vector<double>& commands) noexcept {
  cycle_ = cycle;
  char buf[256];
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
    const double x = feedback[i].position;
    if (x < l.min_position || x > l.max_position) {
      if (!outside_[i]) {
        outside_[i] = true;
        std::snprintf(buf, sizeof(buf),
                      "axis %s: position %.4f m outside its travel [%.4f, %.4f] m at cycle %llu",
                      axes_[i].c_str(), x, l.min_position, l.max_position,
                      static_cast<unsigned long long>(cycle));
        fault(buf);
        break;
      }
      if ((x > l.max_position && c > 0.0) || (x < l.min_position && c < 0.0)) {
        c = 0.0;  // recovered outside the travel: only back in
        ++counters_.travel_limited;
      }
    } else {
      outside_[i] = false;
    }
    bool limited = false;
    if (std::abs(c) > l.max_velocity) {
      c = std::copysign(l.max_velocity, c);
      ++counters_.velocity_saturated;
      limited = true;
    }
    const double dv = l.max_acceleration * ts_;
    if (std::abs(c - last_[i]) > dv) {
      c = last_[i] + std::copysign(dv, c - last_[i]);
      ++counters_.acceleration_limited;
      limited = true;
    }
    // Counted while the loop follows a reference: an open-loop excitation (no reference) has its
    // steps rate-limited by design.
    const bool counted = limited && std::isfinite(reference[i]);
    Window& w = windows_[i];
    w.count = w.count - w.limited[w.next] + (counted ? 1u : 0u);
    w.limited[w.next] = counted ? 1 : 0;
    w.next = (w.next + 1) % w.limited.size();
    if (l.max_limited > 0 && w.count > l.max_limited) {
      std::snprintf(buf, sizeof(buf),
                    "axis %s: the command was limited (velocity or acceleration) in %u of the last "
                    "%u cycles at cycle %llu: an unstable or oscillating loop?",
                    axes_[i].c_str(), static_cast<unsigned>(w.count),
                    static_cast<unsigned>(w.limited.size()),
                    static_cast<unsigned long long>(cycle));
      fault(buf);
      break;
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
