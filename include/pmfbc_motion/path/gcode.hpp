// The G-code subset a part program may use: G0, G1, G2, G3 (arc centre I/J/K, incremental from the
// start point, or radius R: positive for arcs up to 180 deg, negative beyond), G17/G18/G19 planes,
// G20/G21 (inch/mm), G90/G91 (absolute/incremental), F (feed per minute in program units),
// comments in parentheses or after ';', line numbers N. Words are case-insensitive.
// An error names the line and column and what was expected; a program with an error yields
// nothing (parseGcode throws before returning any move).
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

#include "pmfbc_motion/path/segment.hpp"

namespace pmfbc_motion {

class GcodeError : public std::runtime_error {
 public:
  GcodeError(int line, int column, const std::string& what);
  int line() const { return line_; }
  int column() const { return column_; }

 private:
  int line_;
  int column_;
};

struct GcodeMove {
  Segment segment;
  double feed;  // [m/s]
  bool rapid;   // G0: at the rapid feed
  int line;     // 1-based program line
};

struct GcodeOptions {
  Eigen::Vector3d start = Eigen::Vector3d::Zero();  // [m] where the machine is
  double rapid_feed = 0.15;                         // [m/s] for G0
  double radius_tolerance = 1e-6;                   // [m] |start - centre| vs |end - centre|
};

// Throws GcodeError.
std::vector<GcodeMove> parseGcode(const std::string& program, const GcodeOptions& options = {});

}  // namespace pmfbc_motion
