// Shared helpers of the unit tests: the paper's machine config and digit-wise comparisons.
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "pmfbc_motion/config/machine_config.hpp"

namespace pmfbc_motion::test {

inline std::string sourcePath(const std::string& relative) {
  return std::string(PMFBC_SOURCE_DIR) + "/" + relative;
}

inline const MachineConfig& paperConfig() {
  static const MachineConfig cfg = loadMachineConfig(sourcePath("config/dyna1007.yaml"));
  return cfg;
}

inline CellDesign paperCase(const std::string& name) {
  return designCell(paperConfig().machine, paperConfig().caseSpec(name));
}

// True when `value` rounds to `printed` at `digits` significant digits of the printed number,
// i.e. |value - printed| <= half a unit of its last significant digit.
inline ::testing::AssertionResult agreesToDigits(double value, double printed, int digits) {
  const double unit = std::pow(10.0, std::floor(std::log10(std::abs(printed))) - digits + 1);
  if (std::abs(value - printed) <= 0.5 * unit) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << value << " does not agree with the printed " << printed
                                       << " to " << digits << " significant digits";
}

inline ::testing::AssertionResult withinRelative(double value, double printed, double tolerance) {
  if (std::abs(value - printed) <= tolerance * std::abs(printed))
    return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure()
         << value << " is not within " << tolerance * 100 << " % of " << printed << " (off by "
         << std::abs(value / printed - 1.0) * 100 << " %)";
}

}  // namespace pmfbc_motion::test
