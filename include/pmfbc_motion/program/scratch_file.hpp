// A program's text in a private directory in /tmp (mkdtemp), for the interpreter, which reads
// files: removed with the object.
#pragma once

#include <string>

namespace pmfbc_motion {

class ScratchFile {
 public:
  explicit ScratchFile(const std::string& text);
  ~ScratchFile();
  ScratchFile(const ScratchFile&) = delete;
  ScratchFile& operator=(const ScratchFile&) = delete;
  // The file ("" when it could not be written).
  const std::string& path() const { return path_; }

 private:
  std::string dir_;
  std::string path_;
};

}  // namespace pmfbc_motion
