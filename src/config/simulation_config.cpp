#include "pmfbc_motion/config/simulation_config.hpp"

#include "pmfbc_motion/config/machine_config.hpp"
#include "yaml_field.hpp"

#include <sstream>

namespace pmfbc_motion {
namespace {

void readFriction(const Field& f, FrictionParams& p) {
  f.requireMap({"coulomb", "stiction", "stribeck", "viscous", "enabled"});
  if (f.has("enabled")) p.enabled = f["enabled"].flag();
  if (f.has("coulomb")) p.coulomb = f["coulomb"].number();
  if (f.has("stiction")) p.stiction = f["stiction"].number();
  if (f.has("stribeck")) p.stribeck = f["stribeck"].positive();
  if (f.has("viscous")) p.viscous = f["viscous"].number();
  if (p.coulomb < 0.0) f["coulomb"].fail("must be >= 0");
  if (p.stiction < p.coulomb) f.fail("stiction must be >= coulomb");
}

void readAxis(const Field& f, SimulatedAxisParams& p) {
  f.requireMap({"friction", "encoder_resolution", "noise", "seed", "initial_position", "load_steps",
                "freeze_encoder_at", "drive_fault_at", "plant_gain"});
  if (f.has("friction")) readFriction(f["friction"], p.friction);
  if (f.has("encoder_resolution")) {
    p.encoder_resolution = f["encoder_resolution"].number();
    if (p.encoder_resolution < 0.0)
      f["encoder_resolution"].fail("must be >= 0 (0: no quantisation)");
  }
  if (f.has("noise")) {
    p.noise = f["noise"].number();
    if (p.noise < 0.0) f["noise"].fail("must be >= 0");
  }
  if (f.has("seed")) p.seed = static_cast<std::uint32_t>(f["seed"].count(0, 4294967295.0));
  if (f.has("initial_position")) p.initial_position = f["initial_position"].number();
  if (f.has("freeze_encoder_at"))
    p.freeze_encoder_at = static_cast<std::int64_t>(f["freeze_encoder_at"].count(0, 1e15));
  if (f.has("drive_fault_at"))
    p.drive_fault_at = static_cast<std::int64_t>(f["drive_fault_at"].count(0, 1e15));
  if (f.has("load_steps")) {
    const Field steps = f["load_steps"];
    for (std::size_t i = 0; i < steps.size(); ++i) {
      const Field s = steps.at(i);
      s.requireMap({"cycle", "value"});
      p.load_steps.push_back(
          LoadStep{static_cast<std::uint64_t>(s["cycle"].count(0, 1e15)), s["value"].number()});
    }
  }
}

// A limit that must be > 0 and at most `max` (beyond it a machine tool's axis is not meant).
double bounded(const Field& f, double max, const char* unit) {
  const double v = f.positive();
  if (v > max) {
    std::ostringstream msg;
    msg << "must be in (0, " << max << "] " << unit << ", got " << v;
    f.fail(msg.str());
  }
  return v;
}

void readLimits(const Field& f, AxisLimits& l) {
  f.requireMap({"max_velocity", "max_acceleration", "ferror", "min_ferror", "min_position",
                "max_position", "max_limited", "limited_window"});
  if (f.has("max_velocity")) l.max_velocity = bounded(f["max_velocity"], 10.0, "m/s");
  if (f.has("max_acceleration"))
    l.max_acceleration = bounded(f["max_acceleration"], 1000.0, "m/s^2");
  if (f.has("ferror")) l.ferror = bounded(f["ferror"], 1.0, "m");
  if (f.has("min_ferror")) l.min_ferror = bounded(f["min_ferror"], 1.0, "m");
  if (l.min_ferror > l.ferror) f.fail("min_ferror must not exceed ferror");
  if (f.has("min_position")) l.min_position = f["min_position"].number();
  if (f.has("max_position")) l.max_position = f["max_position"].number();
  if (!(l.min_position < l.max_position)) f.fail("the travel needs min_position < max_position");
  if (f.has("limited_window"))
    l.limited_window = static_cast<std::uint32_t>(f["limited_window"].count(1, 100000));
  if (f.has("max_limited"))
    l.max_limited = static_cast<std::uint32_t>(f["max_limited"].count(0, 100000));
  if (l.max_limited > l.limited_window) f.fail("max_limited must not exceed limited_window");
}

}  // namespace

CellSimulationConfig parseSimulationConfig(const std::string& yaml_text,
                                           const std::string& source) {
  const MachineConfig machine = parseMachineConfig(yaml_text, source);
  const Field top(parseYamlText(yaml_text, source), "", source);
  CellSimulationConfig c;
  c.axis_names = machine.machine.axis_names;
  c.sample_time = machine.machine.sample_time;
  SimulatedAxisParams defaults;
  AxisLimits limit_defaults;
  double plant_gain = 1.0;  // the true velocity loops scaled in the simulation only
  if (top.has("simulation")) {
    const Field sim = top["simulation"];
    sim.requireMap({"friction", "encoder_resolution", "noise", "seed", "plant_gain", "axes"});
    if (sim.has("plant_gain")) plant_gain = bounded(sim["plant_gain"], 10.0, "(a factor)");
    if (sim.has("friction")) readFriction(sim["friction"], defaults.friction);
    if (sim.has("encoder_resolution")) {
      defaults.encoder_resolution = sim["encoder_resolution"].number();
      if (defaults.encoder_resolution < 0.0) sim["encoder_resolution"].fail("must be >= 0");
    }
    if (sim.has("noise")) {
      defaults.noise = sim["noise"].number();
      if (defaults.noise < 0.0) sim["noise"].fail("must be >= 0");
    }
    if (sim.has("seed"))
      defaults.seed = static_cast<std::uint32_t>(sim["seed"].count(0, 4294967295.0));
  }
  if (top.has("limits")) {
    const Field limits = top["limits"];
    std::set<std::string> allowed(c.axis_names.begin(), c.axis_names.end());
    allowed.insert("default");
    limits.requireMap(allowed);
    if (limits.has("default")) readLimits(limits["default"], limit_defaults);
  }
  for (std::size_t i = 0; i < c.axis_names.size(); ++i) {
    const std::string& name = c.axis_names[i];
    SimulatedAxisParams p = defaults;
    p.velocity_loop = machine.machine.plants[i];
    p.seed = defaults.seed + static_cast<std::uint32_t>(i);  // independent noise per axis
    double gain = plant_gain;
    if (top.has("simulation") && top["simulation"].has("axes")) {
      const Field axes = top["simulation"]["axes"];
      std::set<std::string> names(c.axis_names.begin(), c.axis_names.end());
      axes.requireMap(names);
      if (axes.has(name)) {
        readAxis(axes[name], p);
        if (axes[name].has("plant_gain"))
          gain = bounded(axes[name]["plant_gain"], 10.0, "(a factor)");
      }
    }
    if (gain != 1.0)
      p.velocity_loop =
          TransferFunction(p.velocity_loop.num() * gain, p.velocity_loop.den(), c.sample_time);
    AxisLimits l = limit_defaults;
    if (top.has("limits") && top["limits"].has(name)) readLimits(top["limits"][name], l);
    c.axes.push_back(p);
    c.limits.push_back(l);
  }
  return c;
}

CellSimulationConfig loadSimulationConfig(const std::string& path) {
  return parseSimulationConfig(readTextFile(path), path);
}

}  // namespace pmfbc_motion
