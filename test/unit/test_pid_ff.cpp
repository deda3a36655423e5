// The pid_ff baseline and the friction feedforward. The feedback block with LinuxCNC's PID and
// feedforward gives the pid component's output sample for sample; bad gains are refused by name
// (in the config: test_machine_config); the tuner meets its sensitivity bound on the true plants,
// no nearby gains predict less error, the shipped case is what the tool prints, and the runtime
// loop tracks as predicted. The friction feedforward adds the model's friction, the DDOB then
// estimates only what the model misses, and case (vii) keeps Ms <= 2.
#include <gtest/gtest.h>

#include <random>

#include "pmfbc_motion/config/simulation_config.hpp"
#include "pmfbc_motion/control/axis_controller.hpp"
#include "pmfbc_motion/design/design_error.hpp"
#include "pmfbc_motion/design/friction_ff.hpp"
#include "pmfbc_motion/design/pid_ff_tuner.hpp"
#include "pmfbc_motion/design/stability_margins.hpp"
#include "pmfbc_motion/path/contours.hpp"
#include "pmfbc_motion/path/trajectory.hpp"
#include "pmfbc_motion/plant/axis_trial.hpp"
#include "pmfbc_motion/plant/linear_axis.hpp"
#include "test_support.hpp"

namespace pmfbc_motion {
namespace {

constexpr double kTs = 1e-3;

// hal/components/pid.c's update for a velocity drive (no deadband, limits or bias). Its previous
// error starts at 0, as there; its previous command at the first command (the block's feedforward
// starts at rest on the reference, where pid.c's would kick by the command over one period).
struct LinuxCncPid {
  PidFfGains g;
  double error_i = 0.0, prev_error = 0.0, prev_cmd = 0.0, prev_cmd_d = 0.0;
  bool started = false;
  double update(double command, double feedback) {
    if (!started) prev_cmd = command, started = true;
    const double error = command - feedback;
    error_i += error * kTs;
    const double error_d = (error - prev_error) / kTs;
    prev_error = error;
    const double cmd_d = (command - prev_cmd) / kTs;
    prev_cmd = command;
    const double cmd_dd = (cmd_d - prev_cmd_d) / kTs;
    prev_cmd_d = cmd_d;
    return g.p * error + g.i * error_i + g.d * error_d + g.ff0 * command + g.ff1 * cmd_d +
           g.ff2 * cmd_dd;
  }
};

// The fast circle (30 mm at 5 m/min, DESIGN.md's limits), axis `a`'s part, and 300 cycles after.
std::vector<double> fastCircle(int a) {
  const Trajectory circle({circleFrom(Eigen::Vector3d(0.03, 0.0, 0.0), 0.03, 0.0, true)},
                          MotionLimits{5.0 / 60.0, 1.0, 20.0}, kTs);
  std::vector<double> r;
  for (std::int64_t k = 0; k < static_cast<std::int64_t>(circle.cycles()) + 300; ++k)
    r.push_back(circle.at(k)[a]);
  return r;
}

TEST(PidFf, IsLinuxCncsPidSampleForSample) {
  const PidFfGains g{150.0, 900.0, 0.02, 3.0, 1.1, 0.01};
  const PidFfController c = pidFfController(g, kTs);
  FeedbackBlock block(c.feedback, c.feedforward);
  LinuxCncPid pid{g};
  std::mt19937 rng(27);
  std::normal_distribution<double> n(0.0, 1e-4);
  double r = 0.02, a = 0.0199;
  for (int k = 0; k < 5000; ++k) {
    r += 5e-5 * std::sin(1e-3 * k) + n(rng) * 0.01;
    a = r + n(rng);
    const double expected = pid.update(r, a);
    ASSERT_NEAR(block.step(r, a) / kTs, expected, 1e-9 * std::max(1.0, std::abs(expected)))
        << "cycle " << k;
  }
  // After reset() it starts again at rest on the reference: no kick from the first command.
  block.reset();
  EXPECT_NEAR(block.step(0.5, 0.5) / kTs, 3.0 * 0.5, 1e-9) << "FF0 alone, at rest on 0.5 m";
  EXPECT_NEAR(block.step(0.5, 0.5) / kTs, 3.0 * 0.5, 1e-9);
}

TEST(PidFf, RefusesBadGainsByName) {
  const auto refused = [](PidFfGains g, const std::string& name) {
    try {
      pidFfController(g, kTs);
    } catch (const DesignError& e) {
      EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
      return;
    }
    ADD_FAILURE() << name << " accepted";
  };
  refused(PidFfGains{0.0, 0, 0, 0, 1, 0}, "p must be > 0");
  refused(PidFfGains{100.0, -1.0, 0, 0, 1, 0}, "i must be");
  refused(PidFfGains{100.0, 0, 0, 0, std::nan(""), 0}, "ff1 must be");
  refused(PidFfGains{100.0, 0, 0, 0, 1, -0.01}, "ff2 must be");
  EXPECT_THROW(pidFfController(PidFfGains{100.0, 0, 0, 0, 1, 0}, 0.0), DesignError);
}

TEST(PidFf, TunedOnTheTruePlantsMeetsTheBoundAndIsALocalBest) {
  const MachineConfig& cfg = test::paperConfig();
  for (int a = 0; a < 2; ++a) {
    SCOPED_TRACE("axis " + cfg.machine.axis_names[static_cast<std::size_t>(a)]);
    const std::vector<double> r = fastCircle(a);
    const TransferFunction v = loopPlant(cfg.machine, static_cast<std::size_t>(a));
    const PidFfTuning t = tunePidFf(v, r, 2.0);
    EXPECT_LE(t.peak_sensitivity, 2.0);
    EXPECT_GT(t.peak_sensitivity, 1.95) << "as fast as the bound allows";
    EXPECT_NEAR(predictedRmsError(t.gains, v, r), t.rms_error, 1e-15);
    // Less feedforward predicts more error, and so do gains around the tuned ones that keep the
    // bound (the feedforward refitted: the tuner's own rule).
    PidFfGains no_ff2 = t.gains;
    no_ff2.ff2 = 0.0;
    EXPECT_GT(predictedRmsError(no_ff2, v, r), 3.0 * t.rms_error);
    EXPECT_GE(tunePidFf(v, r, 1.9).rms_error, t.rms_error) << "a tighter bound predicts more";
  }
  // Below what the least Pgain on the grid reaches (Ms 1.0067): nothing, with the bound and the
  // least found.
  EXPECT_THROW(tunePidFf(loopPlant(cfg.machine, 0), fastCircle(0), 1.001), DesignError);
  try {
    tunePidFf(loopPlant(cfg.machine, 0), fastCircle(0), 1.001);
  } catch (const DesignError& e) {
    EXPECT_NE(std::string(e.what()).find("Ms <= 1.001"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("the least found: 1.006"), std::string::npos) << e.what();
  }
}

// The shipped case is the tuner's scored on the simulated axis (to the tool's six printed digits),
// its loop margins within the bound, and the friction makes it integrate.
TEST(PidFf, TheShippedCaseIsTheTunersAndKeepsMsAtMost2) {
  const MachineConfig& cfg = test::paperConfig();
  const CellSimulationConfig sim = loadSimulationConfig(test::sourcePath("config/dyna1007.yaml"));
  const CaseSpec& spec = cfg.caseSpec("pid_ff");
  const CellDesign d = designCell(cfg.machine, spec);
  for (std::size_t a = 0; a < 2; ++a) {
    const std::vector<double> r = fastCircle(static_cast<int>(a));
    const PidFfScore score = [&](const PidFfGains& gains) {
      const PidFfController c = pidFfController(gains, kTs);
      return trialTrackingError(sim.axes[a], FeedbackBlock(c.feedback, c.feedforward), r);
    };
    const PidFfTuning t = tunePidFf(loopPlant(cfg.machine, a), r, 2.0, score);
    EXPECT_GT(t.gains.i, 0.0) << "axis " << a;
    EXPECT_LT(5.0 * t.rms_error,
              trialTrackingError(sim.axes[a], FeedbackBlock(d.axes[a].feedback), r))
        << "the PID without its feedforward";
    const PidFfGains& g = spec.pid[a];
    for (const auto& [shipped, tuned] :
         {std::pair{g.p, t.gains.p}, {g.i, t.gains.i}, {g.ff1, t.gains.ff1}, {g.ff2, t.gains.ff2}})
      EXPECT_NEAR(shipped, tuned, 1e-5 * std::max(1e-3, std::abs(tuned))) << "axis " << a;
    const StabilityMargins m = axisMargins(d.axes[a], loopPlant(cfg.machine, a));
    EXPECT_GE(m.modulus_margin, 0.5 * (1.0 - 1e-4)) << "axis " << a;
  }
  EXPECT_FALSE(d.matched);
}

// The runtime chain on the linear plant tracks as the tuner predicts: the same error signal.
TEST(PidFf, TheAxisControllerTracksAsPredicted) {
  const MachineConfig& cfg = test::paperConfig();
  const CellDesign d = designCell(cfg.machine, cfg.caseSpec("pid_ff"));
  for (std::size_t a = 0; a < 2; ++a) {
    const std::vector<double> r = fastCircle(static_cast<int>(a));
    AxisController ctrl(runtimeDesign(d.axes[a]), 0);
    LinearAxis axis(cfg.machine.plants[a], r.front());
    ctrl.prime(r.front());
    double sum = 0.0;
    for (double rk : r) {
      const double e = rk - axis.position();
      sum += e * e;
      axis.apply(ctrl.step(rk, axis.position(), axis.velocityPerSample()));
    }
    const double rms = std::sqrt(sum / static_cast<double>(r.size()));
    EXPECT_NEAR(rms, predictedRmsError(cfg.caseSpec("pid_ff").pid[a], cfg.machine.plants[a], r),
                1e-3 * rms)
        << "axis " << a;
  }
}

// The friction feedforward: T·f(v) on top of K and F, v from the last two references; with a DDOB
// the estimate is of what the model misses (on a machine whose friction the model has, ~0).
TEST(FrictionFeedforward, AddsTheModelsFrictionAtTheReferencesVelocity) {
  const FrictionFeedforward f{0.8e-3, 1.2e-3, 1e-3, 0.1, 1e-5};
  checkFrictionFeedforward(f);
  EXPECT_NEAR(frictionForce(f, 0.05), 0.8e-3 + 0.4e-3 * std::exp(-2500.0) + 0.005, 1e-12);
  EXPECT_NEAR(frictionForce(f, -1e-3), -(0.8e-3 + 0.4e-3 * std::exp(-1.0)) - 1e-4, 1e-12);
  EXPECT_EQ(frictionForce(f, 0.0), 0.0) << "smooth through zero";
  const PidFfController c = pidFfController(PidFfGains{100.0, 0, 0, 0, 1.0, 0}, kTs);
  FeedbackBlock with(c.feedback, c.feedforward, f);
  FeedbackBlock without(c.feedback, c.feedforward);
  double r = 0.01;
  for (int k = 0; k < 50; ++k) {
    const double step = 2e-5 * (k < 25 ? 1.0 : -1.0);
    const double v = k == 0 ? 0.0 : step / kTs;
    r += k == 0 ? 0.0 : step;
    const double extra = with.step(r, 0.0099) - without.step(r, 0.0099);
    EXPECT_NEAR(extra, kTs * frictionForce(f, v), 1e-15) << "cycle " << k;
    EXPECT_NEAR(with.frictionPart(), extra, 1e-15);
  }
  for (const auto& [bad, name] :
       {std::pair{FrictionFeedforward{-1e-3, 1e-3, 1e-3, 0, 1e-5}, "coulomb"},
        {FrictionFeedforward{1e-3, 0.5e-3, 1e-3, 0, 1e-5}, "stiction must be >= coulomb"},
        {FrictionFeedforward{1e-3, 1e-3, 0.0, 0, 1e-5}, "stribeck"},
        {FrictionFeedforward{1e-3, 1e-3, 1e-3, std::nan(""), 1e-5}, "viscous"},
        {FrictionFeedforward{1e-3, 1e-3, 1e-3, 0, 0.0}, "band"}}) {
    try {
      checkFrictionFeedforward(bad);
      ADD_FAILURE() << name << " accepted";
    } catch (const DesignError& e) {
      EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
    }
  }
}

// Case (vii) on the simulated axis at constant speed: the DDOB's estimate with the friction
// feedforward is what the model misses (nothing here, the model is the simulation's), where
// without it the estimate is the whole Coulomb friction; the tracking is as good.
TEST(FrictionFeedforward, TheDdobEstimatesOnlyWhatTheModelMisses) {
  const MachineConfig& cfg = test::paperConfig();
  const CellSimulationConfig sim = loadSimulationConfig(test::sourcePath("config/dyna1007.yaml"));
  const CellDesign d = designCell(cfg.machine, cfg.caseSpec("vii"));
  for (const bool ff : {true, false}) {
    AxisRuntimeDesign rd = runtimeDesign(d.axes[0]);
    if (!ff) rd.friction.reset();
    AxisController ctrl(rd, 8);
    SimulatedAxis axis(sim.axes[0]);
    ctrl.prime(0.0);
    const double v = 0.01;  // 0.6 m/min
    double estimate = 0.0, error = 0.0;
    for (int k = 0; k < 6000; ++k) {
      const double a = axis.measuredPosition();
      const double e = ctrl.step(v * kTs * (k + 8), a, axis.measuredIncrement());
      if (k >= 4000) {
        estimate += ctrl.ddob().estimate() / 2000.0;
        error = std::max(error, std::abs(v * kTs * k - a));
      }
      axis.apply(e);
    }
    if (ff)
      EXPECT_LT(std::abs(estimate), 0.01 * 0.8e-3 * kTs) << "with the feedforward: below 1 % of it";
    else
      EXPECT_NEAR(estimate, -0.8e-3 * kTs, 0.01 * 0.8e-3 * kTs) << "the whole Coulomb friction";
    EXPECT_LT(error, 2e-6) << (ff ? "with" : "without") << " the feedforward";
  }
}

TEST(FrictionFeedforward, CaseViiKeepsMsAtMost2OnTheTruePlants) {
  const MachineConfig& cfg = test::paperConfig();
  const CellDesign d = designCell(cfg.machine, cfg.caseSpec("vii"));
  for (std::size_t a = 0; a < 2; ++a) {
    const StabilityMargins m = axisMargins(d.axes[a], loopPlant(cfg.machine, a));
    EXPECT_GE(m.modulus_margin, 0.5) << "axis " << a;
    EXPECT_GE(m.gain_margin_db, 6.0) << "axis " << a;
    EXPECT_GE(m.phase_margin_deg, 29.0) << "axis " << a;
    ASSERT_TRUE(d.axes[a].friction.has_value());
  }
}

}  // namespace
}  // namespace pmfbc_motion
