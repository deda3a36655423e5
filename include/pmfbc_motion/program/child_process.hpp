// Runs a program as a child process with a time limit and a limit on its output: what a caller
// does with a helper it does not trust to end (a part program may loop for ever). The child gets
// no inherited descriptors but its stdin (/dev/null), stdout and stderr, no blocked signals, and
// its own working directory. Safe to call from a multithreaded process (fork, then only
// async-signal-safe calls until exec). Linux.
#pragma once

#include <sys/types.h>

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

// The first n lines of a child's stderr, joined by " | " (for one line of error text).
std::string firstLines(const std::string& text, std::size_t n);

// A child read as a stream: its stdout line by line as the caller wants it (a full pipe holds the
// child back meanwhile, so what is buffered stays small), its stderr kept (the first 64 KiB).
// The destructor kills a child that is still running and reaps it.
class ChildStream {
 public:
  ChildStream(const std::vector<std::string>& argv, const std::string& directory);
  ~ChildStream();
  ChildStream(const ChildStream&) = delete;
  ChildStream& operator=(const ChildStream&) = delete;

  const std::string& failure() const { return failure_; }  // why it did not start ("" = it ran)
  // The next line of its stdout (without the newline) within `timeout` s: false at the end of its
  // stdout, or on a timeout (timedOut()).
  bool readLine(std::string& line, double timeout);
  bool timedOut() const { return timed_out_; }
  // Waits for it to end: its exit status or signal and its stderr (`out` stays empty).
  ChildResult finish();

 private:
  std::string name_;
  pid_t pid_ = -1;
  int out_ = -1, err_ = -1;
  std::string failure_;
  std::string buffer_;  // of stdout, from start_
  std::size_t start_ = 0;
  std::string err_text_;
  bool timed_out_ = false;
};

}  // namespace pmfbc_motion
