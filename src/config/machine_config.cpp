#include "pmfbc_motion/config/machine_config.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

#include "pmfbc_motion/design/balanced_truncation.hpp"
#include "pmfbc_motion/design/design_error.hpp"
#include "yaml_field.hpp"

namespace pmfbc_motion {
namespace {

TransferFunction readModel(const Field& f, double sample_time, bool require_stable) {
  f.requireMap({"num", "den"});
  const Field num = f["num"];
  const Field den = f["den"];
  const Polynomial n(num.numbers());
  const Polynomial d(den.numbers());
  if (d[0] == 0.0) den.at(0).fail("den[0] must be nonzero (the model must be causal)");
  if (n.isZero()) num.fail("the numerator is all zeros");
  TransferFunction tf(n, d, sample_time);
  if (require_stable && !tf.isStable()) {
    std::ostringstream msg;
    msg << "the model is not stable (max pole radius " << tf.maxPoleRadius() << ")";
    f.fail(msg.str());
  }
  return tf;
}

double readSampleTime(const Field& top) {
  const Field ts = top["sample_time"];
  return ts.positive();
}

CaseSpec readCase(const Field& f, const std::string& name, const MachineModel& machine) {
  f.requireMap({"feedback", "model", "gains", "reference_axis", "reference_gain", "alpha", "pid",
                "ddob", "zpetc", "friction_ff", "description"});
  CaseSpec spec;
  spec.name = name;
  const Field feedback = f["feedback"];
  const std::string kind = feedback.text();
  if (kind == "proportional") {
    spec.feedback = FeedbackKind::kProportional;
  } else if (kind == "matched_dc_gain") {
    spec.feedback = FeedbackKind::kMatchedDcGain;
  } else if (kind == "pmfbc") {
    spec.feedback = FeedbackKind::kPmfbc;
  } else if (kind == "pid_ff") {
    spec.feedback = FeedbackKind::kPidFf;
  } else {
    feedback.fail("unknown feedback '" + kind +
                  "' (expected proportional, matched_dc_gain, pmfbc, pid_ff)");
  }
  spec.model = DesignModel::kNominal;
  if (f.has("model")) {
    const Field model = f["model"];
    const std::string m = model.text();
    if (m == "plant") {
      spec.model = DesignModel::kPlant;
    } else if (m != "nominal") {
      model.fail("unknown model '" + m + "' (expected plant or nominal)");
    }
  }
  const auto axis_index = [&machine](const Field& where, const std::string& axis) {
    for (std::size_t i = 0; i < machine.axis_names.size(); ++i)
      if (machine.axis_names[i] == axis) return i;
    where.fail("unknown axis '" + axis + "'");
  };
  if (spec.feedback == FeedbackKind::kProportional) {
    const Field gains = f["gains"];
    std::set<std::string> names(machine.axis_names.begin(), machine.axis_names.end());
    gains.requireMap(names);
    for (const std::string& axis : machine.axis_names) spec.gains.push_back(gains[axis].positive());
  }
  if (spec.feedback == FeedbackKind::kMatchedDcGain) {
    const Field ref = f["reference_axis"];
    spec.reference_axis = axis_index(ref, ref.text());
    spec.reference_gain = f["reference_gain"].positive();
  }
  if (spec.feedback == FeedbackKind::kPidFf) {
    // LinuxCNC's pid gains per axis, in its units (design/pid_ff.hpp); a gain not given is 0.
    const Field pid = f["pid"];
    std::set<std::string> names(machine.axis_names.begin(), machine.axis_names.end());
    pid.requireMap(names);
    for (const std::string& axis : machine.axis_names) {
      const Field a = pid[axis];
      a.requireMap({"p", "i", "d", "ff0", "ff1", "ff2"});
      const auto gain = [&a](const char* name) {
        return a.has(name) ? a[name].nonNegative() : 0.0;
      };
      PidFfGains g;
      g.p = a["p"].positive();
      g.i = gain("i");
      g.d = gain("d");
      g.ff0 = gain("ff0");
      g.ff1 = gain("ff1");
      g.ff2 = gain("ff2");
      spec.pid.push_back(g);
    }
    if (f.has("ddob")) f["ddob"].fail("pid_ff is the conventional baseline: no DDOB with it");
    if (f.has("zpetc")) f["zpetc"].fail("pid_ff is the conventional baseline: no ZPETC with it");
  }
  if (spec.feedback == FeedbackKind::kPmfbc) {
    const Field alpha = f["alpha"];
    spec.alpha = Polynomial(alpha.numbers());
    if (spec.alpha.isZero()) alpha.fail("alpha must not be zero");
  }
  if (f.has("ddob")) {
    const Field ddob = f["ddob"];
    ddob.requireMap({"order", "cutoff"});
    DdobOptions d;
    d.lpf_order = static_cast<int>(ddob["order"].count(1, 12));
    const Field cutoff = ddob["cutoff"];
    d.lpf_cutoff = cutoff.positive();
    const double nyquist = M_PI / machine.sample_time;
    if (d.lpf_cutoff >= nyquist) {
      std::ostringstream msg;
      msg << "the LPF cutoff " << d.lpf_cutoff << " rad/s must be below Nyquist (" << nyquist
          << " rad/s for sample_time " << machine.sample_time << ")";
      cutoff.fail(msg.str());
    }
    spec.ddob = d;
  }
  if (f.has("friction_ff")) {
    // The friction feedforward of every axis [m/s] (design/friction_ff.hpp).
    const Field fr = f["friction_ff"];
    fr.requireMap({"coulomb", "stiction", "stribeck", "viscous", "band"});
    FrictionFeedforward ff;
    const auto value = [&fr](const char* name, double fallback) {
      return fr.has(name) ? fr[name].nonNegative() : fallback;
    };
    ff.coulomb = value("coulomb", 0.0);
    ff.stiction = value("stiction", ff.coulomb);
    if (fr.has("stribeck")) ff.stribeck = fr["stribeck"].positive();
    ff.viscous = value("viscous", 0.0);
    if (fr.has("band")) ff.band = fr["band"].positive();
    if (ff.stiction < ff.coulomb) fr.fail("stiction must be >= coulomb");
    spec.friction = ff;
  }
  if (f.has("zpetc")) {
    const Field zpetc = f["zpetc"];
    zpetc.requireMap({"terms", "band", "grid"});
    ZpetcOptions z;
    if (zpetc.has("terms")) z.terms = zpetc["terms"].count(0, 50);
    if (zpetc.has("grid")) z.grid = zpetc["grid"].count(10, 100000);
    if (z.terms > 0) {
      const Field band = zpetc["band"];
      z.band = band.positive();
      if (z.band >= M_PI / machine.sample_time) band.fail("the fit band must be below Nyquist");
    }
    spec.zpetc = z;
  }
  return spec;
}

}  // namespace

const CaseSpec& MachineConfig::caseSpec(const std::string& name) const {
  const auto it = cases.find(name);
  if (it == cases.end()) {
    std::string list;
    for (const std::string& c : case_names) list += (list.empty() ? "" : ", ") + c;
    throw ConfigError(source + ": cases: no case '" + name + "' (the config has: " + list + ")");
  }
  return it->second;
}

MachineConfig parseMachineConfig(const std::string& yaml_text, const std::string& source) {
  const Field top(parseYamlText(yaml_text, source), "", source);
  requireKnownTopLevel(top);
  MachineConfig cfg;
  cfg.source = source;
  MachineModel& m = cfg.machine;
  try {
    m.sample_time = readSampleTime(top);
    if (top.has("design_limits")) {
      const Field d = top["design_limits"];
      d.requireMap({"min_modulus_margin"});
      if (d.has("min_modulus_margin")) {
        const Field mm = d["min_modulus_margin"];
        cfg.design_limits.min_modulus_margin = mm.positive();
        if (cfg.design_limits.min_modulus_margin > 1.0)
          mm.fail("must be in (0, 1] (|1 + L| >= 1 everywhere is not reachable)");
      }
    }
    if (top.has("unacceptable_zero_radius")) {
      const Field r = top["unacceptable_zero_radius"];
      m.unacceptable_zero_radius = r.positive();
      if (m.unacceptable_zero_radius > 1.0)
        r.fail("must be in (0, 1]: a larger radius would cancel unstable zeros");
    }
    if (top.has("transport_delay")) m.transport_delay = top["transport_delay"].count(0, 10);
    cfg.nominal_method = "given";
    if (top.has("nominal_model")) {
      const Field nm = top["nominal_model"];
      nm.requireMap({"method", "order", "match_dc_gain"});
      const Field method = nm["method"];
      cfg.nominal_method = method.text();
      if (cfg.nominal_method == "balanced_truncation") {
        cfg.nominal_order = nm["order"].count(1, 50);
        if (nm.has("match_dc_gain")) cfg.nominal_match_dc_gain = nm["match_dc_gain"].flag();
      } else if (cfg.nominal_method != "given") {
        method.fail("unknown method '" + cfg.nominal_method +
                    "' (expected given or balanced_truncation)");
      }
    }
    const Field axes = top["axes"];
    for (const std::string& name : axes.keys()) {
      const Field axis = axes[name];
      m.axis_names.push_back(name);
      m.plants.push_back(readModel(axis["plant"], m.sample_time, true));
      if (cfg.nominal_method == "given") {
        m.nominal.push_back(readModel(axis["nominal"], m.sample_time, true));
      } else {
        try {
          m.nominal.push_back(
              balancedTruncation(m.plants.back(), cfg.nominal_order, cfg.nominal_match_dc_gain)
                  .model);
        } catch (const DesignError& e) {
          axis["plant"].fail(std::string("balanced truncation failed: ") + e.what());
        }
      }
    }
    const Field cases = top["cases"];
    for (const std::string& name : cases.keys()) {
      cfg.case_names.push_back(name);
      cfg.cases[name] = readCase(cases[name], name, m);
    }
  } catch (const DesignError& e) {
    throw ConfigError(source + ": " + e.what());
  }
  return cfg;
}

MachineConfig loadMachineConfig(const std::string& path) {
  return parseMachineConfig(readTextFile(path), path);
}

MachineModel parsePlantsFile(const std::string& yaml_text, const std::string& source) {
  const Field top(parseYamlText(yaml_text, source), "", source);
  top.requireMap({"sample_time", "axes", "unacceptable_zero_radius"});
  MachineModel m;
  try {
    m.sample_time = readSampleTime(top);
    if (top.has("unacceptable_zero_radius")) {
      const Field r = top["unacceptable_zero_radius"];
      m.unacceptable_zero_radius = r.positive();
      if (m.unacceptable_zero_radius > 1.0) r.fail("must be in (0, 1]");
    }
    const Field axes = top["axes"];
    for (const std::string& name : axes.keys()) {
      m.axis_names.push_back(name);
      m.plants.push_back(readModel(axes[name], m.sample_time, true));
    }
  } catch (const DesignError& e) {
    throw ConfigError(source + ": " + e.what());
  }
  m.nominal = m.plants;
  return m;
}

MachineModel loadPlantsFile(const std::string& path) {
  return parsePlantsFile(readTextFile(path), path);
}

}  // namespace pmfbc_motion
