// The pmfbc_design command line: output parses and equals the library's design, errors exit
// non-zero naming the key, the Bode CSV has the figures' columns.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cstdio>
#include <fstream>

#include "pmfbc_motion/design/stability_margins.hpp"
#include "test_support.hpp"

namespace pmfbc_motion {
namespace {

using test::ToolRun;

ToolRun runTool(const std::string& args) {
  return test::runCommand(std::string(PMFBC_DESIGN_TOOL) + " " + args);
}

std::vector<double> list(const YAML::Node& n) {
  return n.as<std::vector<double>>();
}

TEST(DesignTool, PrintsTheCaseAsYamlEqualToTheLibrary) {
  const ToolRun r = runTool("--config " + test::sourcePath("config/dyna1007.yaml") + " --case vi");
  ASSERT_EQ(r.status, 0) << r.output;
  const YAML::Node y = YAML::Load(r.output);
  EXPECT_EQ(y["case"].as<std::string>(), "vi");
  EXPECT_DOUBLE_EQ(y["sample_time"].as<double>(), 0.001);
  const CellDesign d = test::paperCase("vi");
  for (const AxisDesign& a : d.axes) {
    SCOPED_TRACE(a.name);
    const YAML::Node ax = y["axes"][a.name];
    EXPECT_EQ(list(ax["feedback"]["num"]), a.feedback.num().coefficients());
    EXPECT_EQ(list(ax["feedback"]["den"]), a.feedback.den().coefficients());
    EXPECT_EQ(list(ax["ddob"]["q_num"]), a.ddob->q.num().coefficients());
    EXPECT_EQ(list(ax["ddob"]["q_den"]), a.ddob->q.den().coefficients());
    EXPECT_EQ(ax["zpetc"]["preview"].as<std::size_t>(), a.zpetc->preview);
    EXPECT_EQ(list(ax["zpetc"]["fir"]), a.zpetc->fir.coefficients());
    EXPECT_EQ(list(ax["zpetc"]["causal_num"]), a.zpetc->causal.num().coefficients());
    EXPECT_EQ(list(ax["zpetc"]["causal_den"]), a.zpetc->causal.den().coefficients());
    // The margins on the config's true plants, as the library computes them.
    const std::size_t i = static_cast<std::size_t>(&a - d.axes.data());
    const StabilityMargins m = axisMargins(a, test::paperConfig().machine.plants[i]);
    EXPECT_EQ(ax["margins"]["gain_db"].as<double>(), m.gain_margin_db);
    EXPECT_EQ(ax["margins"]["phase_deg"].as<double>(), m.phase_margin_deg);
    EXPECT_EQ(ax["margins"]["modulus"].as<double>(), m.modulus_margin);
    EXPECT_GT(m.gain_margin_db, 3.0) << a.name;
  }
  EXPECT_EQ(list(y["closed_loop"]["den"]), d.axes[0].closed_loop.den().coefficients());
}

TEST(DesignTool, AllCasesAreSeparateDocuments) {
  const ToolRun r = runTool("--config " + test::sourcePath("config/dyna1007.yaml"));
  ASSERT_EQ(r.status, 0) << r.output;
  const std::vector<YAML::Node> docs = YAML::LoadAll(r.output);
  ASSERT_EQ(docs.size(), 9u);
  EXPECT_EQ(docs[0]["case"].as<std::string>(), "i");
  EXPECT_FALSE(docs[3]["axes"]["x"]["ddob"]);
  EXPECT_TRUE(docs[4]["axes"]["x"]["ddob"]);
  EXPECT_EQ(docs[7]["case"].as<std::string>(), "pid_ff");
  EXPECT_TRUE(docs[7]["axes"]["x"]["feedforward"]) << "the baseline's FF1 and FF2";
  EXPECT_TRUE(docs[6]["axes"]["x"]["friction_ff"]) << "vii's friction feedforward";
}

// --tune-pid prints the pid_ff case the config ships (the same gains, to their printed digits).
TEST(DesignTool, TunePidPrintsTheShippedBaseline) {
  const ToolRun r = runTool("--config " + test::sourcePath("config/dyna1007.yaml") +
                            " --tune-pid --max-sensitivity 2");
  ASSERT_EQ(r.status, 0) << r.output;
  const YAML::Node y = YAML::Load(r.output);
  const CaseSpec& shipped = test::paperConfig().caseSpec("pid_ff");
  const char* axes[] = {"x", "y"};
  for (std::size_t a = 0; a < 2; ++a) {
    const YAML::Node g = y["pid_ff"]["pid"][axes[a]];
    EXPECT_EQ(g["p"].as<double>(), shipped.pid[a].p) << axes[a];
    EXPECT_EQ(g["i"].as<double>(), shipped.pid[a].i) << axes[a];
    EXPECT_EQ(g["ff1"].as<double>(), shipped.pid[a].ff1) << axes[a];
    EXPECT_EQ(g["ff2"].as<double>(), shipped.pid[a].ff2) << axes[a];
  }
  EXPECT_NE(r.output.find("Ms 2.000"), std::string::npos) << r.output;
  const ToolRun bad = runTool("--config " + test::sourcePath("config/dyna1007.yaml") +
                              " --tune-pid --max-sensitivity 1.001");
  EXPECT_EQ(bad.status, 1) << bad.output;
  EXPECT_NE(bad.output.find("Ms <= 1.001"), std::string::npos) << bad.output;
}

TEST(DesignTool, DesignsAnyPlantsFile) {
  const ToolRun r =
      runTool("--plants " + test::sourcePath("config/plants/dyna1007_true.yaml") +
              " --reduce 3 --alpha 2.2e-5 --ddob-order 5 --ddob-cutoff 500 --zpetc-band 500 "
              "--zpetc-terms 1");
  ASSERT_EQ(r.status, 0) << r.output;
  const YAML::Node y = YAML::Load(r.output);
  EXPECT_EQ(y["case"].as<std::string>(), "custom");
  EXPECT_TRUE(y["matched"].as<bool>());
  EXPECT_EQ(list(y["axes"]["x"]["feedback"]["num"]).size(), 6u);
  EXPECT_EQ(list(y["axes"]["x"]["ddob"]["q_den"]).size(), 8u);
  EXPECT_EQ(y["axes"]["y"]["zpetc"]["preview"].as<int>(), 6);
}

TEST(DesignTool, WritesBodeData) {
  const std::string csv = ::testing::TempDir() + "/bode_vi.csv";
  const ToolRun r = runTool("--config " + test::sourcePath("config/dyna1007.yaml") +
                            " --case vi --bode " + csv + " --w-max 3000");
  ASSERT_EQ(r.status, 0) << r.output;
  std::ifstream in(csv);
  std::string header;
  std::getline(in, header);
  for (const char* col : {"w_rad_s", "x_T_mag_db", "x_T_true_plant_phase_deg", "x_plant_mag_db",
                          "x_nominal_mag_db", "x_QN_mag_db", "x_FT_mag_db", "y_FT_phase_deg"})
    EXPECT_NE(header.find(col), std::string::npos) << col;
  std::size_t rows = 0;
  for (std::string line; std::getline(in, line);) ++rows;
  EXPECT_EQ(rows, 400u);
}

TEST(DesignTool, ReductionReport) {
  const ToolRun r =
      runTool("--config " + test::sourcePath("config/dyna1007.yaml") + " --reduction-report");
  ASSERT_EQ(r.status, 0) << r.output;
  const YAML::Node y = YAML::Load(r.output);
  EXPECT_LT(y["balanced_truncation"]["x"]["max_den_difference"].as<double>(), 5e-4);
  EXPECT_LT(y["balanced_truncation_dc_matched"]["y"]["max_response_difference_computed_vs_printed"]
                .as<double>(),
            0.015);
}

TEST(DesignTool, BadInputExitsNonZeroWithTheReason) {
  const std::string bad = ::testing::TempDir() + "/bad_config.yaml";
  {
    std::ifstream in(test::sourcePath("config/dyna1007.yaml"));
    std::ostringstream s;
    s << in.rdbuf();
    std::string text = s.str();
    text.replace(text.find("sample_time: 0.001"), 18, "sample_time: -5");
    std::ofstream(bad) << text;
  }
  ToolRun r = runTool("--config " + bad + " --case iv");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.output.find("sample_time"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("-5"), std::string::npos) << r.output;

  r = runTool("--config " + test::sourcePath("config/dyna1007.yaml") + " --case viii");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.output.find("no case 'viii'"), std::string::npos) << r.output;

  r = runTool("--config /nonexistent.yaml");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.output.find("cannot open"), std::string::npos) << r.output;

  r = runTool("--plants " + test::sourcePath("config/plants/dyna1007_true.yaml") + " --alpha abc");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("--alpha"), std::string::npos) << r.output;

  r = runTool("--plants " + test::sourcePath("config/plants/dyna1007_true.yaml") + " --alpha 50");
  EXPECT_EQ(r.status, 1) << "alpha 50 makes the matched loop unstable";
  EXPECT_NE(r.output.find("not stable"), std::string::npos) << r.output;

  r = runTool("--frobnicate");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.output.find("unknown argument"), std::string::npos);
}

}  // namespace
}  // namespace pmfbc_motion
