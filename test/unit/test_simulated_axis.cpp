// The simulated DYNA 1007 axis, the simulated drive, its config section, and the bridge's safety
// supervisor.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <random>
#include <sstream>

#include "pmfbc_motion/config/simulation_config.hpp"
#include "pmfbc_motion/design/pmfbc_designer.hpp"
#include "pmfbc_motion/drive/safety_supervisor.hpp"
#include "pmfbc_motion/drive/simulated_drive.hpp"
#include "test_support.hpp"

namespace pmfbc_motion {
namespace {

constexpr double kTs = 1e-3;

SimulatedAxisParams linearX() {
  SimulatedAxisParams p;
  p.velocity_loop = test::paperConfig().machine.plants[0];
  p.friction.enabled = false;
  p.encoder_resolution = 0.0;
  return p;
}

TEST(SimulatedAxis, WithoutFrictionAndQuantisationIsThePlant) {
  SimulatedAxis axis(linearX());
  std::mt19937 rng(5);
  std::normal_distribution<double> g(0.0, 1e-5);
  std::vector<double> e(800);
  for (double& x : e) x = g(rng);
  std::vector<double> a;
  for (double x : e) {
    axis.apply(x);
    a.push_back(axis.measuredPosition());
  }
  const std::vector<double> p = positionPlant(linearX().velocity_loop).simulate(e);
  for (std::size_t k = 0; k + 1 < e.size(); ++k) ASSERT_NEAR(a[k], p[k + 1], 1e-12) << k;
}

TEST(SimulatedAxis, StictionHoldsBelowFsAndBreaksAwayAbove) {
  SimulatedAxisParams p = linearX();
  p.friction.enabled = true;
  SimulatedAxis below(p);
  for (int k = 0; k < 2000; ++k) below.apply(1.1e-3 * kTs);  // Fs = 1.2 mm/s
  EXPECT_TRUE(below.stuck());
  EXPECT_EQ(below.truePosition(), 0.0) << "an axis at rest stays at rest below Fs";
  SimulatedAxis above(p);
  for (int k = 0; k < 2000; ++k) above.apply(1.3e-3 * kTs);
  EXPECT_FALSE(above.stuck());
  EXPECT_GT(above.truePosition(), 0.0) << "and breaks away above it";
  // Moving, Coulomb friction (0.8 mm/s) eats that much of the command at steady speed.
  SimulatedAxis moving(p);
  for (int k = 0; k < 3000; ++k) moving.apply(10e-3 * kTs);
  const double before = moving.truePosition();
  moving.apply(10e-3 * kTs);
  const double speed = (moving.truePosition() - before) / kTs;
  const double dc = p.velocity_loop.dcGain();
  EXPECT_NEAR(std::abs(speed), dc * (10e-3 - 0.8e-3), 1e-5);
  // Reversal: the axis sticks at the quadrant change while the command crosses +-Fs.
  SimulatedAxis reversing(p);
  bool stuck_after_motion = false;
  for (int k = 0; k < 4000; ++k) {
    reversing.apply(5e-3 * std::cos(2.0 * M_PI * k * kTs) * kTs);
    stuck_after_motion |= k > 100 && reversing.stuck();
  }
  EXPECT_TRUE(stuck_after_motion);
}

TEST(SimulatedAxis, EncoderQuantisesAndNoiseRepeatsWithItsSeed) {
  SimulatedAxisParams p = linearX();
  p.encoder_resolution = 1e-6;
  SimulatedAxis axis(p);
  for (int k = 0; k < 500; ++k) {
    axis.apply(3.3e-3 * kTs);
    const double steps = axis.measuredPosition() / 1e-6;
    ASSERT_NEAR(steps, std::round(steps), 1e-6);
    ASSERT_LE(std::abs(axis.measuredPosition() - axis.truePosition()), 0.5e-6 + 1e-15);
  }
  p.noise = 2e-6;
  SimulatedAxis n1(p);
  SimulatedAxis n2(p);
  p.seed = 99;
  SimulatedAxis n3(p);
  bool differs = false;
  for (int k = 0; k < 200; ++k) {
    n1.apply(1e-6);
    n2.apply(1e-6);
    n3.apply(1e-6);
    ASSERT_EQ(n1.measuredPosition(), n2.measuredPosition());
    differs |= n1.measuredPosition() != n3.measuredPosition();
  }
  EXPECT_TRUE(differs);
}

TEST(SimulatedAxis, LoadStepsAndInjectedFaults) {
  SimulatedAxisParams p = linearX();
  p.load_steps = {{100, 2e-3}};
  p.freeze_encoder_at = 300;
  p.drive_fault_at = 400;
  SimulatedAxis axis(p);
  for (int k = 0; k < 100; ++k) axis.apply(0.0);
  EXPECT_EQ(axis.truePosition(), 0.0);
  for (int k = 0; k < 200; ++k) axis.apply(0.0);
  EXPECT_GT(axis.truePosition(), 0.0) << "the load step moves the axis from cycle 100";
  const double frozen = axis.measuredPosition();
  EXPECT_TRUE(axis.encoderFrozen());
  for (int k = 0; k < 50; ++k) axis.apply(0.0);
  EXPECT_EQ(axis.measuredPosition(), frozen);
  EXPECT_NE(axis.truePosition(), frozen);
  EXPECT_EQ(axis.measuredIncrement(), 0.0);
  EXPECT_FALSE(axis.driveFault());
  for (int k = 0; k < 60; ++k) axis.apply(0.0);
  EXPECT_TRUE(axis.driveFault());
}

TEST(SimulatedDrive, ReadsAndWritesEveryAxisTogether) {
  const CellSimulationConfig cfg = loadSimulationConfig(test::sourcePath("config/dyna1007.yaml"));
  SimulatedDrive drive(cfg.axis_names, cfg.axes);
  std::vector<AxisReading> r(2);
  for (int k = 0; k < 1000; ++k) drive.write({0.01, -0.02});
  drive.read(r);
  EXPECT_GT(r[0].position, 0.0);
  EXPECT_LT(r[1].position, 0.0);
  EXPECT_NEAR(r[0].velocity, 0.01 * cfg.axes[0].velocity_loop.dcGain() * (1.0 - 0.08), 2e-3);
  drive.enable(false);
  const double before = r[0].position;
  for (int k = 0; k < 1000; ++k) drive.write({0.01, -0.02});
  drive.read(r);
  EXPECT_LT(std::abs(r[0].position - before), 1e-3) << "disabled drives coast to a stop";
  EXPECT_EQ(drive.faultReason(), "");
}

TEST(SimulationConfig, LoadsAndRejectsBadValues) {
  const CellSimulationConfig cfg = loadSimulationConfig(test::sourcePath("config/dyna1007.yaml"));
  ASSERT_EQ(cfg.axes.size(), 2u);
  EXPECT_DOUBLE_EQ(cfg.axes[0].friction.stiction, 1.2e-3);
  EXPECT_DOUBLE_EQ(cfg.axes[1].encoder_resolution, 1e-6);
  EXPECT_DOUBLE_EQ(cfg.limits[1].ferror, 0.005);
  const CellSimulationConfig three =
      loadSimulationConfig(test::sourcePath("config/dyna1007_3axis.yaml"));
  EXPECT_EQ(three.axis_names, (std::vector<std::string>{"x", "y", "z"}));
  EXPECT_EQ(three.axes.size(), 3u);
  std::ifstream in(test::sourcePath("config/dyna1007.yaml"));
  std::ostringstream text;
  text << in.rdbuf();
  const auto rejected = [&](const std::string& from, const std::string& to,
                            const std::string& expect) {
    std::string t = text.str();
    const std::size_t at = t.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    t.replace(at, from.size(), to);
    try {
      parseSimulationConfig(t, "sim.yaml");
      ADD_FAILURE() << "accepted " << to;
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(expect), std::string::npos) << e.what();
    }
  };
  rejected("encoder_resolution: 1.0e-6", "encoder_resolution: -1.0e-6",
           "simulation.encoder_resolution");
  rejected("stiction: 1.2e-3", "stiction: 0.1e-3", "stiction must be >= coulomb");
  rejected("axes: {}", "axes: {w: {noise: 0}}", "unknown key 'w'");
  rejected("axes: {}", "axes: {x: {drive_fault_at: -3}}", "simulation.axes.x.drive_fault_at");
  rejected("ferror: 0.005, min_ferror: 0.001", "ferror: 0.001, min_ferror: 0.005", "min_ferror");
  rejected("max_velocity: 0.15", "max_velocity: 0", "limits.default.max_velocity");
  rejected("max_velocity: 0.15", "max_velocity: 1e300", "must be in (0, 10] m/s, got 1e+300");
  rejected("ferror: 0.005", "ferror: 1e300", "limits.default.ferror");
  rejected("min_position: -0.5, max_position: 0.5", "min_position: 0.5, max_position: -0.5",
           "min_position < max_position");
  rejected("max_limited: 100", "max_limited: 2000", "max_limited must not exceed limited_window");
}

TEST(SafetySupervisor, LimitsFaultsAndRecovers) {
  SafetySupervisor s({"x", "y"}, {AxisLimits{}, AxisLimits{}}, kTs);
  std::vector<AxisReading> fb(2);
  const std::vector<double> no_ref = {NAN, NAN};
  std::vector<double> c = {0.01, 0.0};
  s.process(0, fb, no_ref, c);
  EXPECT_TRUE(s.running());
  EXPECT_DOUBLE_EQ(c[0], 0.01);
  c = {1.0, 0.0};  // above max_velocity and max_acceleration
  s.process(1, fb, no_ref, c);
  EXPECT_DOUBLE_EQ(c[0], 0.01 + 20.0 * kTs) << "acceleration-limited after saturating";
  EXPECT_EQ(s.counters().velocity_saturated, 1u);
  EXPECT_EQ(s.counters().acceleration_limited, 1u);
  // Following error: 3 mm at low speed is above min_ferror + a little.
  c = {0.0, 0.0};
  fb[0].position = 0.0;
  s.process(2, fb, {0.003, NAN}, c);
  EXPECT_EQ(s.state(), BridgeState::kFaulted);
  EXPECT_NE(std::string(s.reason()).find("axis x: following error 3.000 mm"), std::string::npos)
      << s.reason();
  c = {0.05, 0.05};
  s.process(3, fb, no_ref, c);
  EXPECT_EQ(c, (std::vector<double>{0.0, 0.0})) << "faulted: zero commands";
  std::string why;
  EXPECT_FALSE(s.recover("e-stop pressed", &why));
  EXPECT_NE(why.find("e-stop pressed"), std::string::npos);
  EXPECT_TRUE(s.recover("", &why));
  EXPECT_TRUE(s.running());
  c = {NAN, 0.0};
  s.process(4, fb, no_ref, c);
  EXPECT_EQ(s.state(), BridgeState::kFaulted);
  EXPECT_NE(std::string(s.reason()).find("non-finite command"), std::string::npos);
  EXPECT_EQ(c, (std::vector<double>{0.0, 0.0})) << "no NaN reaches a drive";
  ASSERT_TRUE(s.recover("", &why));
  fb[1].fault = true;
  c = {0.0, 0.0};
  s.process(5, fb, no_ref, c);
  EXPECT_NE(std::string(s.reason()).find("axis y: drive fault"), std::string::npos);
  s.halt("halt requested");
  EXPECT_EQ(s.state(), BridgeState::kFaulted) << "a halt does not hide a fault";
  EXPECT_THROW(SafetySupervisor({"x"}, {AxisLimits{0.1, 1.0, 0.001, 0.002}}, kTs),
               std::invalid_argument);
}

// A halt and a recover between two cycles: the next command is limited from the last one written,
// not from zero (50 halt/recover pairs mid-contour had stepped x by 0.0282 m/s in one cycle, above
// the 0.02 m/s per cycle of max_acceleration).
TEST(SafetySupervisor, RecoverKeepsTheRateLimitsMemory) {
  SafetySupervisor s({"x"}, {AxisLimits{}}, kTs);
  std::vector<AxisReading> fb(1);
  const std::vector<double> no_ref = {NAN};
  std::vector<double> c = {0.0};
  for (int k = 0; k < 5; ++k) {
    c = {-0.05};
    s.process(static_cast<std::uint64_t>(k), fb, no_ref, c);
  }
  ASSERT_DOUBLE_EQ(c[0], -0.05 + 0.0) << "ramped to -0.05 m/s (0.02 per cycle)";
  std::string why;
  s.halt("halt requested");
  ASSERT_TRUE(s.recover("", &why));
  c = {0.05};
  s.process(5, fb, no_ref, c);
  EXPECT_NEAR(c[0], -0.05 + 20.0 * kTs, 1e-12) << "one cycle's step from the last command";
}

// Soft travel limits: leaving them faults; recovered outside, a command further out is zero and one
// back in passes; inside again, nothing is limited.
TEST(SafetySupervisor, TravelLimitsFaultAndLetTheAxisBackIn) {
  AxisLimits l;
  l.min_position = -0.1;
  l.max_position = 0.1;
  SafetySupervisor s({"x"}, {l}, kTs);
  std::vector<AxisReading> fb(1);
  const std::vector<double> no_ref = {NAN};
  std::vector<double> c = {0.01};
  fb[0].position = 0.0999;
  s.process(0, fb, no_ref, c);
  EXPECT_TRUE(s.running());
  fb[0].position = 0.1001;
  s.process(1, fb, no_ref, c);
  EXPECT_EQ(s.state(), BridgeState::kFaulted);
  EXPECT_NE(
      std::string(s.reason())
          .find("axis x: position 0.1001 m outside its travel [-0.1000, 0.1000] m at cycle 1"),
      std::string::npos)
      << s.reason();
  std::string why;
  ASSERT_TRUE(s.recover("", &why));
  c = {0.01};
  s.process(2, fb, no_ref, c);
  EXPECT_TRUE(s.running()) << "recovered outside: no new fault";
  EXPECT_EQ(c[0], 0.0) << "further out";
  c = {-0.01};
  s.process(3, fb, no_ref, c);
  EXPECT_DOUBLE_EQ(c[0], -0.01) << "back in";
  EXPECT_EQ(s.counters().travel_limited, 1u);
  fb[0].position = 0.05;
  c = {0.01};
  s.process(4, fb, no_ref, c);
  EXPECT_DOUBLE_EQ(c[0], 0.01);
}

// A loop that keeps the limits busy (an accepted design that oscillates: +-0.15 m/s, saturated
// every cycle) faults once more than max_limited of the last limited_window cycles were limited;
// a command that stays within the limits never does.
TEST(SafetySupervisor, ACommandLimitedInTooManyCyclesFaults) {
  SafetySupervisor s({"x", "y"}, {AxisLimits{}, AxisLimits{}}, kTs);
  std::vector<AxisReading> fb(2);
  const std::vector<double> at_rest = {0.0, 0.0};  // the reference: where the axes are
  const std::vector<double> no_ref = {NAN, NAN};
  std::vector<double> c;
  std::uint64_t k = 0;
  for (; k < 5000; ++k) {
    c = {0.1 * std::sin(0.01 * static_cast<double>(k)), 0.0};  // within both limits
    s.process(k, fb, at_rest, c);
  }
  ASSERT_TRUE(s.running()) << s.reason();
  // Open loop (no reference: an excitation), limited every cycle: not counted.
  for (std::uint64_t i = 0; i < 2000; ++i, ++k) {
    c = {0.0, i % 2 == 0 ? 1.0 : -1.0};
    s.process(k, fb, no_ref, c);
  }
  ASSERT_TRUE(s.running()) << s.reason();
  std::uint64_t faulted_at = 0;
  for (std::uint64_t i = 0; i < 1000 && s.running(); ++i, ++k) {
    c = {0.0, i % 4 == 0 || i % 4 == 3 ? 1.0 : -1.0};
    s.process(k, fb, at_rest, c);
    faulted_at = i;
  }
  EXPECT_EQ(s.state(), BridgeState::kFaulted);
  EXPECT_EQ(faulted_at, 100u) << "the 101st limited cycle";
  EXPECT_NE(std::string(s.reason())
                .find("axis y: the command was limited (velocity or "
                      "acceleration) in 101 of the last 1000 cycles"),
            std::string::npos)
      << s.reason();
}

}  // namespace
}  // namespace pmfbc_motion
