// rostest: /cell/identify on the simulated cell in lockstep (friction on, 1 um encoder). Both axes
// identified through the drive bridge within 10 % of their true plants (eq. 5-6) up to 1000 rad/s,
// the plants file written loads as a design tool plants file (and the service drew the measured and
// identified responses from the data beside it, scripts/identify_plot.py), the excitation never
// leaves its travel limit, and afterwards the cell runs the 5 m/min circle normally. Bad requests
// (unknown axis, zero amplitude, a travel limit too tight for the excitation) are refused with the
// reason and move nothing. Second test (auto-commissioning): identified with design_case vi, the
// predicted margins come back close to the true-models design's; applied through
// /cell/designer/apply_models, the cell designed from the identified models runs the 5 m/min circle
// with RMS contour and tracking errors within 30 % of the cell designed from the true models
// (eq. 5-6, config/plants/dyna1007_true.yaml); a file that does not load is refused and the design
// in force stays; an empty file goes back to the config's models.
#include <gtest/gtest.h>
#include <pmfbc_motion/ApplyModels.h>
#include <pmfbc_motion/AxisFeedback.h>
#include <pmfbc_motion/BridgeStatus.h>
#include <pmfbc_motion/CellDesignCoefficients.h>
#include <pmfbc_motion/ContourReport.h>
#include <pmfbc_motion/Identify.h>
#include <pmfbc_motion/RunContour.h>
#include <ros/callback_queue.h>
#include <ros/ros.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <mutex>

#include "pmfbc_motion/config/machine_config.hpp"
#include "pmfbc_motion/identify/commissioning.hpp"
#include "pmfbc_motion/identify/fit.hpp"
#include "run_contour.hpp"
#include "spin_until.hpp"

namespace pmfbc_motion {
namespace {

// Where the cell writes and reads identified plants files (identify.test: cell.launch's data_dir).
std::string dataDir() {
  std::string dir;
  ros::NodeHandle("~").getParam("data_dir", dir);
  return dir;
}

// Runs the 30 mm circle at 5 m/min from where the axes are (`reports` is filled by the caller's
// /cell/report subscription).
ContourReport runCircle(const std::map<std::uint32_t, ContourReport>& reports) {
  RunContour c = test::circle(0.03);
  return test::runContour(c, reports, 60);
}

TEST(IdentifyCell, BothAxesThroughTheBridgeWithinTenPercentAndTheCellRunsOn) {
  ros::NodeHandle nh;
  BridgeStatus status;
  std::map<std::uint32_t, ContourReport> reports;
  std::array<double, 2> start{NAN, NAN}, excursion{0.0, 0.0};
  bool exciting = false;  // a bridge status "exciting" came
  std::vector<ros::Subscriber> subs;
  // Deep: the statuses of the whole (blocking) identify call wait here, "exciting" among them.
  subs.push_back(nh.subscribe<BridgeStatus>("/cell/bridge_status", 100000,
                                            [&](const BridgeStatus::ConstPtr& m) {
                                              status = *m;
                                              exciting |= m->state == "exciting";
                                            }));
  subs.push_back(nh.subscribe<ContourReport>(
      "/cell/report", 10, [&](const ContourReport::ConstPtr& m) { reports[m->contour_id] = *m; }));
  // The feedback on a queue and thread of its own: it must be taken in while the (blocking)
  // identify call runs, or the bridge's outgoing queue to this node would overflow.
  ros::NodeHandle fb_nh;
  ros::CallbackQueue fb_queue;
  fb_nh.setCallbackQueue(&fb_queue);
  std::mutex fb_mutex;
  std::uint64_t fb_cycle = 0;
  std::vector<ros::Subscriber> fb_subs;  // destroyed before the queue they use
  for (std::size_t i = 0; i < 2; ++i)
    fb_subs.push_back(fb_nh.subscribe<AxisFeedback>(
        std::string("/cell/") + (i == 0 ? "x" : "y") + "/feedback", 100000,
        [&, i](const AxisFeedback::ConstPtr& m) {
          std::lock_guard<std::mutex> lock(fb_mutex);
          if (std::isnan(start[i])) start[i] = m->position;
          excursion[i] = std::max(excursion[i], std::abs(m->position - start[i]));
          fb_cycle = m->cycle;
        }));
  ros::AsyncSpinner fb_spinner(1, &fb_queue);
  fb_spinner.start();
  ASSERT_TRUE(test::spinUntil([&] { return status.state == "running" && status.cycle > 100; }, 60))
      << "the cell did not start";
  ASSERT_TRUE(ros::service::waitForService("/cell/identify", 30.0));

  const auto request = [](double amplitude, double travel, std::vector<std::string> axes) {
    Identify s;
    s.request.axes = std::move(axes);
    s.request.bias = 0.03;
    s.request.amplitude = amplitude;
    s.request.max_travel = travel;
    return s;
  };
  Identify bad = request(0.02, 0.3, {"q"});
  ASSERT_TRUE(ros::service::call("/cell/identify", bad));
  EXPECT_FALSE(bad.response.success);
  EXPECT_NE(bad.response.message.find("unknown axis 'q'"), std::string::npos)
      << bad.response.message;
  bad = request(0.0, 0.3, {});
  ASSERT_TRUE(ros::service::call("/cell/identify", bad));
  EXPECT_NE(bad.response.message.find("amplitude must be"), std::string::npos)
      << bad.response.message;
  bad = request(0.02, 0.05, {});
  ASSERT_TRUE(ros::service::call("/cell/identify", bad));
  EXPECT_NE(bad.response.message.find("more than max_travel"), std::string::npos)
      << bad.response.message;
  test::spinUntil([] { return false; }, 0.5);  // the statuses of the cycles since
  EXPECT_FALSE(exciting) << "a refused request moved nothing";

  // Files only in the cell's data_dir (anyone who reaches the master may call, as root).
  bad = request(0.02, 0.3, {});
  bad.request.plants_file = "/etc/cron.d/pmfbc_plants";
  ASSERT_TRUE(ros::service::call("/cell/identify", bad));
  EXPECT_FALSE(bad.response.success);
  EXPECT_NE(bad.response.message.find("is not in the directory plants files are written to"),
            std::string::npos)
      << bad.response.message;
  test::spinUntil([] { return false; }, 0.5);
  EXPECT_FALSE(exciting) << "a refused request moved nothing";

  const std::string file = dataDir() + "/pmfbc_identified_" + std::to_string(getpid()) + ".yaml";
  Identify id = request(0.02, 0.3, {});
  id.request.plants_file = file;
  {
    std::lock_guard<std::mutex> lock(fb_mutex);
    std::fill(start.begin(), start.end(), NAN);
    std::fill(excursion.begin(), excursion.end(), 0.0);
  }
  ASSERT_TRUE(ros::service::call("/cell/identify", id));
  ASSERT_TRUE(id.response.success) << id.response.message;
  std::printf("identify: %s\n", id.response.message.c_str());
  ASSERT_TRUE(test::spinUntil([&] { return exciting; }, 10)) << "no status said exciting";
  ASSERT_TRUE(test::spinUntil(
      [&] {
        std::lock_guard<std::mutex> lock(fb_mutex);
        return fb_cycle + 10 >= status.cycle;
      },
      10))
      << "the feedback did not catch up";
  {
    std::lock_guard<std::mutex> lock(fb_mutex);
    for (double x : excursion) EXPECT_LE(x, 0.3) << "the excitation left its travel limit";
    EXPECT_GT(excursion[0], 0.05) << "x moved";
    EXPECT_GT(excursion[1], 0.05) << "y moved";
  }

  std::string config;
  ASSERT_TRUE(ros::NodeHandle("~").getParam("config", config));
  const MachineModel truth = loadMachineConfig(config).machine;
  const MachineModel found = loadPlantsFile(file);
  ASSERT_EQ(found.axis_names, truth.axis_names);
  for (std::size_t i = 0; i < 2; ++i) {
    const double err = frequencyResponseError(found.plants[i], truth.plants[i], 1000.0);
    EXPECT_LT(err, 0.10) << truth.axis_names[i];
    std::printf("identify %s through the bridge: within %.2f %% of the true plant\n",
                truth.axis_names[i].c_str(), err * 100);
  }

  // The responses the service drew from the data written beside the plants file.
  EXPECT_EQ(id.response.png_file, file + ".png") << id.response.message;
  std::ifstream image(file + ".png", std::ios::binary | std::ios::ate);
  EXPECT_GT(static_cast<long>(image.tellg()), 10000L) << file << ".png";

  ASSERT_TRUE(test::spinUntil([&] { return status.state == "running"; }, 10)) << status.reason;
  const ContourReport r = runCircle(reports);
  EXPECT_EQ(r.status, "complete");
  EXPECT_LT(r.contour_max, 0.05e-3) << "the cell runs on normally";
}

TEST(IdentifyCell, TheCellDesignedFromTheIdentifiedModelsWithinThirtyPercentOfTheTrueModels) {
  ros::NodeHandle nh;
  BridgeStatus status;
  std::map<std::uint32_t, ContourReport> reports;
  std::map<std::uint32_t, CellDesignCoefficients> designs;
  std::vector<ros::Subscriber> subs;
  subs.push_back(nh.subscribe<BridgeStatus>("/cell/bridge_status", 100,
                                            [&](const BridgeStatus::ConstPtr& m) { status = *m; }));
  subs.push_back(nh.subscribe<ContourReport>(
      "/cell/report", 10, [&](const ContourReport::ConstPtr& m) { reports[m->contour_id] = *m; }));
  subs.push_back(nh.subscribe<CellDesignCoefficients>(
      "/cell/design", 10,
      [&](const CellDesignCoefficients::ConstPtr& m) { designs[m->design_id] = *m; }));
  ASSERT_TRUE(test::spinUntil([&] { return status.state == "running" && !designs.empty(); }, 60))
      << "the cell did not start";
  std::string config;
  ASSERT_TRUE(ros::NodeHandle("~").getParam("config", config));
  const MachineConfig cfg = loadMachineConfig(config);

  Identify bad;
  bad.request.bias = 0.03;
  bad.request.amplitude = 0.02;
  bad.request.design_case = "viii";
  ASSERT_TRUE(ros::service::call("/cell/identify", bad));
  EXPECT_FALSE(bad.response.success);
  EXPECT_NE(bad.response.message.find("design_case: "), std::string::npos) << bad.response.message;
  EXPECT_NE(bad.response.message.find("no case 'viii'"), std::string::npos) << bad.response.message;

  const std::string file = dataDir() + "/pmfbc_commission_" + std::to_string(getpid()) + ".yaml";
  Identify id;
  id.request.bias = 0.03;
  id.request.amplitude = 0.02;
  id.request.max_travel = 0.3;
  id.request.plants_file = file;
  id.request.design_case = "vi";
  ASSERT_TRUE(ros::service::call("/cell/identify", id));
  ASSERT_TRUE(id.response.success) << id.response.message;
  std::printf("identify: %s\n", id.response.message.c_str());
  ASSERT_EQ(id.response.design_axes, cfg.machine.axis_names) << id.response.design_message;
  // The prediction against the same case designed on the true plants.
  MachineModel truth = cfg.machine;
  const Commissioning from_truth = commission(cfg.machine, truth, cfg.caseSpec("vi"), {});
  // The excitation starts at the cycle the request lands, so the axes' friction state and with it
  // the chosen model order vary from run to run: predicted phase margins of 27.4 to 34.9 deg were
  // seen against the true models' 29.9 deg (gain margins within 0.6 dB).
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_NEAR(id.response.gain_margin_db[i], from_truth.margins[i].gain_margin_db, 1.0);
    EXPECT_NEAR(id.response.phase_margin_deg[i], from_truth.margins[i].phase_margin_deg, 8.0);
    EXPECT_GT(id.response.modulus_margin[i], 0.2);
  }

  const auto waitForDesign = [&](std::uint32_t design_id) {
    return test::spinUntil(
        [&] {
          const auto it = designs.find(design_id);
          return it != designs.end() &&
                 status.cycle > it->second.switch_cycle + it->second.blend_cycles + 50;
        },
        30);
  };
  const auto apply = [&](const std::string& plants) {
    ApplyModels a;
    a.request.plants_file = plants;
    EXPECT_TRUE(ros::service::call("/cell/designer/apply_models", a));
    return a.response;
  };
  // The mean of three circles: one circle's micrometre-level figures vary by up to a third with the
  // state it starts from (the 1 um encoder's phase, the friction's, the DDOB's estimate).
  const auto circles = [&](const char* label) {
    ContourReport mean;
    EXPECT_TRUE(test::spinUntil([&] { return status.state == "running"; }, 10)) << status.reason;
    for (int n = 0; n < 3; ++n) {
      const ContourReport r = runCircle(reports);
      EXPECT_EQ(r.status, "complete");
      std::printf("commissioning: %-24s circle %d: contour RMS %.2f um, tracking RMS %.2f um\n",
                  label, n + 1, r.contour_rms * 1e6, r.tracking_rms * 1e6);
      mean.contour_rms += r.contour_rms / 3.0;
      mean.tracking_rms += r.tracking_rms / 3.0;
    }
    std::printf("commissioning: %-24s mean:     contour RMS %.2f um, tracking RMS %.2f um\n", label,
                mean.contour_rms * 1e6, mean.tracking_rms * 1e6);
    return mean;
  };

  const ApplyModels::Response missing = apply("/nonexistent/plants.yaml");
  EXPECT_FALSE(missing.success);
  EXPECT_NE(missing.message.find("/nonexistent/plants.yaml"), std::string::npos) << missing.message;
  const ApplyModels::Response elsewhere = apply("/etc/shadow");
  EXPECT_FALSE(elsewhere.success);
  EXPECT_NE(elsewhere.message.find("is not in a directory plants files are read from"),
            std::string::npos)
      << elsewhere.message;
  EXPECT_EQ(elsewhere.message.find("root:"), std::string::npos) << "quotes the file";
  const std::uint32_t before = designs.rbegin()->first;
  EXPECT_EQ(missing.design_id, before) << "the design in force stays";

  const ContourReport shipped = circles("config (eq. 7-8)");
  const ApplyModels::Response t =
      apply(std::string(PMFBC_SOURCE_DIR) + "/config/plants/dyna1007_true.yaml");
  ASSERT_TRUE(t.success) << t.message;
  ASSERT_TRUE(waitForDesign(t.design_id));
  const ContourReport from_true = circles("true models (eq. 5-6)");
  const ApplyModels::Response f = apply(file);
  ASSERT_TRUE(f.success) << f.message;
  EXPECT_NE(f.message.find(file), std::string::npos) << f.message;
  ASSERT_EQ(f.gain_margin_db.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i)
    EXPECT_NEAR(f.gain_margin_db[i], id.response.gain_margin_db[i], 1e-9)
        << "the applied design is the one predicted";
  ASSERT_TRUE(waitForDesign(f.design_id));
  const ContourReport from_found = circles("identified models");
  // Means of three circles; one circle's RMS varies by about 10 % from the next on the same design
  // (1.1 to 1.4 um: each starts from where the last left the axes), and the identification from run
  // to run (above): the two designs' means differ by up to about a fifth.
  EXPECT_NEAR(from_found.contour_rms, from_true.contour_rms, 0.3 * from_true.contour_rms);
  EXPECT_NEAR(from_found.tracking_rms, from_true.tracking_rms, 0.3 * from_true.tracking_rms);
  EXPECT_LT(from_found.contour_rms, 2.0 * shipped.contour_rms);

  const ApplyModels::Response back = apply("");
  ASSERT_TRUE(back.success) << back.message;
  EXPECT_NE(back.message.find("models of config"), std::string::npos) << back.message;
  ASSERT_TRUE(waitForDesign(back.design_id));
  const ContourReport again = circles("config again");
  EXPECT_NEAR(again.contour_rms, shipped.contour_rms, 0.2 * shipped.contour_rms);
}

}  // namespace
}  // namespace pmfbc_motion

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_identify_cell");
  return RUN_ALL_TESTS();
}
