#include "pmfbc_motion/config/file_access.hpp"

#include <fcntl.h>
#include <limits.h>
#include <stdlib.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>

namespace pmfbc_motion {
namespace {

std::string resolved(const std::string& path) {
  char buf[PATH_MAX];
  if (realpath(path.c_str(), buf) == nullptr) return "";
  return buf;
}

bool within(const std::string& path, const std::string& dir) {
  return !dir.empty() && path.size() > dir.size() && path.compare(0, dir.size(), dir) == 0 &&
         (dir.back() == '/' || path[dir.size()] == '/');
}

std::string list(const std::vector<std::string>& dirs) {
  std::string out;
  for (const std::string& d : dirs) out += (out.empty() ? "" : ", ") + d;
  return out;
}

// Opens `path` (named `name` by the caller) without blocking: a regular file of at most max_bytes,
// or FileAccessError; its size into `size`.
int openRegular(const std::string& path, const std::string& name, std::size_t max_bytes,
                const std::string& what, std::size_t* size) {
  const int fd = open(path.c_str(), O_RDONLY | O_NONBLOCK | O_NOCTTY | O_CLOEXEC);
  if (fd < 0)
    throw FileAccessError(what + " '" + name + "': cannot read it: " + std::strerror(errno));
  struct stat st {};
  if (fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    close(fd);
    throw FileAccessError(what + " '" + name + "' is not a regular file");
  }
  if (static_cast<std::size_t>(st.st_size) > max_bytes) {
    close(fd);
    throw FileAccessError(what + " '" + name + "' is " + std::to_string(st.st_size) +
                          " bytes, more than the " + std::to_string(max_bytes) + " allowed");
  }
  if (size) *size = static_cast<std::size_t>(st.st_size);
  return fd;
}

}  // namespace

std::string findCallerFile(const std::string& name, const std::vector<std::string>& dirs,
                           std::size_t max_bytes, const std::string& what) {
  if (dirs.empty())
    throw FileAccessError(what + " '" + name + "': no directory is configured to read from");
  std::string path;
  if (name.find('/') == std::string::npos) {
    for (const std::string& d : dirs)
      if (path.empty() && std::filesystem::exists(std::filesystem::path(d) / name))
        path = resolved((std::filesystem::path(d) / name).string());
    if (path.empty()) throw FileAccessError(what + " '" + name + "': not found in " + list(dirs));
  } else {
    path = resolved(name);
    if (path.empty())
      throw FileAccessError(what + " '" + name + "': cannot read it: " + std::strerror(errno));
  }
  bool allowed = false;
  for (const std::string& d : dirs) allowed = allowed || within(path, resolved(d));
  if (!allowed)
    throw FileAccessError(what + " '" + name + "' is not in a directory " + what +
                          "s are read from (" + list(dirs) + ")");
  const int fd = openRegular(path, name, max_bytes, what, nullptr);
  close(fd);
  return path;
}

std::string readCallerFile(const std::string& name, const std::vector<std::string>& dirs,
                           std::size_t max_bytes, const std::string& what, std::string* found) {
  const std::string path = findCallerFile(name, dirs, max_bytes, what);
  std::size_t size = 0;
  const int fd = openRegular(path, name, max_bytes, what, &size);
  std::string content(size, '\0');
  std::size_t got = 0;
  while (got < content.size()) {
    const ssize_t n = read(fd, &content[got], content.size() - got);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    got += static_cast<std::size_t>(n);
  }
  close(fd);
  content.resize(got);
  if (found) *found = path;
  return content;
}

std::string callerWritePath(const std::string& name, const std::string& dir,
                            const std::string& what) {
  if (dir.empty())
    throw FileAccessError(what + " '" + name + "': no directory is configured to write to");
  std::error_code error;
  std::filesystem::create_directories(dir, error);
  const std::string base = resolved(dir);
  if (base.empty())
    throw FileAccessError(what + " '" + name + "': cannot use the directory " + dir);
  const std::filesystem::path p(name);
  const std::filesystem::path target =
      name.find('/') == std::string::npos ? std::filesystem::path(base) / name : p;
  if (p.filename().empty() || p.filename() == "." || p.filename() == "..")
    throw FileAccessError(what + " '" + name + "': not a file name");
  const std::string parent = resolved(target.parent_path().string());
  if (parent != base)
    throw FileAccessError(what + " '" + name + "' is not in the directory " + what +
                          "s are written to (" + dir + ")");
  struct stat st {};
  if (lstat(target.c_str(), &st) == 0 && !S_ISREG(st.st_mode))
    throw FileAccessError(what + " '" + name + "' exists and is not a regular file");
  return (std::filesystem::path(base) / target.filename()).string();
}

}  // namespace pmfbc_motion
