#include "pmfbc_motion/config/machine_config.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

#include "pmfbc_motion/design/balanced_truncation.hpp"
#include "pmfbc_motion/design/design_error.hpp"

namespace pmfbc_motion {
namespace {

// A YAML node with the dotted key path that led to it, so every error names its key.
class Field {
 public:
  Field(YAML::Node node, std::string path, std::string source)
      : node_(std::move(node)), path_(std::move(path)), source_(std::move(source)) {}

  [[noreturn]] void fail(const std::string& why) const {
    std::ostringstream msg;
    msg << source_;
    if (node_ && node_.Mark().line >= 0) msg << ":" << node_.Mark().line + 1;
    msg << ": " << (path_.empty() ? "(top level)" : path_) << ": " << why;
    throw ConfigError(msg.str());
  }

  bool has(const std::string& key) const { return node_.IsMap() && node_[key]; }

  Field operator[](const std::string& key) const {
    if (!node_.IsMap()) fail("expected a map with key '" + key + "'");
    const YAML::Node child = node_[key];
    if (!child) fail("missing key '" + key + "'");
    return Field(child, path_.empty() ? key : path_ + "." + key, source_);
  }

  Field at(std::size_t i) const {
    return Field(node_[i], path_ + "[" + std::to_string(i) + "]", source_);
  }

  void requireMap(const std::set<std::string>& allowed) const {
    if (!node_.IsMap()) fail("expected a map");
    for (const auto& kv : node_) {
      const std::string key = kv.first.as<std::string>();
      if (allowed.count(key) == 0) {
        std::string list;
        for (const std::string& a : allowed) list += (list.empty() ? "" : ", ") + a;
        fail("unknown key '" + key + "' (expected one of: " + list + ")");
      }
    }
  }

  std::vector<std::string> keys() const {
    if (!node_.IsMap() || node_.size() == 0) fail("expected a non-empty map");
    std::vector<std::string> k;
    for (const auto& kv : node_) k.push_back(kv.first.as<std::string>());
    return k;
  }

  double number() const {
    if (!node_.IsScalar()) fail("expected a number");
    double v = 0.0;
    try {
      v = node_.as<double>();
    } catch (const YAML::Exception&) {
      fail("expected a number, got '" + node_.Scalar() + "'");
    }
    if (!std::isfinite(v)) fail("must be finite, got " + node_.Scalar());
    return v;
  }

  double positive() const {
    const double v = number();
    if (!(v > 0.0)) fail("must be > 0, got " + node_.Scalar());
    return v;
  }

  std::size_t count(std::size_t min, std::size_t max) const {
    const double v = number();
    if (v != std::floor(v) || v < static_cast<double>(min) || v > static_cast<double>(max)) {
      std::ostringstream msg;
      msg << "must be an integer in [" << min << ", " << max << "], got " << node_.Scalar();
      fail(msg.str());
    }
    return static_cast<std::size_t>(v);
  }

  bool flag() const {
    if (!node_.IsScalar()) fail("expected true or false");
    const std::string& v = node_.Scalar();
    if (v == "true") return true;
    if (v == "false") return false;
    fail("expected true or false, got '" + v + "'");
  }

  std::string text() const {
    if (!node_.IsScalar()) fail("expected a string");
    return node_.Scalar();
  }

  // A number or a non-empty list of numbers.
  std::vector<double> numbers() const {
    if (node_.IsScalar()) return {number()};
    if (!node_.IsSequence() || node_.size() == 0) fail("expected a non-empty list of numbers");
    std::vector<double> v;
    for (std::size_t i = 0; i < node_.size(); ++i) v.push_back(at(i).number());
    return v;
  }

  const std::string& path() const { return path_; }

 private:
  YAML::Node node_;
  std::string path_;
  std::string source_;
};

YAML::Node parse(const std::string& text, const std::string& source) {
  try {
    return YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    std::ostringstream msg;
    msg << source << ":" << e.mark.line + 1 << ":" << e.mark.column + 1
        << ": YAML syntax error: " << e.msg;
    throw ConfigError(msg.str());
  }
}

std::string readFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ConfigError(path + ": cannot open file");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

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
  f.requireMap({"feedback", "model", "gains", "reference_axis", "reference_gain", "alpha", "ddob",
                "zpetc", "description"});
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
  } else {
    feedback.fail("unknown feedback '" + kind +
                  "' (expected proportional, matched_dc_gain, pmfbc)");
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
  const auto axisIndex = [&machine](const Field& where, const std::string& axis) {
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
    spec.reference_axis = axisIndex(ref, ref.text());
    spec.reference_gain = f["reference_gain"].positive();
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
  const Field top(parse(yaml_text, source), "", source);
  MachineConfig cfg;
  cfg.source = source;
  MachineModel& m = cfg.machine;
  try {
    m.sample_time = readSampleTime(top);
    if (top.has("unacceptable_zero_radius")) {
      const Field r = top["unacceptable_zero_radius"];
      m.unacceptable_zero_radius = r.positive();
      if (m.unacceptable_zero_radius > 1.0)
        r.fail("must be in (0, 1]: a larger radius would cancel unstable zeros");
    }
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
  return parseMachineConfig(readFile(path), path);
}

MachineModel parsePlantsFile(const std::string& yaml_text, const std::string& source) {
  const Field top(parse(yaml_text, source), "", source);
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
  return parsePlantsFile(readFile(path), path);
}

}  // namespace pmfbc_motion
