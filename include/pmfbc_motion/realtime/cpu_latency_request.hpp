// A request for the CPUs' wake-up latency (Linux PM QoS, /dev/cpu_dma_latency): while it is held,
// the kernel keeps idle CPUs out of idle states whose exit latency exceeds the request. 0 keeps
// them polling instead of halting, so a CPU that wakes the cycle thread, and the caches that thread
// finds, are not handed back to the host between cycles. This is what cyclictest asks for by
// default, and what LinuxCNC's setup guides ask of the BIOS (C-states off). Its cost: idle CPUs
// spin (counted as idle), using power, and a VM's host, at 100 %.
//
// The kernel drops the request when the file is closed: here, when the object goes. Shared by the
// realtime drive bridge and the latency benchmarks. POSIX, so outside the core (which includes only
// the standard library and Eigen: cmake/check_core_includes.cmake).
#pragma once

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <string>
#include <utility>

namespace pmfbc_motion {

class CpuLatencyRequest {
 public:
  static constexpr const char* kDevice = "/dev/cpu_dma_latency";

  // What a request may ask for [us]: kNone (no request) or 0 .. kMaxMicroseconds.
  static constexpr long kNone = -1;
  static constexpr long kMaxMicroseconds = 1000000;
  static bool valid(long microseconds) noexcept {
    return microseconds == kNone || (microseconds >= 0 && microseconds <= kMaxMicroseconds);
  }
  // A command-line value: an integer valid() accepts and nothing after it.
  static bool parse(const char* text, std::int32_t* microseconds) noexcept {
    char* end = nullptr;
    errno = 0;
    const long value = std::strtol(text, &end, 10);
    if (end == text || *end != '\0' || errno == ERANGE || !valid(value)) return false;
    *microseconds = static_cast<std::int32_t>(value);
    return true;
  }

  CpuLatencyRequest() = default;  // no request
  // Asks for at most `microseconds` (>= 0) of wake-up latency; held() says whether the kernel
  // took it, error() why not (e.g. the device needs root). A negative value (kNone) asks nothing.
  explicit CpuLatencyRequest(std::int32_t microseconds, const char* device = kDevice) {
    if (microseconds < 0) {
      error_ = "a negative latency is no request";
      return;
    }
    const int fd = ::open(device, O_WRONLY | O_CLOEXEC);
    if (fd < 0) {
      error_ = std::string(device) + ": " + std::strerror(errno);
      return;
    }
    if (::write(fd, &microseconds, sizeof(microseconds)) != sizeof(microseconds)) {
      error_ = std::string(device) + ": write: " + std::strerror(errno);
      ::close(fd);
      return;
    }
    fd_ = fd;
    microseconds_ = microseconds;
  }
  ~CpuLatencyRequest() { release(); }
  CpuLatencyRequest(CpuLatencyRequest&& other) noexcept { *this = std::move(other); }
  CpuLatencyRequest& operator=(CpuLatencyRequest&& other) noexcept {
    if (this != &other) {
      release();
      fd_ = std::exchange(other.fd_, -1);
      microseconds_ = other.microseconds_;
      error_ = std::move(other.error_);
    }
    return *this;
  }
  CpuLatencyRequest(const CpuLatencyRequest&) = delete;
  CpuLatencyRequest& operator=(const CpuLatencyRequest&) = delete;

  bool held() const noexcept { return fd_ >= 0; }
  std::int32_t microseconds() const noexcept { return microseconds_; }
  const std::string& error() const noexcept { return error_; }

  // The latency the kernel now keeps to, over every request [us] (what the device reads; with none
  // held, the kernel's default, 2000000000), or -1 if it cannot be read.
  static std::int64_t current(const char* device = kDevice) {
    const int fd = ::open(device, O_RDONLY | O_CLOEXEC);
    if (fd < 0) return -1;
    std::int32_t value = 0;
    const bool ok = ::read(fd, &value, sizeof(value)) == sizeof(value);
    ::close(fd);
    return ok ? value : -1;
  }

 private:
  void release() noexcept {
    if (fd_ >= 0) ::close(fd_);
    fd_ = -1;
  }
  int fd_ = -1;
  std::int32_t microseconds_ = -1;
  std::string error_;
};

}  // namespace pmfbc_motion
