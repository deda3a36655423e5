// pmfbc_design: designs the paper's controllers (or PMFBC + DDOB + ZPETC for any plants) and
// prints them as YAML. No ROS master needed; `rosrun pmfbc_motion pmfbc_design` runs the same
// binary.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "pmfbc_motion/config/design_report.hpp"
#include "pmfbc_motion/config/machine_config.hpp"
#include "pmfbc_motion/config/simulation_config.hpp"
#include "pmfbc_motion/config/trajectory_config.hpp"
#include "pmfbc_motion/design/balanced_truncation.hpp"
#include "pmfbc_motion/design/design_error.hpp"
#include "pmfbc_motion/design/pid_ff_tuner.hpp"
#include "pmfbc_motion/path/contours.hpp"
#include "pmfbc_motion/path/trajectory.hpp"
#include "pmfbc_motion/plant/axis_trial.hpp"

namespace {

using namespace pmfbc_motion;

constexpr const char* kUsage = R"(usage:
  pmfbc_design --config FILE [--case NAME|all] [--bode FILE.csv [--w-max W]]
  pmfbc_design --config FILE --reduction-report [--w-max W]
  pmfbc_design --config FILE --tune-pid [--max-sensitivity MS]
  pmfbc_design --plants FILE --alpha A[,A1,...] [--reduce ORDER [--match-dc]]
               [--ddob-order N] [--ddob-cutoff W] [--zpetc-band W] [--zpetc-terms M]
               [--radius R] [--bode FILE.csv [--w-max W]]
  pmfbc_design --plants FILE --reduce ORDER [--match-dc] --print-plants

  --config FILE        machine config (e.g. config/dyna1007.yaml): plants, nominal models, cases
  --case NAME          one of the config's cases (the paper's i ii iii iv v vi); default all
  --plants FILE        plants file: sample_time and axes.<name>.{num, den} (velocity loops)
  --alpha A[,A1,...]   PMFBC design freedom alpha(z^-1), ascending powers of z^-1
  --reduce ORDER       reduce every plant by balanced truncation first
  --match-dc           scale each reduced model to keep the full model's DC gain
  --ddob-order N       add a DDOB, Butterworth LPF order N (default 5)
  --ddob-cutoff W      add a DDOB, LPF cutoff W rad/s (default 500)
  --zpetc-band W       add an optimal ZPETC fitted over [0, W] rad/s
  --zpetc-terms M      symmetric terms of the optimal ZPETC (default 2; 0 = plain ZPETC)
  --radius R           unacceptable-zero radius (default: the file's, else 0.8)
  --bode FILE.csv      also write frequency responses (Figs. 2-6, 9, 11)
  --w-max W            highest frequency of --bode / --reduction-report [rad/s] (default 3000 / 1000)
  --reduction-report   compare the config's nominal models with the balanced truncation of its
                       plants, plain and DC-matched
  --print-plants       print the (reduced) plants as a plants file
  --tune-pid           tune the pid_ff baseline (LinuxCNC's pid with FF1, FF2) on the config's
                       true plants: per axis the least tracking error on the fast circle (30 mm
                       at 5 m/min under the config's limits; axes after y: its x part) on the
                       simulated axis (friction, encoder), with a stable loop of peak
                       sensitivity <= MS (default 2); prints the case for the config's cases
Every axis's design comes with its stability margins on the plants (the config's true plants, or
the --plants models): gain and phase margins, their frequencies, and min |1 + L|.
Exit status: 0 ok, 1 bad config or design, 2 bad command line.
)";

struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

double parseNumber(const std::string& option, const std::string& text) {
  try {
    std::size_t used = 0;
    const double v = std::stod(text, &used);
    if (used == text.size() && std::isfinite(v)) return v;
  } catch (const std::exception&) {
  }
  throw UsageError(option + ": expected a finite number, got '" + text + "'");
}

std::vector<double> parseList(const std::string& option, const std::string& text) {
  std::vector<double> v;
  std::stringstream s(text);
  std::string item;
  while (std::getline(s, item, ',')) v.push_back(parseNumber(option, item));
  if (v.empty()) throw UsageError(option + ": expected a comma-separated list of numbers");
  return v;
}

std::size_t parseCount(const std::string& option, const std::string& text) {
  const double v = parseNumber(option, text);
  if (v < 0 || v != std::floor(v)) throw UsageError(option + ": expected a non-negative integer");
  return static_cast<std::size_t>(v);
}

struct Options {
  std::map<std::string, std::string> values;
  bool has(const std::string& k) const { return values.count(k) != 0; }
  const std::string& get(const std::string& k) const { return values.at(k); }
};

Options parseArgs(int argc, char** argv) {
  static const std::vector<std::string> with_value = {
      "--config",     "--case",        "--plants",         "--alpha",       "--reduce",
      "--ddob-order", "--ddob-cutoff", "--zpetc-band",     "--zpetc-terms", "--radius",
      "--bode",       "--w-max",       "--max-sensitivity"};
  static const std::vector<std::string> flags = {"--reduction-report", "--print-plants",
                                                 "--match-dc", "--tune-pid", "--help"};
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (std::find(flags.begin(), flags.end(), a) != flags.end()) {
      o.values[a] = "";
    } else if (std::find(with_value.begin(), with_value.end(), a) != with_value.end()) {
      if (i + 1 >= argc) throw UsageError(a + ": missing value");
      o.values[a] = argv[++i];
    } else {
      throw UsageError("unknown argument '" + a + "'");
    }
  }
  return o;
}

void writePlantsFile(std::ostream& out, const MachineModel& m) {
  out << "sample_time: " << formatNumber(m.sample_time) << "\n";
  out << "axes:\n";
  for (std::size_t i = 0; i < m.axis_names.size(); ++i) {
    const TransferFunction v = m.plants[i].normalized();
    out << "  " << m.axis_names[i] << ": {num: " << formatList(v.num().coefficients())
        << ", den: " << formatList(v.den().coefficients()) << "}\n";
  }
}

void writeBode(const Options& o, const CellDesign& d, const MachineModel& m) {
  if (!o.has("--bode")) return;
  const double w_max = o.has("--w-max") ? parseNumber("--w-max", o.get("--w-max")) : 3000.0;
  if (!(w_max > 1.0) || w_max > M_PI / m.sample_time)
    throw UsageError("--w-max: must be in (1, Nyquist]");
  std::ofstream f(o.get("--bode"));
  if (!f) throw UsageError("--bode: cannot write '" + o.get("--bode") + "'");
  writeBodeCsv(f, d, m, w_max);
}

// The pid_ff case tuned on the config's true plants, as YAML for its cases.
int tunePid(const Options& o, const MachineConfig& cfg) {
  const double ms = o.has("--max-sensitivity")
                        ? parseNumber("--max-sensitivity", o.get("--max-sensitivity"))
                        : 2.0;
  if (!(ms > 1.0)) throw UsageError("--max-sensitivity: must be > 1");
  const TrajectoryConfig traj = loadTrajectoryConfig(o.get("--config"));
  const CellSimulationConfig sim = loadSimulationConfig(o.get("--config"));
  const Trajectory circle({circleFrom(Eigen::Vector3d(0.03, 0.0, 0.0), 0.03, 0.0, true)},
                          std::vector<double>{5.0 / 60.0}, traj.limits, cfg.machine.sample_time);
  std::cout << "# pmfbc_design --config " << o.get("--config") << " --tune-pid --max-sensitivity "
            << formatNumber(ms) << "\n"
            << "pid_ff:\n"
            << "  description: LinuxCNC pid with velocity and acceleration feedforward, tuned for "
               "the fast circle at Ms <= "
            << formatNumber(ms) << "\n"
            << "  feedback: pid_ff\n  model: plant\n  pid:\n";
  for (std::size_t a = 0; a < cfg.machine.axis_names.size(); ++a) {
    std::vector<double> r;
    for (std::int64_t k = 0; k < static_cast<std::int64_t>(circle.cycles()) + 300; ++k)
      r.push_back(circle.at(k)[a == 1 ? 1 : 0]);
    // Scored on the simulated axis: the config's friction and encoder.
    const PidFfScore score = [&](const PidFfGains& gains) {
      const PidFfController c = pidFfController(gains, cfg.machine.sample_time);
      return trialTrackingError(sim.axes[a], FeedbackBlock(c.feedback, c.feedforward), r);
    };
    const PidFfTuning t = tunePidFf(loopPlant(cfg.machine, a), r, ms, score);
    const auto g = [](double v) {
      char buf[32];
      std::snprintf(buf, sizeof buf, "%.6g", v);
      return std::string(buf);
    };
    char note[96];
    std::snprintf(note, sizeof note, "  # Ms %.3f, RMS tracking %.3f um simulated",
                  t.peak_sensitivity, t.rms_error * 1e6);
    std::cout << "    " << cfg.machine.axis_names[a] << ": {p: " << g(t.gains.p)
              << ", i: " << g(t.gains.i) << ", ff1: " << g(t.gains.ff1)
              << ", ff2: " << g(t.gains.ff2) << "}" << note << "\n";
  }
  return 0;
}

int runConfig(const Options& o) {
  const MachineConfig cfg = loadMachineConfig(o.get("--config"));
  if (o.has("--tune-pid")) return tunePid(o, cfg);
  if (o.has("--reduction-report")) {
    const double w_max = o.has("--w-max") ? parseNumber("--w-max", o.get("--w-max")) : 1000.0;
    for (const bool match_dc : {false, true}) {
      std::vector<TransferFunction> reduced;
      for (std::size_t i = 0; i < cfg.machine.plants.size(); ++i) {
        const std::size_t order = cfg.machine.nominal[i].den().trimmed().degree();
        reduced.push_back(balancedTruncation(cfg.machine.plants[i], order, match_dc).model);
      }
      writeReductionReport(
          std::cout, match_dc ? "balanced_truncation_dc_matched" : "balanced_truncation",
          cfg.machine.axis_names, cfg.machine.plants, cfg.machine.nominal, reduced, w_max);
    }
    return 0;
  }
  std::vector<std::string> names = cfg.case_names;
  if (o.has("--case") && o.get("--case") != "all") names = {o.get("--case")};
  if (o.has("--bode") && names.size() != 1) throw UsageError("--bode needs a single --case");
  bool first = true;
  for (const std::string& name : names) {
    const CaseSpec& spec = cfg.caseSpec(name);
    const CellDesign d = designCell(cfg.machine, spec);
    if (!first) std::cout << "---\n";
    first = false;
    writeDesignYaml(std::cout, d, "", &cfg.machine);
    writeBode(o, d, cfg.machine);
  }
  return 0;
}

int runPlants(const Options& o) {
  MachineModel m = loadPlantsFile(o.get("--plants"));
  if (o.has("--radius")) m.unacceptable_zero_radius = parseNumber("--radius", o.get("--radius"));
  if (o.has("--reduce")) {
    const std::size_t order = parseCount("--reduce", o.get("--reduce"));
    for (std::size_t i = 0; i < m.plants.size(); ++i) {
      try {
        m.nominal[i] = balancedTruncation(m.plants[i], order, o.has("--match-dc")).model;
      } catch (const DesignError& e) {
        throw DesignError("axis " + m.axis_names[i] + ": " + e.what());
      }
    }
  }
  if (o.has("--print-plants")) {
    MachineModel reduced = m;
    reduced.plants = m.nominal;
    writePlantsFile(std::cout, reduced);
    return 0;
  }
  if (!o.has("--alpha")) throw UsageError("--plants needs --alpha");
  CaseSpec spec;
  spec.name = "custom";
  spec.feedback = FeedbackKind::kPmfbc;
  spec.model = DesignModel::kNominal;
  spec.alpha = Polynomial(parseList("--alpha", o.get("--alpha")));
  if (o.has("--ddob-order") || o.has("--ddob-cutoff")) {
    DdobOptions d;
    if (o.has("--ddob-order"))
      d.lpf_order = static_cast<int>(parseCount("--ddob-order", o.get("--ddob-order")));
    if (o.has("--ddob-cutoff")) d.lpf_cutoff = parseNumber("--ddob-cutoff", o.get("--ddob-cutoff"));
    spec.ddob = d;
  }
  if (o.has("--zpetc-band") || o.has("--zpetc-terms")) {
    ZpetcOptions z;
    z.terms = o.has("--zpetc-terms") ? parseCount("--zpetc-terms", o.get("--zpetc-terms")) : 2;
    if (o.has("--zpetc-band")) z.band = parseNumber("--zpetc-band", o.get("--zpetc-band"));
    if (z.terms > 0 && !o.has("--zpetc-band"))
      throw UsageError("--zpetc-terms > 0 needs --zpetc-band");
    spec.zpetc = z;
  }
  const CellDesign d = designCell(m, spec);
  writeDesignYaml(std::cout, d, "", &m);
  writeBode(o, d, m);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const Options o = parseArgs(argc, argv);
    if (o.has("--help")) {
      std::cout << kUsage;
      return 0;
    }
    if (o.has("--config") == o.has("--plants"))
      throw UsageError("give exactly one of --config and --plants");
    return o.has("--config") ? runConfig(o) : runPlants(o);
  } catch (const UsageError& e) {
    std::cerr << "pmfbc_design: " << e.what() << "\n" << kUsage;
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "pmfbc_design: error: " << e.what() << "\n";
    return 1;
  }
}
