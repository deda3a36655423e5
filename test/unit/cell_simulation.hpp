// The whole core in closed loop on the simulated DYNA 1007 (config/dyna1007.yaml's simulation:
// true 5th-order loops, friction with stiction, 1 um encoder): a cell design's controllers follow
// the 30 mm circle from rest on its start point, 300 cycles settling after the end.
#pragma once

#include <cmath>
#include <cstdio>
#include <string>

#include "pmfbc_motion/config/simulation_config.hpp"
#include "pmfbc_motion/control/axis_controller.hpp"
#include "pmfbc_motion/drive/simulated_drive.hpp"
#include "pmfbc_motion/path/trajectory.hpp"
#include "test_support.hpp"

namespace pmfbc_motion::test {

struct Errors {
  double contour_rms = 0.0;   // [m]
  double tracking_rms = 0.0;  // [m]
  double roundness = 0.0;     // [m] max - min radius
};

inline Errors runCircle(const CellDesign& d, const std::string& label, double feed) {
  constexpr double kTs = 1e-3;
  constexpr std::size_t kPreview = 8;
  CellSimulationConfig sim = loadSimulationConfig(sourcePath("config/dyna1007.yaml"));
  const Trajectory tr({Segment::arc(Eigen::Vector3d(0.03, 0.0, 0.0), Eigen::Vector3d::Zero(),
                                    2.0 * M_PI, true, Plane::kXY)},
                      MotionLimits{feed, 1.0, 20.0}, kTs);
  sim.axes[0].initial_position = 0.03;  // at rest on the start point
  SimulatedDrive drive(sim.axis_names, sim.axes);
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
      "%-12s circle %.1f m/min: contour RMS %.4f mm, tracking RMS %.4f mm, roundness %.4f mm\n",
      label.c_str(), feed * 60.0, e.contour_rms * 1e3, e.tracking_rms * 1e3, e.roundness * 1e3);
  return e;
}

}  // namespace pmfbc_motion::test
