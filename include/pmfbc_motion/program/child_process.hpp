// Runs a program as a child process with a time limit and a limit on its output: what a caller
// does with a helper it does not trust to end (a part program may loop for ever). The child gets
// no inherited descriptors but its stdin (/dev/null), stdout and stderr, no blocked signals, and
// its own working directory. Safe to call from a multithreaded process (fork, then only
// async-signal-safe calls until exec). Linux.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace pmfbc_motion {

struct ChildResult {
  int exit_status = -1;  // the child's exit status; -1 when it was killed or did not start
  int signal = 0;        // the signal that ended it (0 = none)
  bool timed_out = false;
  bool output_limited = false;  // stopped: stdout grew beyond the limit
  std::string out;              // its stdout (up to the limit)
  std::string err;              // its stderr (the first 64 KiB)
  std::string failure;          // why it did not start ("" = it ran)
};

ChildResult runChild(const std::vector<std::string>& argv, const std::string& directory,
                     double timeout, std::size_t max_output);

}  // namespace pmfbc_motion
