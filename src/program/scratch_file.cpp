#include "pmfbc_motion/program/scratch_file.hpp"

#include <stdlib.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>

namespace pmfbc_motion {

ScratchFile::ScratchFile(const std::string& text) {
  char dir[] = "/tmp/pmfbc_program.XXXXXX";
  if (!mkdtemp(dir)) return;
  dir_ = dir;
  path_ = dir_ + "/program.ngc";
  std::ofstream out(path_);
  out << text;
  if (!text.empty() && text.back() != '\n') out << '\n';
  if (!out) path_.clear();
}

ScratchFile::~ScratchFile() {
  if (dir_.empty()) return;
  std::remove((dir_ + "/program.ngc").c_str());
  rmdir(dir_.c_str());
}

}  // namespace pmfbc_motion
