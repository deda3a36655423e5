// A simulated DYNA 1007 feed axis (DESIGN.md, The drive bridge): the true velocity loop and the
// integrator (LinearAxis), with
//   friction as an input disturbance, w = the last true position increment per sample,
//     f = sign(w) (Fc + (Fs - Fc) exp(-(w/ws)^2)) + sigma w,
//   stiction: an axis at rest (|w| below 1 % of ws, or w changed sign since the last sample) stays
//     stuck while |u| <= Fs (u_eff = 0, the velocity loop held at rest); above Fs it breaks away
//     against the static friction Fs,
//   an encoder quantising the measured position (resolution), with optional Gaussian noise
//     (seeded, so runs repeat), velocity = difference of measured positions,
//   load-disturbance steps added to the command at given cycles,
//   injected faults: a frozen encoder and a drive fault from given cycles.
// Commands and friction are per sample [m] (Fc etc. are given in m/s and converted with T).
// Realtime: apply() and the accessors are noexcept and never allocate.
#pragma once

#include <cstdint>
#include <random>
#include <vector>

#include "pmfbc_motion/plant/linear_axis.hpp"

namespace pmfbc_motion {

struct FrictionParams {
  double coulomb = 0.8e-3;   // Fc [m/s]
  double stiction = 1.2e-3;  // Fs [m/s]
  double stribeck = 1.0e-3;  // ws [m/s]
  double viscous = 0.0;      // sigma [1]
  bool enabled = true;
};

struct LoadStep {
  std::uint64_t cycle = 0;
  double value = 0.0;  // [m/s] added to the velocity command from `cycle` on
};

struct SimulatedAxisParams {
  TransferFunction velocity_loop{{0.0, 1.0}, {1.0}, 1e-3};
  FrictionParams friction;
  double encoder_resolution = 1e-6;  // [m]; 0 = no quantisation
  double noise = 0.0;                // [m] standard deviation of the position measurement noise
  std::uint32_t seed = 1;
  double initial_position = 0.0;  // [m]
  std::vector<LoadStep> load_steps;
  std::int64_t freeze_encoder_at = -1;  // cycle; -1 = never
  std::int64_t drive_fault_at = -1;     // cycle; -1 = never
};

class SimulatedAxis {
 public:
  explicit SimulatedAxis(const SimulatedAxisParams& params);

  // Applies the velocity command of cycle k (per sample [m]) and advances to k + 1.
  void apply(double command) noexcept;
  // The measurement of the current cycle.
  double measuredPosition() const noexcept { return measured_; }             // [m]
  double measuredIncrement() const noexcept { return measured_increment_; }  // [m per sample]
  double truePosition() const noexcept { return axis_.position(); }
  bool stuck() const noexcept { return stuck_; }
  bool driveFault() const noexcept { return fault_; }
  bool encoderFrozen() const noexcept { return frozen_; }
  std::uint64_t cycle() const noexcept { return cycle_; }
  // The friction force of the last cycle [m per sample], for inspection.
  double lastFriction() const noexcept { return last_friction_; }

 private:
  double friction(double w, double u) const noexcept;
  void measure() noexcept;

  SimulatedAxisParams p_;
  LinearAxis axis_;
  double ts_;
  std::mt19937 rng_;
  std::normal_distribution<double> noise_{0.0, 1.0};
  double measured_ = 0.0;
  double measured_increment_ = 0.0;
  double last_friction_ = 0.0;
  double last_w_ = 0.0;
  bool stuck_ = true;
  bool fault_ = false;
  bool frozen_ = false;
  std::uint64_t cycle_ = 0;
};

}  // namespace pmfbc_motion
