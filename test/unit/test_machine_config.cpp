#include <gtest/gtest.h>

#include <limits>

#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include "pmfbc_motion/config/simulation_config.hpp"
#include "pmfbc_motion/config/trajectory_config.hpp"
#include "test_support.hpp"

namespace pmfbc_motion {
namespace {

std::string shippedConfig() {
  std::ifstream in(test::sourcePath("config/dyna1007.yaml"));
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// Replaces the first match of `pattern` in the shipped config and expects `parse` (the machine
// config's by default) to fail with a message containing every one of `expected`.
template <typename Parse = MachineConfig (*)(const std::string&, const std::string&)>
void expectRejected(const std::string& pattern, const std::string& replacement,
                    const std::vector<std::string>& expected, Parse parse = &parseMachineConfig) {
  const std::string text = shippedConfig();
  const std::string broken = std::regex_replace(text, std::regex(pattern), replacement,
                                                std::regex_constants::format_first_only);
  ASSERT_NE(broken, text) << "pattern " << pattern << " not found in the shipped config";
  try {
    parse(broken, "broken.yaml");
    FAIL() << "accepted a config with " << replacement;
  } catch (const ConfigError& e) {
    for (const std::string& part : expected)
      EXPECT_NE(std::string(e.what()).find(part), std::string::npos)
          << "message '" << e.what() << "' lacks '" << part << "'";
  }
}

TEST(MachineConfig, LoadsThePaperMachine) {
  const MachineConfig& cfg = test::paperConfig();
  EXPECT_DOUBLE_EQ(cfg.machine.sample_time, 1e-3);
  EXPECT_EQ(cfg.machine.axis_names, (std::vector<std::string>{"x", "y"}));
  EXPECT_EQ(cfg.case_names, (std::vector<std::string>{"i", "ii", "iii", "iv", "v", "vi", "vii",
                                                      "pid_ff", "pid_ff_friction"}));
  EXPECT_DOUBLE_EQ(cfg.machine.plants[0].num()[1], -0.0056);
  EXPECT_DOUBLE_EQ(cfg.machine.nominal[1].den()[3], 0.03239339);
  EXPECT_TRUE(cfg.caseSpec("vi").ddob.has_value());
  EXPECT_TRUE(cfg.caseSpec("vi").zpetc.has_value());
  EXPECT_FALSE(cfg.caseSpec("iv").ddob.has_value());
}

// Every shipped config and plants file loads, and every case in it designs.
TEST(MachineConfig, EveryShippedFileLoadsAndDesigns) {
  std::size_t configs = 0;
  for (const auto& entry : std::filesystem::directory_iterator(test::sourcePath("config"))) {
    if (entry.path().extension() != ".yaml") continue;
    const std::string text = [&] {
      std::ifstream in(entry.path());
      std::ostringstream s;
      s << in.rdbuf();
      return s.str();
    }();
    if (text.find("cases:") == std::string::npos && text.find("base:") == std::string::npos)
      continue;  // owned by another component
    SCOPED_TRACE(entry.path().string());
    const MachineConfig cfg = loadMachineConfig(entry.path().string());
    for (const std::string& name : cfg.case_names)
      EXPECT_NO_THROW(designCell(cfg.machine, cfg.caseSpec(name))) << "case " << name;
    EXPECT_NO_THROW(loadSimulationConfig(entry.path().string()));
    EXPECT_NO_THROW(loadTrajectoryConfig(entry.path().string()));
    ++configs;
  }
  EXPECT_GE(configs, 1u);
  std::size_t plants = 0;
  for (const auto& entry : std::filesystem::directory_iterator(test::sourcePath("config/plants"))) {
    SCOPED_TRACE(entry.path().string());
    const MachineModel m = loadPlantsFile(entry.path().string());
    EXPECT_GE(m.axis_names.size(), 2u);
    ++plants;
  }
  EXPECT_GE(plants, 3u);
}

// The HAL variant: dyna1007.yaml (its base) with one sample of transport delay, designed on z^-1·V:
// the matched loop K·z^-1·V_n / (1 - z^-1) closes to the designed T on every axis.
TEST(MachineConfig, HalVariantDesignsOnTheDelayedLoops) {
  const MachineConfig hal = loadMachineConfig(test::sourcePath("config/dyna1007_hal.yaml"));
  const MachineConfig& base = test::paperConfig();
  EXPECT_EQ(hal.machine.transport_delay, 1u);
  EXPECT_EQ(base.machine.transport_delay, 0u);
  EXPECT_EQ(hal.case_names, base.case_names);
  EXPECT_EQ(hal.machine.plants[0].num().coefficients(), base.machine.plants[0].num().coefficients())
      << "the velocity loops themselves are the base's";
  const CellDesign d = designCell(hal.machine, hal.caseSpec("iv"));
  for (double w : {1.0, 30.0, 300.0, 1000.0})
    for (std::size_t i = 0; i < 2; ++i) {
      const Complex z1 = std::polar(1.0, -w * 1e-3);
      const Complex l = d.axes[i].feedback.at(w) * z1 * hal.machine.nominal[i].at(w) / (1.0 - z1);
      EXPECT_LT(std::abs(l / (1.0 + l) - d.axes[i].closed_loop.at(w)), 1e-9) << "axis " << i;
      EXPECT_LT(std::abs(loopPlant(hal.machine, i).at(w) - z1 * hal.machine.plants[i].at(w)),
                1e-12);
    }
  EXPECT_EQ(designCell(hal.machine, hal.caseSpec("vi")).axes[0].zpetc->preview,
            test::paperCase("vi").axes[0].zpetc->preview + 1)
      << "the ZPETC previews one sample more";
}

// The pid_ff baseline's gains by name (LinuxCNC's), each >= 0 and p > 0; no DDOB or ZPETC with it.
TEST(MachineConfig, APidFfCaseRefusesBadGainsByName) {
  const std::string x = "x: \\{p: [0-9.]+, i: [0-9.]+";
  expectRejected(x, "x: {p: 150, i: -3", {"broken.yaml:82", "pid.x.i", "must be >= 0, got -3"});
  expectRejected(x, "x: {p: 0, i: 2000", {"pid.x.p", "must be > 0"});
  expectRejected(x, "x: {p: 150, kp: 3", {"pid.x", "kp"});
  expectRejected(
      "pid:\n      x:", "ddob: {order: 5, cutoff: 500.0}\n    pid:\n      x:", {"ddob", "no DDOB"});
  expectRejected("feedback: pid_ff", "feedback: pid", {"unknown feedback 'pid'", "pid_ff"});
}

// A case's friction feedforward by name: each >= 0, stiction >= coulomb, stribeck and band > 0.
TEST(MachineConfig, AFrictionFeedforwardRefusesBadValuesByName) {
  const std::string ff = "friction_ff: \\{coulomb: 0.8e-3";
  expectRejected(ff, "friction_ff: {coulomb: -0.8e-3", {"cases.vii.friction_ff.coulomb", ">= 0"});
  expectRejected(ff, "friction_ff: {coulomb: 2e-3", {"friction_ff", "stiction must be >= coulomb"});
  expectRejected(ff, "friction_ff: {colomb: 0.8e-3", {"friction_ff", "colomb"});
  expectRejected("band: 1.0e-5", "band: 0", {"friction_ff.band", "must be > 0"});
}

TEST(MachineConfig, BaseErrorsNameTheFile) {
  const auto refused = [](const std::string& text, const std::string& part) {
    try {
      parseMachineConfig(text, test::sourcePath("config/derived.yaml"));
      ADD_FAILURE() << "accepted " << text;
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
    }
  };
  refused("base: missing.yaml\n",
          "base: '" + test::sourcePath("config/missing.yaml") + "' is not a file");
  refused("base: [1, 2]\n", "base: expected a file name");
  refused("base: /dev/zero\n", "is not a .yaml file");
  refused("base: ../config\n", "is not a .yaml file");
  // Found by the config fuzzer: a name too long made std::filesystem throw its own error.
  refused("base: " + std::string(5000, 'a') + ".yaml\n", "is not a file");
  // A derived key replaces the base's: a bad sample time in the derived file is its own error.
  refused("base: dyna1007.yaml\nsample_time: -1\n", "sample_time");
}

// The three-axis variant: every PMFBC case matches X, Y and Z, with the paper's loop gain.
TEST(MachineConfig, ThreeAxisVariantMatchesAllThreeAxes) {
  const MachineConfig cfg = loadMachineConfig(test::sourcePath("config/dyna1007_3axis.yaml"));
  ASSERT_EQ(cfg.machine.axis_names.size(), 3u);
  const CellDesign three = designCell(cfg.machine, cfg.caseSpec("vi"));
  const CellDesign two = test::paperCase("vi");
  for (double w : {1.0, 30.0, 300.0, 1000.0}) {
    for (std::size_t i = 0; i < 3; ++i) {
      const Complex l = three.axes[i].feedback.at(w) * cfg.machine.nominal[i].at(w) /
                        (1.0 - std::polar(1.0, -w * 1e-3));
      EXPECT_LT(std::abs(l / (1.0 + l) - three.axes[0].closed_loop.at(w)), 1e-9) << "axis " << i;
    }
  }
  EXPECT_NEAR(three.axes[0].closed_loop.dcGain(), 1.0, 1e-12);
  // Same low-frequency loop gain as the paper's two axes (alpha chosen for it): same servo lag.
  EXPECT_NEAR(std::abs(three.axes[0].closed_loop.at(5.0)),
              std::abs(two.axes[0].closed_loop.at(5.0)), 1e-3);
  EXPECT_LE(three.axes[2].zpetc->preview, 8u) << "fits the default max_preview";
}

TEST(MachineConfig, BalancedTruncationNominalModels) {
  const std::string text = std::regex_replace(
      shippedConfig(), std::regex("nominal_model: \\{method: given\\}"),
      "nominal_model: {method: balanced_truncation, order: 3, match_dc_gain: true}");
  const MachineConfig cfg = parseMachineConfig(text, "bt.yaml");
  EXPECT_EQ(cfg.nominal_method, "balanced_truncation");
  EXPECT_EQ(cfg.machine.nominal[0].den().degree(), 3u);
  EXPECT_TRUE(cfg.nominal_match_dc_gain);
  EXPECT_NEAR(cfg.machine.nominal[0].normalized().den()[1], -0.88944678, 5e-4);
  EXPECT_NEAR(cfg.machine.nominal[1].dcGain(), cfg.machine.plants[1].dcGain(), 1e-12);
}

TEST(MachineConfig, RejectsBadValuesNamingTheKey) {
  expectRejected("sample_time: 0.001", "sample_time: 0", {"sample_time", "must be > 0"});
  expectRejected("sample_time: 0.001", "sample_time: -1e-3", {"sample_time", "-1e-3"});
  expectRejected("sample_time: 0.001", "sample_time: fast", {"sample_time", "fast"});
  expectRejected("unacceptable_zero_radius: 0.8", "unacceptable_zero_radius: 0",
                 {"unacceptable_zero_radius", "> 0"});
  expectRejected("unacceptable_zero_radius: 0.8", "unacceptable_zero_radius: 1.5",
                 {"unacceptable_zero_radius", "(0, 1]"});
  expectRejected("num: \\[0.0, -0.0056", "num: [.nan, -0.0056", {"axes.x.plant.num[0]", "finite"});
  expectRejected("num: \\[0.0, -0.0056, 0.0421, 0.1213, 0.0922\\]", "num: []",
                 {"axes.x.plant.num", "non-empty list"});
  expectRejected("den: \\[1.0, -0.1087", "den: [0.0, -0.1087", {"axes.x.plant.den[0]", "nonzero"});
  expectRejected("den: \\[1.0, -0.88944678, 0.23980063, -0.19529895\\]", "den: [1.0, -2.5, 1.2]",
                 {"axes.x.nominal", "not stable"});
  expectRejected("  y:\n    plant:", "  y:\n    plantt:", {"axes.y", "missing key 'plant'"});
  expectRejected("axes:\n[\\s\\S]*?\n\n", "axes: {}\n\n", {"axes", "non-empty map"});
  expectRejected("cutoff: 500.0", "cutoff: 3200.0", {"cases.v.ddob.cutoff", "Nyquist"});
  expectRejected("cutoff: 500.0", "cutof: 500.0", {"cases.v.ddob", "unknown key 'cutof'"});
  expectRejected("feedback: pmfbc", "feedback: pid",
                 {"cases.iii.feedback", "unknown feedback 'pid'"});
  expectRejected("gains: \\{x: 0.07, y: 0.1\\}", "gains: {x: 0.07}",
                 {"cases.i.gains", "missing key 'y'"});
  expectRejected("gains: \\{x: 0.07, y: 0.1\\}", "gains: {x: 0.07, y: 0.1, w: 1}",
                 {"cases.i.gains", "unknown key 'w'"});
  expectRejected("reference_axis: x", "reference_axis: q",
                 {"cases.ii.reference_axis", "unknown axis 'q'"});
  expectRejected("alpha: \\[2.2e-5\\]", "alpha: [0.0]", {"cases.iii.alpha", "zero"});
  expectRejected("order: 5", "order: 2.5", {"cases.v.ddob.order", "integer"});
  expectRejected("method: given", "method: guess", {"nominal_model.method", "guess"});
  expectRejected("\\{method: given\\}", "{method: balanced_truncation, order: 3, match_dc_gain: 1}",
                 {"nominal_model.match_dc_gain", "true or false"});
  expectRejected("cases:", "cases: [", {"broken.yaml:", "YAML syntax error"});
  // A key that is a list must give a config error, not escape as a yaml-cpp exception
  // (fuzz_config).
  expectRejected("cases:\n", "cases:\n  [q]: 1\n", {"cases", "a key must be a name"});
  expectRejected("design_limits: \\{min_modulus_margin: 0.3\\}",
                 "design_limits: {min_modulus_margin: 2}",
                 {"design_limits.min_modulus_margin", "(0, 1]"});
  expectRejected("design_limits: \\{min_modulus_margin: 0.3\\}",
                 "design_limits: {min_modulus: 0.3}", {"design_limits", "unknown key"});
}

// What must not be taken silently: a key given twice (yaml-cpp keeps the first), an unknown
// top-level key, a polynomial of any length (10^6 coefficients ended in std::bad_alloc).
TEST(MachineConfig, RefusesDuplicateAndUnknownKeysAndOverlongModelsWithFileLineAndKey) {
  expectRejected("sample_time: 0.001", "sample_time: 0.001\nsample_time: 0.002",
                 {"broken.yaml:6: sample_time: duplicate key"});
  expectRejected("gains: \\{x: 0.07, y: 0.1\\}", "gains: {x: 0.07, y: 0.1, x: 0.2}",
                 {"cases.i.gains.x: duplicate key"});
  expectRejected("axes:\n", "axes_old: 1\naxes:\n",
                 {"broken.yaml:", "(top level): unknown key 'axes_old'"});
  std::string long_num = "num: [0.0";
  for (int i = 0; i < 64; ++i) long_num += ", 0.1";
  expectRejected("num: \\[0.0, -0.0056, 0.0421, 0.1213, 0.0922\\]", long_num + "]",
                 {"axes.x.plant.num", "at most 64 numbers, got 65"});
  // Every component reads the top level the same way: the simulation's and trajectory's too.
  expectRejected("axes:\n", "axes_old: 1\naxes:\n", {"unknown key 'axes_old'"},
                 &parseSimulationConfig);
  expectRejected("axes:\n", "axes_old: 1\naxes:\n", {"unknown key 'axes_old'"},
                 &parseTrajectoryConfig);
}

TEST(MachineConfig, ReadsTheDesignLimitsAndTheTravel) {
  EXPECT_DOUBLE_EQ(test::paperConfig().design_limits.min_modulus_margin, 0.3);
  const CellSimulationConfig sim = loadSimulationConfig(test::sourcePath("config/dyna1007.yaml"));
  EXPECT_DOUBLE_EQ(sim.limits[0].min_position, -0.5);
  EXPECT_DOUBLE_EQ(sim.limits[1].max_position, 0.5);
  EXPECT_EQ(sim.limits[0].max_limited, 100u);
  EXPECT_EQ(sim.limits[0].limited_window, 1000u);
  const TrajectoryConfig t = loadTrajectoryConfig(test::sourcePath("config/dyna1007.yaml"));
  EXPECT_EQ(t.min_position, (std::vector<double>{-0.5, -0.5}));
  EXPECT_EQ(t.max_position, (std::vector<double>{0.5, 0.5}));
  Eigen::Vector3d lo, hi;
  travelBox(t, &lo, &hi);
  EXPECT_EQ(lo.head<2>(), Eigen::Vector2d(-0.5, -0.5));
  EXPECT_EQ(hi.head<2>(), Eigen::Vector2d(0.5, 0.5));
  EXPECT_EQ(lo.z(), -std::numeric_limits<double>::infinity()) << "no Z axis: unbounded";
  EXPECT_EQ(hi.z(), std::numeric_limits<double>::infinity());
}

// simulation.plant_gain scales the simulated axes' true loops (and only them: the designs keep the
// config's plants); per axis over the default; out of (0, 10] refused by name.
TEST(MachineConfig, APlantGainChangesOnlyTheSimulatedMachine) {
  std::string text = shippedConfig();
  const std::string one = "plant_gain: 1.0";
  ASSERT_NE(text.find(one), std::string::npos);
  text.replace(text.find(one), one.size(), "plant_gain: 0.8");
  const std::string axes = "  axes: {}";
  text.replace(text.find(axes), axes.size(), "  axes: {y: {plant_gain: 1.2}}");
  const CellSimulationConfig sim = parseSimulationConfig(text, "gain.yaml");
  const MachineConfig& nominal = test::paperConfig();
  for (std::size_t i = 0; i < 2; ++i) {
    const double g = i == 0 ? 0.8 : 1.2;
    for (std::size_t k = 0; k < nominal.machine.plants[i].num().coefficients().size(); ++k)
      EXPECT_DOUBLE_EQ(sim.axes[i].velocity_loop.num()[k], g * nominal.machine.plants[i].num()[k]);
    EXPECT_EQ(sim.axes[i].velocity_loop.den().coefficients(),
              nominal.machine.plants[i].den().coefficients());
  }
  EXPECT_EQ(parseMachineConfig(text, "gain.yaml").machine.plants[0].num().coefficients(),
            nominal.machine.plants[0].num().coefficients())
      << "the designs' plants as they are";
  expectRejected("plant_gain: 1.0", "plant_gain: 0", {"simulation.plant_gain", "must be > 0"},
                 &parseSimulationConfig);
  expectRejected("  axes: \\{\\}", "  axes: {x: {plant_gain: 11}}",
                 {"simulation.axes.x.plant_gain", "(0, 10]"}, &parseSimulationConfig);
}

TEST(TrajectoryConfig, LoadsTheLimitsAndRejectsBadValuesNamingTheKey) {
  const TrajectoryConfig t = loadTrajectoryConfig(test::sourcePath("config/dyna1007.yaml"));
  EXPECT_EQ(t.limits.acceleration, 1.0);
  EXPECT_EQ(t.limits.jerk, 20.0);
  EXPECT_EQ(t.limits.axis_velocity[1], 0.12);
  EXPECT_EQ(t.max_override, 1.5);
  const TrajectoryConfig z = loadTrajectoryConfig(test::sourcePath("config/dyna1007_3axis.yaml"));
  EXPECT_EQ(z.limits.axis_velocity[2], 0.08) << "z's own limit over the default";
  EXPECT_EQ(z.limits.axis_acceleration[0], 2.0);
  EXPECT_EQ(z.limits.axis_jerk[0], 200.0);
  EXPECT_EQ(z.limits.axis_jerk[2], 100.0);
  EXPECT_EQ(t.limits.axis_jerk[0], std::numeric_limits<double>::infinity()) << "none given";
  EXPECT_EQ(t.path_mode.path, PathMode::kExactStop);
  EXPECT_EQ(t.path_mode.tolerance, 0.0);
  EXPECT_EQ(z.path_mode.tolerance, 1e-5) << "G64's P where a program gives none";
  EXPECT_EQ(z.path_mode.naivecam_tolerance, 1e-5);
  const auto rejected = [](const std::string& from, const std::string& to,
                           const std::vector<std::string>& parts) {
    expectRejected(from, to, parts, &parseTrajectoryConfig);
  };
  rejected("jerk: 20.0", "jerk: 0", {"broken.yaml:", "trajectory.jerk", "> 0"});
  rejected("rapid_feed: 0.1", "rapid_feed: .inf", {"trajectory.rapid_feed", "finite"});
  rejected("max_override: 1.5", "max_override: 20", {"trajectory.max_override", "[1, 10]"});
  rejected("max_override: 1.5", "max_overide: 1.5", {"trajectory", "unknown key 'max_overide'"});
  rejected("default: \\{max_velocity: 0.12", "q: {max_velocity: 0.12",
           {"trajectory.axes", "unknown key 'q'"});
  rejected("max_acceleration: 2.0", "max_acceleration: -2", {"max_acceleration", "> 0"});
  rejected("max_acceleration: 2.0}", "max_acceleration: 2.0, max_jerk: 0}", {"max_jerk", "> 0"});
  rejected("path_mode: exact_stop", "path_mode: G64",
           {"trajectory.path_mode", "exact_stop (G61.1), exact_path (G61) or continuous (G64)"});
  rejected("path_tolerance: 0.0", "path_tolerance: -1e-5",
           {"trajectory.path_tolerance", "[0, 0.01]"});
  rejected("path_tolerance: 0.0", "path_tolerance: .nan", {"trajectory.path_tolerance", "finite"});
}

TEST(MachineConfig, UnknownCaseNamesTheCasesThatExist) {
  try {
    test::paperConfig().caseSpec("viii");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("no case 'viii'"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("i, ii, iii, iv, v, vi"), std::string::npos);
  }
}

TEST(MachineConfig, PlantsFileErrors) {
  EXPECT_THROW(
      parsePlantsFile("sample_time: 0.001\naxes: {a: {num: [0, 1], den: [1, -1.5]}}", "p.yaml"),
      ConfigError);
  EXPECT_THROW(parsePlantsFile("sample_time: 0.001\naxes: {a: {num: [0, 1]}}", "p.yaml"),
               ConfigError);
  EXPECT_THROW(parsePlantsFile("sample_time: 0.001\nplants: {}", "p.yaml"), ConfigError);
  EXPECT_THROW(loadPlantsFile("/nonexistent/plants.yaml"), ConfigError);
  const MachineModel m =
      parsePlantsFile("sample_time: 0.002\naxes: {a: {num: [0, 0.5], den: [1, -0.5]}}", "p.yaml");
  EXPECT_DOUBLE_EQ(m.sample_time, 0.002);
  EXPECT_EQ(m.axis_names, (std::vector<std::string>{"a"}));
}

}  // namespace
}  // namespace pmfbc_motion
