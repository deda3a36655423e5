// Shared helpers of the unit tests: the paper's machine config and digit-wise comparisons.
#pragma once

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "pmfbc_motion/config/machine_config.hpp"

namespace pmfbc_motion::test {

// A command line's exit status and its output (stdout and stderr).
struct ToolRun {
  int status = -1;
  std::string output;
};
inline ToolRun runCommand(const std::string& command) {
  ToolRun r;
  FILE* pipe = popen((command + " 2>&1").c_str(), "r");
  if (pipe == nullptr) return r;
  std::array<char, 4096> buf{};
  std::size_t n = 0;
  while ((n = fread(buf.data(), 1, buf.size(), pipe)) > 0) r.output.append(buf.data(), n);
  const int status = pclose(pipe);
  r.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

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
