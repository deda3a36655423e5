// Loading and validating the machine config (config/dyna1007.yaml) and plants files into the core's
// typed structs. Uses yaml-cpp, so it is its own library beside the std+Eigen core. Everything is
// checked once, here; an error names the file, the key and the bad value.
#pragma once

#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "pmfbc_motion/control/design_check.hpp"
#include "pmfbc_motion/design/cell_designer.hpp"

namespace pmfbc_motion {

class ConfigError : public std::runtime_error {
 public:
  explicit ConfigError(const std::string& what) : std::runtime_error(what) {}
};

struct MachineConfig {
  std::string source;  // file name, for messages
  MachineModel machine;
  std::string nominal_method;  // "given" or "balanced_truncation"
  std::size_t nominal_order = 0;
  bool nominal_match_dc_gain = false;
  std::vector<std::string> case_names;  // in file order
  std::map<std::string, CaseSpec> cases;
  DesignLimits design_limits;  // design_limits: what every design must meet on the plants

  const CaseSpec& caseSpec(const std::string& name) const;  // throws ConfigError naming the cases
};

// The machine config: sample_time, unacceptable_zero_radius, transport_delay,
// axes.<name>.{plant, nominal}, nominal_model, cases.<name>, design_limits. The top-level keys of
// the other components (simulation, limits, trajectory) are theirs; any other top-level key, and a
// key given twice anywhere, is an error. Throws ConfigError.
MachineConfig loadMachineConfig(const std::string& path);
MachineConfig parseMachineConfig(const std::string& yaml_text, const std::string& source);

// A plants file: sample_time, axes.<name>.{num, den}. Both the plant and the nominal model of the
// returned machine are the file's models. Throws ConfigError.
MachineModel loadPlantsFile(const std::string& path);
MachineModel parsePlantsFile(const std::string& yaml_text, const std::string& source);

}  // namespace pmfbc_motion
