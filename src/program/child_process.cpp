#include "pmfbc_motion/program/child_process.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <sstream>

namespace pmfbc_motion {

namespace {

// Starts argv[0] with stdin /dev/null, stdout and stderr into pipes (the read ends in out, err), in
// `directory` ("" = /): the child's pid, or -1 and `failure`.
pid_t spawn(const std::vector<std::string>& argv, const std::string& directory, int* out, int* err,
            std::string* failure) {
  if (argv.empty()) {
    *failure = "no program to run";
    return -1;
  }
  std::vector<char*> args;
  args.reserve(argv.size() + 1);
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  const char* dir = directory.empty() ? "/" : directory.c_str();

  int o[2], e[2];
  if (pipe2(o, O_CLOEXEC) != 0) {
    *failure = std::string("pipe: ") + std::strerror(errno);
    return -1;
  }
  if (pipe2(e, O_CLOEXEC) != 0) {
    *failure = std::string("pipe: ") + std::strerror(errno);
    close(o[0]), close(o[1]);
    return -1;
  }
  const pid_t pid = fork();
  if (pid < 0) {
    *failure = std::string("fork: ") + std::strerror(errno);
    for (int fd : {o[0], o[1], e[0], e[1]}) close(fd);
    return -1;
  }
  if (pid == 0) {
    // The child: only async-signal-safe calls until exec.
    sigset_t none;
    sigemptyset(&none);
    sigprocmask(SIG_SETMASK, &none, nullptr);
    const int null = open("/dev/null", O_RDONLY);
    if (null < 0 || dup2(null, 0) < 0 || dup2(o[1], 1) < 0 || dup2(e[1], 2) < 0 || chdir(dir) != 0)
      _exit(127);
    close_range(3, ~0U, 0);
    execv(args[0], args.data());
    _exit(127);
  }
  close(o[1]);
  close(e[1]);
  *out = o[0];
  *err = e[0];
  return pid;
}

constexpr std::size_t kMaxErr = std::size_t{64} * 1024;

void reap(pid_t pid, ChildResult& r) {
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (WIFEXITED(status)) r.exit_status = WEXITSTATUS(status);
  if (WIFSIGNALED(status)) r.signal = WTERMSIG(status);
}

}  // namespace

std::string firstLines(const std::string& text, std::size_t n) {
  std::istringstream in(text);
  std::string line, out;
  for (std::size_t i = 0; i < n && std::getline(in, line); ++i) out += (i ? " | " : "") + line;
  return out;
}

ChildResult runChild(const std::vector<std::string>& argv, const std::string& directory,
                     double timeout, std::size_t max_output) {
  ChildResult r;
  int out[1], err[1];
  const pid_t pid = spawn(argv, directory, out, err, &r.failure);
  if (pid < 0) return r;

  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout);
  pollfd fds[2] = {{out[0], POLLIN, 0}, {err[0], POLLIN, 0}};
  int open_fds = 2;
  char buf[65536];
  while (open_fds > 0) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
        deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0) {
      r.timed_out = true;
      break;
    }
    const int n = poll(fds, 2, static_cast<int>(std::min<long long>(left.count(), 1000)));
    if (n < 0 && errno != EINTR) break;
    for (pollfd& p : fds) {
      if (p.fd < 0 || !(p.revents & (POLLIN | POLLHUP | POLLERR))) continue;
      const ssize_t got = read(p.fd, buf, sizeof buf);
      if (got < 0 && errno == EINTR) continue;
      if (got <= 0) {
        close(p.fd);
        p.fd = -1;
        --open_fds;
        continue;
      }
      std::string& to = p.fd == out[0] ? r.out : r.err;
      if (&to == &r.err && r.err.size() >= kMaxErr) continue;
      to.append(buf, static_cast<std::size_t>(got));
    }
    if (r.out.size() > max_output) {
      r.output_limited = true;
      r.out.resize(max_output);
      break;
    }
  }
  for (pollfd& p : fds)
    if (p.fd >= 0) close(p.fd);
  if (r.timed_out || r.output_limited) kill(pid, SIGKILL);
  reap(pid, r);
  if (r.exit_status == 127 && r.out.empty()) r.failure = "could not run " + argv[0];
  return r;
}

ChildStream::ChildStream(const std::vector<std::string>& argv, const std::string& directory)
    : name_(argv.empty() ? "" : argv[0]) {
  pid_ = spawn(argv, directory, &out_, &err_, &failure_);
}

ChildStream::~ChildStream() {
  if (pid_ < 0) return;
  kill(pid_, SIGKILL);
  finish();
}

bool ChildStream::readLine(std::string& line, double timeout) {
  timed_out_ = false;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout);
  char buf[65536];
  for (;;) {
    const std::size_t nl = buffer_.find('\n', start_);
    if (nl != std::string::npos) {
      line.assign(buffer_, start_, nl - start_);
      start_ = nl + 1;
      if (start_ > buffer_.size() / 2) {
        buffer_.erase(0, start_);
        start_ = 0;
      }
      return true;
    }
    if (out_ < 0) {  // its stdout has ended: a last line without a newline, then nothing
      if (start_ < buffer_.size()) {
        line.assign(buffer_, start_, std::string::npos);
        buffer_.clear();
        start_ = 0;
        return true;
      }
      return false;
    }
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
        deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0) {
      timed_out_ = true;
      return false;
    }
    pollfd fds[2] = {{out_, POLLIN, 0}, {err_, POLLIN, 0}};
    const int n =
        poll(fds, err_ >= 0 ? 2 : 1, static_cast<int>(std::min<long long>(left.count(), 1000)));
    if (n < 0 && errno != EINTR) return false;
    for (pollfd& p : fds) {
      if (p.fd < 0 || !(p.revents & (POLLIN | POLLHUP | POLLERR))) continue;
      const ssize_t got = read(p.fd, buf, sizeof buf);
      if (got < 0 && errno == EINTR) continue;
      int& fd = p.fd == out_ ? out_ : err_;
      if (got <= 0) {
        close(fd);
        fd = -1;
        continue;
      }
      if (&fd == &out_)
        buffer_.append(buf, static_cast<std::size_t>(got));
      else if (err_text_.size() < kMaxErr)
        err_text_.append(buf, static_cast<std::size_t>(got));
    }
  }
}

ChildResult ChildStream::finish() {
  ChildResult r;
  r.failure = failure_;
  if (pid_ < 0) return r;
  for (int* fd : {&out_, &err_})
    if (*fd >= 0) {
      if (fd == &err_) {  // what it wrote last, up to the limit
        char buf[4096];
        ssize_t got;
        while (err_text_.size() < kMaxErr && (got = read(*fd, buf, sizeof buf)) > 0)
          err_text_.append(buf, static_cast<std::size_t>(got));
      }
      close(*fd);
      *fd = -1;
    }
  reap(pid_, r);
  pid_ = -1;
  r.err = err_text_;
  if (r.exit_status == 127) r.failure = "could not run " + name_;
  return r;
}

}  // namespace pmfbc_motion
