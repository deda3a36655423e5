// The whole core in closed loop, as the paper's experiment runs it: the designed controllers of
// each case on the simulated DYNA 1007 axes (true 5th-order loops, friction with stiction, 1 um
// encoder) following the 30 mm circle at 5 m/min. Checks the figures DESIGN.md derived
// independently for case (i) and the paper's orderings of the cases (Tables 1-2).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "pmfbc_motion/config/simulation_config.hpp"
#include "pmfbc_motion/control/axis_controller.hpp"
#include "pmfbc_motion/drive/simulated_drive.hpp"
#include "pmfbc_motion/path/trajectory.hpp"
#include "test_support.hpp"

namespace pmfbc_motion {
namespace {

struct Errors {
  double contour_rms = 0.0;   // [m]
  double tracking_rms = 0.0;  // [m]
  double roundness = 0.0;     // [m] max - min radius
};

Errors runCircle(const std::string& case_name, double feed) {
  constexpr double kTs = 1e-3;
  constexpr std::size_t kPreview = 8;
  const MachineConfig& cfg = test::paperConfig();
  CellSimulationConfig sim = loadSimulationConfig(test::sourcePath("config/dyna1007.yaml"));
  const Trajectory tr({Segment::arc(Eigen::Vector3d(0.03, 0.0, 0.0), Eigen::Vector3d::Zero(),
                                    2.0 * M_PI, true, Plane::kXY)},
                      MotionLimits{feed, 1.0, 20.0}, kTs);
  sim.axes[0].initial_position = 0.03;  // at rest on the start point
  SimulatedDrive drive(sim.axis_names, sim.axes);
  const CellDesign d = designCell(cfg.machine, cfg.caseSpec(case_name));
  std::vector<AxisController> ctrl;
  for (std::size_t i = 0; i < 2; ++i) {
    ctrl.emplace_back(runtimeDesign(d.axes[i]), kPreview);
    ctrl.back().prime(tr.at(0)[static_cast<Eigen::Index>(i)]);
  }
  std::vector<AxisReading> r(2);
  std::vector<double> command(2);
  Errors e;
  double rmin = 1e9;
  double rmax = 0.0;
  const std::int64_t n = static_cast<std::int64_t>(tr.cycles()) + 300;
  for (std::int64_t k = 0; k < n; ++k) {
    drive.read(r);
    const Eigen::Vector3d a(r[0].position, r[1].position, 0.0);
    const Eigen::Vector3d ahead = tr.at(k + static_cast<std::int64_t>(kPreview));
    for (std::size_t i = 0; i < 2; ++i)
      command[i] =
          ctrl[i].step(ahead[static_cast<Eigen::Index>(i)], r[i].position, r[i].velocity * kTs) /
          kTs;
    e.contour_rms += std::pow(tr.distance(a), 2);
    e.tracking_rms += (tr.at(k) - a).squaredNorm();
    rmin = std::min(rmin, a.norm());
    rmax = std::max(rmax, a.norm());
    drive.write(command);
  }
  e.contour_rms = std::sqrt(e.contour_rms / static_cast<double>(n));
  e.tracking_rms = std::sqrt(e.tracking_rms / static_cast<double>(n));
  e.roundness = rmax - rmin;
  std::printf(
      "case %-3s circle %.1f m/min: contour RMS %.4f mm, tracking RMS %.4f mm, roundness %.4f mm\n",
      case_name.c_str(), feed * 60.0, e.contour_rms * 1e3, e.tracking_rms * 1e3, e.roundness * 1e3);
  return e;
}

TEST(CoreCell, CaseIOnTheFastCircleMatchesTheIndependentSimulation) {
  // DESIGN.md: 0.14 mm RMS contour, 0.43 mm roundness, 1.1 mm RMS tracking (paper: 0.13,
  // 0.41, 1.02).
  const Errors i = runCircle("i", 5.0 / 60.0);
  EXPECT_NEAR(i.contour_rms, 0.14e-3, 0.015e-3);
  EXPECT_NEAR(i.roundness, 0.43e-3, 0.04e-3);
  EXPECT_NEAR(i.tracking_rms, 1.1e-3, 0.1e-3);
}

TEST(CoreCell, TheCasesOrderAsInThePaper) {
  const double fast = 5.0 / 60.0;
  const Errors i = runCircle("i", fast);
  const Errors iv = runCircle("iv", fast);
  const Errors v = runCircle("v", fast);
  const Errors vi = runCircle("vi", fast);
  EXPECT_LT(iv.contour_rms, i.contour_rms / 5.0) << "matched loops contour far better";
  EXPECT_LT(v.contour_rms, i.contour_rms / 3.0) << "DDOB: contour below a third of case (i)'s";
  EXPECT_LT(v.roundness, iv.roundness) << "DDOB removes the friction's roundness error";
  EXPECT_LT(vi.tracking_rms, i.tracking_rms / 100.0) << "ZPETC: tracking below 1/100 of case (i)'s";
  EXPECT_LT(vi.contour_rms, v.contour_rms);
  EXPECT_NEAR(iv.tracking_rms, i.tracking_rms, 0.2 * i.tracking_rms)
      << "feedback alone keeps the servo lag";
  // Low speed, where friction dominates: the DDOB's gain is largest (Table 2).
  const Errors iv_slow = runCircle("iv", 0.6 / 60.0);
  const Errors v_slow = runCircle("v", 0.6 / 60.0);
  EXPECT_LT(v_slow.contour_rms, iv_slow.contour_rms / 5.0);
  // Deterministic: the same run gives the same numbers, bit for bit.
  const Errors again = runCircle("vi", fast);
  EXPECT_EQ(again.contour_rms, vi.contour_rms);
  EXPECT_EQ(again.tracking_rms, vi.tracking_rms);
}

}  // namespace
}  // namespace pmfbc_motion
