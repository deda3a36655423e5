// Files named by the caller of a service (a G-code program, a plants file to read or to write):
// anyone who reaches the cell's ROS master can call its services, and the cell may run as root.
// Only files under configured directories are read or written, after every symbolic link is
// resolved; a name without a directory part is looked for in those directories, in order. A file
// read must be a regular file (opened without blocking: a FIFO, a device or a directory is refused
// before anything is read) of at most `max_bytes`. Errors name the file and why, and never quote
// its content. No ROS; Linux (realpath, open, fstat).
#pragma once

#include <cstddef>
#include <stdexcept>
#include <string>
#include <vector>

namespace pmfbc_motion {

class FileAccessError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The content of `name` (a path, or a bare name looked for in `dirs`). `what` names the kind of
// file in messages ("program", "plants file"); `path`, when given, receives where the file was
// found (every link resolved). Throws FileAccessError.
std::string readCallerFile(const std::string& name, const std::vector<std::string>& dirs,
                           std::size_t max_bytes, const std::string& what,
                           std::string* path = nullptr);

// Where `name` is (every link resolved), checked as readCallerFile checks it, without reading it:
// for a file another process reads (the interpreter a program). Throws FileAccessError.
std::string findCallerFile(const std::string& name, const std::vector<std::string>& dirs,
                           std::size_t max_bytes, const std::string& what);

// Where to write `name` (a bare name, or a path in `dir`): the path in `dir`, made if missing. A
// name that resolves elsewhere, or is a symbolic link, is refused. Throws FileAccessError.
std::string callerWritePath(const std::string& name, const std::string& dir,
                            const std::string& what);

}  // namespace pmfbc_motion
