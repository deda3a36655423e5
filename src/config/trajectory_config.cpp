#include "pmfbc_motion/config/trajectory_config.hpp"

#include <limits>

#include "pmfbc_motion/config/machine_config.hpp"
#include "pmfbc_motion/config/simulation_config.hpp"
#include "yaml_field.hpp"

namespace pmfbc_motion {
namespace {

void readAxis(const Field& f, PathLimits& l, int i) {
  f.requireMap({"max_velocity", "max_acceleration", "max_jerk"});
  if (f.has("max_velocity")) l.axis_velocity[i] = f["max_velocity"].positive();
  if (f.has("max_acceleration")) l.axis_acceleration[i] = f["max_acceleration"].positive();
  if (f.has("max_jerk")) l.axis_jerk[i] = f["max_jerk"].positive();
}

}  // namespace

void travelBox(const TrajectoryConfig& config, Eigen::Vector3d* lo, Eigen::Vector3d* hi) {
  *lo = Eigen::Vector3d::Constant(-std::numeric_limits<double>::infinity());
  *hi = -*lo;
  for (std::size_t i = 0; i < config.min_position.size() && i < 3; ++i) {
    (*lo)[static_cast<Eigen::Index>(i)] = config.min_position[i];
    (*hi)[static_cast<Eigen::Index>(i)] = config.max_position[i];
  }
}

TrajectoryConfig parseTrajectoryConfig(const std::string& yaml_text, const std::string& source) {
  const MachineConfig machine = parseMachineConfig(yaml_text, source);
  const Field top(parseYamlText(yaml_text, source), "", source);
  TrajectoryConfig c;
  c.axis_names = machine.machine.axis_names;
  c.sample_time = machine.machine.sample_time;
  for (const AxisLimits& l : parseSimulationConfig(yaml_text, source).limits) {
    c.min_position.push_back(l.min_position);
    c.max_position.push_back(l.max_position);
  }
  if (c.axis_names.size() > 3)
    top["axes"].fail("the trajectory generator drives at most 3 axes (X, Y, Z), got " +
                     std::to_string(c.axis_names.size()));
  if (!top.has("trajectory")) return c;
  const Field t = top["trajectory"];
  t.requireMap({"acceleration", "jerk", "rapid_feed", "max_override", "axes", "path_mode",
                "path_tolerance"});
  if (t.has("acceleration")) c.limits.acceleration = t["acceleration"].positive();
  if (t.has("jerk")) c.limits.jerk = t["jerk"].positive();
  if (t.has("rapid_feed")) c.rapid_feed = t["rapid_feed"].positive();
  if (t.has("max_override")) {
    c.max_override = t["max_override"].number();
    if (c.max_override < 1.0 || c.max_override > 10.0)
      t["max_override"].fail("must be in [1, 10], got " + std::to_string(c.max_override));
  }
  if (t.has("path_mode")) {
    const std::string m = t["path_mode"].text();
    if (m == "exact_stop")
      c.path_mode.path = PathMode::kExactStop;
    else if (m == "exact_path")
      c.path_mode.path = PathMode::kExactPath;
    else if (m == "continuous")
      c.path_mode.path = PathMode::kContinuous;
    else
      t["path_mode"].fail(
          "expected exact_stop (G61.1), exact_path (G61) or continuous (G64), got '" + m + "'");
  }
  if (t.has("path_tolerance")) {
    const double p = t["path_tolerance"].number();
    if (!(p >= 0.0) || !(p <= 0.01))
      t["path_tolerance"].fail("must be in [0, 0.01] m, got " + std::to_string(p));
    c.path_mode.tolerance = c.path_mode.naivecam_tolerance = p;
  }
  if (t.has("axes")) {
    const Field axes = t["axes"];
    std::set<std::string> allowed(c.axis_names.begin(), c.axis_names.end());
    allowed.insert("default");
    axes.requireMap(allowed);
    for (int i = 0; i < static_cast<int>(c.axis_names.size()); ++i) {
      if (axes.has("default")) readAxis(axes["default"], c.limits, i);
      if (axes.has(c.axis_names[static_cast<std::size_t>(i)]))
        readAxis(axes[c.axis_names[static_cast<std::size_t>(i)]], c.limits, i);
    }
  }
  return c;
}

TrajectoryConfig loadTrajectoryConfig(const std::string& path) {
  return parseTrajectoryConfig(readTextFile(path), path);
}

}  // namespace pmfbc_motion
