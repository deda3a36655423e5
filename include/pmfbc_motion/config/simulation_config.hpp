// The simulated cell's part of the machine config: the `simulation` section (friction, encoder,
// noise, disturbances and injected faults, per axis) and the bridge's `limits`, on top of the axes'
// true velocity loops. Validated once, here; errors name the file, line, key and value.
#pragma once

#include <string>
#include <vector>

#include "pmfbc_motion/drive/safety_supervisor.hpp"
#include "pmfbc_motion/plant/simulated_axis.hpp"

namespace pmfbc_motion {

struct CellSimulationConfig {
  std::vector<std::string> axis_names;
  std::vector<SimulatedAxisParams> axes;
  std::vector<AxisLimits> limits;
  double sample_time = 0.001;
};

// Throws ConfigError.
CellSimulationConfig loadSimulationConfig(const std::string& path);
CellSimulationConfig parseSimulationConfig(const std::string& yaml_text, const std::string& source);

}  // namespace pmfbc_motion
