// The cell-level design: one call that designs every axis of a machine for one of the paper's
// controller cases (i)-(vi), any combination of feedback, DDOB and ZPETC, or the conventional
// baseline pid_ff (LinuxCNC's pid with feedforward, pid_ff.hpp; no DDOB or ZPETC with it). PMFBC
// needs all axes' plants at once, so this is the only place designs are made; the ROS designer node
// and the pmfbc_design tool both call it.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "pmfbc_motion/design/ddob_designer.hpp"
#include "pmfbc_motion/design/friction_ff.hpp"
#include "pmfbc_motion/design/pid_ff.hpp"
#include "pmfbc_motion/design/pmfbc_designer.hpp"
#include "pmfbc_motion/design/transfer_function.hpp"
#include "pmfbc_motion/design/zpetc_designer.hpp"

namespace pmfbc_motion {

// What the designer knows about the machine: every axis's true velocity loop (what the simulation
// runs) and the nominal model the model-based designs use (e.g. the reduced eq. 7-8).
struct MachineModel {
  double sample_time = 0.001;  // [s]
  double unacceptable_zero_radius = 0.8;
  std::vector<std::string> axis_names;
  std::vector<TransferFunction> plants;   // true V_i
  std::vector<TransferFunction> nominal;  // nominal V_i
  // Samples of delay between the controllers and the drives beyond the velocity loops' own: 0 for
  // the simulated backend, 1 through LinuxCNC HAL (a command computed from feedback(k) is applied
  // in servo period k + 1). Every design is made, and checked, on z^-d·V.
  std::size_t transport_delay = 0;
};

// What the controllers of axis i see: z^-transport_delay · (its plant or nominal model).
TransferFunction loopPlant(const MachineModel& machine, std::size_t axis);
TransferFunction loopNominal(const MachineModel& machine, std::size_t axis);

enum class FeedbackKind { kProportional, kMatchedDcGain, kPmfbc, kPidFf };
enum class DesignModel { kPlant, kNominal };  // which models a case designs on

struct CaseSpec {
  std::string name;
  FeedbackKind feedback = FeedbackKind::kPmfbc;
  DesignModel model = DesignModel::kNominal;
  std::vector<double> gains;       // proportional: one per axis
  std::size_t reference_axis = 0;  // matched DC gain
  double reference_gain = 0.07;    // matched DC gain
  Polynomial alpha{2.2e-5};        // PMFBC
  std::vector<PidFfGains> pid;     // pid_ff: one per axis
  std::optional<DdobOptions> ddob;
  std::optional<ZpetcOptions> zpetc;
  std::optional<FrictionFeedforward> friction;  // every axis's (friction_ff.hpp)
};

struct AxisDesign {
  std::string name;
  TransferFunction feedback;     // K_pi
  TransferFunction closed_loop;  // T_i designed (on the design model), reference to position
  // pid_ff: F, added to K's output from the reference (u = K (r_f - a) + F r_f); else zero.
  TransferFunction feedforward{{0.0}, {1.0}, 0.001};
  std::optional<DdobDesign> ddob;
  std::optional<Lemma31Result> lemma31;  // checked against the true plant
  std::optional<ZpetcDesign> zpetc;
  std::optional<FrictionFeedforward> friction;
};

struct CellDesign {
  std::string case_name;
  double sample_time = 0.001;
  bool matched = false;  // every axis has the same closed loop by construction (PMFBC)
  std::vector<AxisDesign> axes;
};

// Throws DesignError with the case and axis named for a design that cannot be made, including a
// DDOB that fails Lemma 3.1 against the true plant.
CellDesign designCell(const MachineModel& machine, const CaseSpec& spec);

}  // namespace pmfbc_motion
