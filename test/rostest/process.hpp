// The rostests' look at the cell's processes: the pid of a process by pgrep's pattern.
#pragma once

#include <cstdio>
#include <string>

namespace pmfbc_motion::test {

// The first pid `pgrep ARGS` prints (e.g. "-x cell_designer", "-f 'nodelet manager'"), 0 for none.
inline int pidOf(const std::string& pgrep_args) {
  int pid = 0;
  if (FILE* p = popen(("pgrep " + pgrep_args).c_str(), "r")) {
    if (std::fscanf(p, "%d", &pid) != 1) pid = 0;
    pclose(p);
  }
  return pid;
}

}  // namespace pmfbc_motion::test
