// libFuzzer target: the machine config loader and its simulation and trajectory sections. Any input
// either loads or yields a ConfigError; anything else (another exception, a crash, a hang, a
// sanitizer report) is a bug.
#include <cstdint>
#include <string>

#include "pmfbc_motion/config/machine_config.hpp"
#include "pmfbc_motion/config/simulation_config.hpp"
#include "pmfbc_motion/config/trajectory_config.hpp"

using namespace pmfbc_motion;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    parseMachineConfig(text, "fuzz.yaml");
  } catch (const ConfigError&) {
    return 0;
  }
  try {
    parseSimulationConfig(text, "fuzz.yaml");
  } catch (const ConfigError&) {
  }
  try {
    parseTrajectoryConfig(text, "fuzz.yaml");
  } catch (const ConfigError&) {
  }
  return 0;
}
