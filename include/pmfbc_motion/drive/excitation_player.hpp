// Plays an identification excitation open loop on one axis of the drive bridge: from its start
// cycle, the axis's command is the next velocity of the sequence and every other axis's is zero;
// afterwards the player reports done. Safety: the axis leaving max_travel from its position at the
// start, or a following error
//   |x(k) - x0 - gain · T · sum_{j<k} v(j)|  (gain: the axis's expected DC gain)
// above max_following_error, reports a fault with the reason. ROS-free; step() is noexcept and
// never allocates.
#pragma once

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

namespace pmfbc_motion {

struct ExcitationRequest {
  std::size_t axis = 0;
  std::vector<double> velocity;       // [m/s] per cycle
  double max_travel = 0.3;            // [m]
  double max_following_error = 0.01;  // [m]
  double gain = 1.0;
};

class ExcitationPlayer {
 public:
  enum class Step { kIdle, kPlaying, kDone, kFault };

  explicit ExcitationPlayer(double sample_time) : ts_(sample_time) {}

  // Plays `request` from cycle `start` on (the position read at `start` is the reference x0).
  void start(ExcitationRequest request, std::uint64_t start) {
    request_ = std::move(request);
    start_ = start;
    active_ = true;
    started_ = false;
    commanded_ = 0.0;
  }
  bool active() const noexcept { return active_; }
  void cancel() noexcept { active_ = false; }
  std::size_t axis() const noexcept { return request_.axis; }
  const char* reason() const noexcept { return reason_; }

  // Cycle k with the axis's position read in it: sets `commands` (one per axis) while playing.
  Step step(std::uint64_t k, double position, std::vector<double>& commands) noexcept {
    if (!active_ || k < start_) return Step::kIdle;
    if (!started_) {
      x0_ = position;
      started_ = true;
    }
    const std::size_t i = static_cast<std::size_t>(k - start_);
    const double travel = std::abs(position - x0_);
    const double ferror = std::abs(position - x0_ - request_.gain * commanded_);
    if (travel > request_.max_travel) {
      std::snprintf(reason_, sizeof(reason_),
                    "excitation: the axis travelled %.4g m, beyond %.4g m", travel,
                    request_.max_travel);
      active_ = false;
      return Step::kFault;
    }
    if (ferror > request_.max_following_error) {
      std::snprintf(reason_, sizeof(reason_),
                    "excitation: following error %.4g m, beyond %.4g m at sample %zu", ferror,
                    request_.max_following_error, i);
      active_ = false;
      return Step::kFault;
    }
    if (i >= request_.velocity.size()) {
      active_ = false;
      return Step::kDone;
    }
    for (double& c : commands) c = 0.0;
    commands[request_.axis] = request_.velocity[i];
    commanded_ += request_.velocity[i] * ts_;
    return Step::kPlaying;
  }

 private:
  double ts_;
  ExcitationRequest request_;
  std::uint64_t start_ = 0;
  bool active_ = false;
  bool started_ = false;
  double x0_ = 0.0;
  double commanded_ = 0.0;  // [m] the integrated velocity so far
  char reason_[160] = "";
};

}  // namespace pmfbc_motion
