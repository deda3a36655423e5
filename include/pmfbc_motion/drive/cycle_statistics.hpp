// Timing statistics of the cycle master (period, wake-up jitter, command latency): min, mean, max
// and percentiles from a fixed histogram: 0.1 us bins below 100 us (the pipeline latency's p50 is a
// few us: 1 us bins hid what a change of a fraction of one did), 1 us bins from there up to 20 ms
// (larger values land in the last bin and still count in max). Realtime: add() is noexcept and
// never allocates.
#pragma once

#include <array>
#include <cstdint>
#include <limits>

namespace pmfbc_motion {

class CycleStatistics {
 public:
  static constexpr double kFineUpTo = 100e-6;        // [s]
  static constexpr std::size_t kFineBins = 1000;     // 0.1 us each, [0, 100 us)
  static constexpr std::size_t kCoarseBins = 19900;  // 1 us each, [100 us, 20 ms)
  static constexpr std::size_t kBins = kFineBins + kCoarseBins;

  void add(double seconds) noexcept {
    ++count_;
    sum_ += seconds;
    min_ = seconds < min_ ? seconds : min_;
    max_ = seconds > max_ ? seconds : max_;
    ++bins_[bin(seconds)];
  }
  std::uint64_t count() const noexcept { return count_; }
  double min() const noexcept { return count_ ? min_ : 0.0; }
  double max() const noexcept { return count_ ? max_ : 0.0; }
  double mean() const noexcept { return count_ ? sum_ / static_cast<double>(count_) : 0.0; }
  // The upper edge of the bin holding the q-quantile [s], q in [0, 1] (at most max() beyond the
  // last bin).
  double quantile(double q) const noexcept {
    if (count_ == 0) return 0.0;
    const auto target = static_cast<std::uint64_t>(q * static_cast<double>(count_ - 1)) + 1;
    std::uint64_t seen = 0;
    for (std::size_t i = 0; i + 1 < kBins; ++i) {
      seen += bins_[i];
      if (seen >= target) return upperEdge(i);
    }
    return max_;
  }
  void reset() noexcept { *this = CycleStatistics(); }

  // The bin of a value, and a bin's upper edge [s].
  static std::size_t bin(double seconds) noexcept {
    if (!(seconds > 0.0)) return 0;  // also NaN
    if (seconds < kFineUpTo) {
      const auto b = static_cast<std::size_t>(seconds * 1e7);
      return b < kFineBins ? b : kFineBins - 1;
    }
    const double us = seconds * 1e6 - 100.0;
    if (!(us < static_cast<double>(kCoarseBins - 1))) return kBins - 1;
    return kFineBins + static_cast<std::size_t>(us);
  }
  static double upperEdge(std::size_t bin) noexcept {
    if (bin < kFineBins) return static_cast<double>(bin + 1) * 1e-7;
    return (100.0 + static_cast<double>(bin - kFineBins + 1)) * 1e-6;
  }

 private:
  std::array<std::uint32_t, kBins> bins_{};
  std::uint64_t count_ = 0;
  double sum_ = 0.0;
  double min_ = std::numeric_limits<double>::infinity();
  double max_ = 0.0;
};

}  // namespace pmfbc_motion
