// Timing statistics of the cycle master (period, wake-up jitter, command latency): min, mean, max
// and percentiles from a fixed histogram of 1 us bins up to 20 ms (larger values land in the last
// bin and still count in max). Realtime: add() is noexcept and never allocates.
#pragma once

#include <array>
#include <cstdint>
#include <limits>

namespace pmfbc_motion {

class CycleStatistics {
 public:
  static constexpr std::size_t kBins = 20000;  // 1 us each

  void add(double seconds) noexcept {
    ++count_;
    sum_ += seconds;
    min_ = seconds < min_ ? seconds : min_;
    max_ = seconds > max_ ? seconds : max_;
    double us = seconds * 1e6;
    if (us < 0.0) us = 0.0;
    const auto bin = static_cast<std::size_t>(us);
    ++bins_[bin < kBins ? bin : kBins - 1];
  }
  std::uint64_t count() const noexcept { return count_; }
  double min() const noexcept { return count_ ? min_ : 0.0; }
  double max() const noexcept { return count_ ? max_ : 0.0; }
  double mean() const noexcept { return count_ ? sum_ / static_cast<double>(count_) : 0.0; }
  // The upper edge of the bin holding the q-quantile [s], q in [0, 1].
  double quantile(double q) const noexcept {
    if (count_ == 0) return 0.0;
    const auto target = static_cast<std::uint64_t>(q * static_cast<double>(count_ - 1)) + 1;
    std::uint64_t seen = 0;
    for (std::size_t i = 0; i < kBins; ++i) {
      seen += bins_[i];
      if (seen >= target) return static_cast<double>(i + 1) * 1e-6;
    }
    return max_;
  }
  void reset() noexcept { *this = CycleStatistics(); }

 private:
  std::array<std::uint32_t, kBins> bins_{};
  std::uint64_t count_ = 0;
  double sum_ = 0.0;
  double min_ = std::numeric_limits<double>::infinity();
  double max_ = 0.0;
};

}  // namespace pmfbc_motion
