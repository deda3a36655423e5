// The per-cycle blocks against the design library: driven by seeded random input, each block's
// output equals its transfer function's response to 1e-12; swaps are bumpless.
#include <gtest/gtest.h>

#include <random>

#include "pmfbc_motion/control/axis_controller.hpp"
#include "pmfbc_motion/design/design_error.hpp"
#include "pmfbc_motion/design/pmfbc_designer.hpp"
#include "pmfbc_motion/plant/linear_axis.hpp"
#include "test_support.hpp"

namespace pmfbc_motion {
namespace {

std::vector<double> randomSignal(std::size_t n, unsigned seed, double scale = 1.0) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g(0.0, scale);
  std::vector<double> x(n);
  for (double& v : x) v = g(rng);
  return x;
}

double maxAbs(const std::vector<double>& x) {
  double m = 0.0;
  for (double v : x) m = std::max(m, std::abs(v));
  return m;
}

void expectSameSignal(const std::vector<double>& a, const std::vector<double>& b, double rel) {
  ASSERT_EQ(a.size(), b.size());
  const double scale = std::max(1.0, maxAbs(b));
  for (std::size_t k = 0; k < a.size(); ++k) ASSERT_NEAR(a[k], b[k], rel * scale) << "sample " << k;
}

TEST(IirFilter, EqualsTheTransferFunction) {
  const CellDesign d = test::paperCase("vi");
  for (const TransferFunction& tf :
       {d.axes[0].feedback, d.axes[0].ddob->q, d.axes[1].zpetc->causal, d.axes[0].closed_loop}) {
    IirFilter f(tf);
    const std::vector<double> x = randomSignal(2000, 3);
    std::vector<double> y;
    for (double v : x) y.push_back(f.step(v));
    expectSameSignal(y, tf.simulate(x), 1e-12);
  }
}

// initializeFrom gives the state the new filter would have had on the same signals: for an FIR its
// output is exactly the new filter's response from then on; with the same coefficients nothing
// changes at all.
TEST(IirFilter, TakingOverKeepsTheSignalHistory) {
  const std::vector<double> x = randomSignal(300, 9);
  const TransferFunction fir_old({0.2, 0.1, -0.05}, {1.0}, 1e-3);
  const TransferFunction fir_new({0.5, -0.3, 0.1, 0.02}, {2.0}, 1e-3);
  IirFilter a(fir_old);
  for (std::size_t k = 0; k < 150; ++k) a.step(x[k]);
  IirFilter b(fir_new);
  b.initializeFrom(a);
  const std::vector<double> expected = fir_new.simulate(x);
  for (std::size_t k = 150; k < x.size(); ++k) ASSERT_NEAR(b.step(x[k]), expected[k], 1e-15) << k;

  const TransferFunction iir({0.2, 0.1}, {1.0, -0.5, 0.06}, 1e-3);
  IirFilter c(iir);
  IirFilter reference(iir);
  for (std::size_t k = 0; k < 150; ++k) {
    c.step(x[k]);
    reference.step(x[k]);
  }
  IirFilter d(iir);
  d.initializeFrom(c);
  for (std::size_t k = 150; k < x.size(); ++k)
    ASSERT_NEAR(d.step(x[k]), reference.step(x[k]), 1e-15);
  EXPECT_THROW(IirFilter(Polynomial(std::vector<double>(40, 0.1)), Polynomial({1.0})), DesignError)
      << "orders above kMaxOrder are refused";
}

TEST(IirFilter, InitializeIsTheSteadyState) {
  const TransferFunction tf({0.2, 0.1, 0.05}, {1.0, -0.5, 0.1}, 1e-3);
  IirFilter f(tf);
  f.initialize(2.0, 2.0 * tf.dcGain());
  for (int k = 0; k < 20; ++k) EXPECT_NEAR(f.step(2.0), 2.0 * tf.dcGain(), 1e-14);
}

TEST(FeedbackBlock, IsKOnTheError) {
  const CellDesign d = test::paperCase("iv");
  FeedbackBlock block(d.axes[1].feedback);
  const std::vector<double> r = randomSignal(1000, 4);
  const std::vector<double> a = randomSignal(1000, 5);
  std::vector<double> e(r.size());
  std::vector<double> u;
  for (std::size_t k = 0; k < r.size(); ++k) {
    e[k] = r[k] - a[k];
    u.push_back(block.step(r[k], a[k]));
  }
  expectSameSignal(u, d.axes[1].feedback.simulate(e), 1e-12);
  FeedbackBlock p = FeedbackBlock::proportional(0.07, 1e-3);
  EXPECT_DOUBLE_EQ(p.step(1.0, 0.25), 0.07 * 0.75);
}

// Fig. 7: e = u - Q (D_n v - N_n e) is e = [Q_d u - Q_n D_n v] / (Q_d - Q_n N_n).
TEST(DdobBlock, EqualsTheObserverLoopTransferFunctions) {
  const CellDesign d = test::paperCase("v");
  const DdobDesign& dd = *d.axes[0].ddob;
  DdobBlock block(dd);
  const Polynomial& qn = dd.q.num();
  const Polynomial& qd = dd.q.den();
  const Polynomial common = qd - qn * dd.nominal.num();
  const TransferFunction from_u(qd, common, 1e-3);
  const TransferFunction from_v(qn * dd.nominal.den(), common, 1e-3);
  const std::vector<double> u = randomSignal(1500, 6, 1e-4);
  const std::vector<double> v = randomSignal(1500, 7, 1e-4);
  std::vector<double> e;
  for (std::size_t k = 0; k < u.size(); ++k) e.push_back(block.step(u[k], v[k]));
  const std::vector<double> eu = from_u.simulate(u);
  const std::vector<double> ev = from_v.simulate(v);
  std::vector<double> expected(u.size());
  for (std::size_t k = 0; k < u.size(); ++k) expected[k] = eu[k] - ev[k];
  const double scale = maxAbs(expected);
  for (std::size_t k = 0; k < u.size(); ++k) ASSERT_NEAR(e[k], expected[k], 1e-12 * scale) << k;
  EXPECT_NEAR(block.estimate(), u.back() - e.back(), 1e-18);

  DdobBlock off;
  EXPECT_FALSE(off.enabled());
  EXPECT_DOUBLE_EQ(off.step(0.3, 0.7), 0.3);
}

// r_f(k) = C · fir applied to r(k + P - j), from a buffer that receives r(k + max_preview).
TEST(ZpetcBlock, EqualsThePreviewFirAndCausalPart) {
  const CellDesign d = test::paperCase("vi");
  const ZpetcDesign& z = *d.axes[0].zpetc;
  const std::size_t max_preview = 9;
  ZpetcBlock block(max_preview, z);
  block.prime(0.0);
  std::vector<double> r = randomSignal(1200, 8, 0.01);
  // The block never sees r(0 .. max_preview - 1): before its first input it assumes the primed
  // value, here 0.
  std::fill(r.begin(), r.begin() + max_preview, 0.0);
  // Block output for cycle k, k = 0.. r.size() - max_preview - 1.
  std::vector<double> out;
  for (std::size_t k = 0; k + max_preview < r.size(); ++k)
    out.push_back(block.step(r[k + max_preview]));
  // Reference: (C·fir)(z^-1) applied to the sequence s(k) = r(k + P).
  const TransferFunction cf(z.causal.num() * z.fir, z.causal.den(), 1e-3);
  std::vector<double> s;
  for (std::size_t k = 0; k + max_preview < r.size(); ++k) s.push_back(r[k + z.preview]);
  expectSameSignal(out, cf.simulate(s), 1e-12);
  // F·T = 1 at DC: a constant reference comes out unchanged.
  ZpetcBlock hold(max_preview, z);
  hold.prime(0.02);
  EXPECT_NEAR(hold.step(0.02), 0.02, 1e-15);

  ZpetcBlock pass(max_preview);
  pass.prime(0.0);
  for (std::size_t k = 0; k + max_preview < 50; ++k)
    EXPECT_EQ(pass.step(r[k + max_preview]), r[k]) << "pass-through is the reference delayed";
  EXPECT_THROW(ZpetcBlock(3, z), DesignError) << "the design's preview exceeds max_preview";
}

// The whole chain on the nominal plant: a = F·T·r exactly, since DDOB on a nominal plant without
// disturbance estimates zero.
TEST(AxisController, ClosedLoopOnTheNominalPlantIsFTimesT) {
  const CellDesign d = test::paperCase("vi");
  const std::size_t max_preview = 8;
  const AxisDesign& x = d.axes[0];
  AxisController ctrl(runtimeDesign(x), max_preview);
  LinearAxis axis(test::paperConfig().machine.nominal[0]);
  ctrl.prime(0.0);
  const std::size_t n = 3000;
  std::vector<double> r(n + max_preview);
  for (std::size_t k = 0; k < r.size(); ++k)
    r[k] = 0.03 * std::sin(1e-3 * 60.0 * static_cast<double>(k));
  for (std::size_t k = 0; k < 40; ++k) r[k] = 0.0;  // at rest first
  std::vector<double> a;
  for (std::size_t k = 0; k < n; ++k) {
    a.push_back(axis.position());
    axis.apply(ctrl.step(r[k + max_preview], axis.position(), axis.velocityPerSample()));
    EXPECT_LT(std::abs(ctrl.ddob().estimate()), 1e-15) << "nominal plant: no disturbance";
  }
  // a = T · r_f with r_f = (C·fir)·r(k + P).
  const ZpetcDesign& z = *x.zpetc;
  const TransferFunction ft =
      TransferFunction(z.causal.num() * z.fir, z.causal.den(), 1e-3).series(x.closed_loop);
  std::vector<double> s;
  for (std::size_t k = 0; k < n; ++k) s.push_back(r[k + z.preview]);
  expectSameSignal(a, ft.simulate(s), 1e-10);
  // And the ZPETC removes the servo lag: the tracking error is far below the lag of T alone.
  const std::vector<double> lagging =
      x.closed_loop.simulate(std::vector<double>(r.begin(), r.begin() + n));
  double err_ff = 0.0;
  double err_fb = 0.0;
  for (std::size_t k = 100; k < n; ++k) {
    err_ff = std::max(err_ff, std::abs(a[k] - r[k]));
    err_fb = std::max(err_fb, std::abs(lagging[k] - r[k]));
  }
  EXPECT_LT(err_ff, err_fb / 100.0);
}

// What the fused chain nodelet uses: the traced step is the three blocks in series, applied()
// reaches the DDOB, and reset() + prime() is a controller as new.
TEST(AxisController, TracedStepAppliedAndResetAreTheBlocks) {
  const CellDesign d = test::paperCase("vi");
  const AxisRuntimeDesign rd = runtimeDesign(d.axes[0]);
  AxisController ctrl(rd, 8);
  AxisBlocks blocks = makeAxisBlocks(rd, 8);
  LinearAxis axis(test::paperConfig().machine.plants[0]);
  ctrl.prime(0.0);
  blocks.zpetc.prime(0.0);
  for (std::size_t k = 0; k < 400; ++k) {
    const double r = 0.01 * (1.0 - std::cos(1e-3 * 20.0 * static_cast<double>(k + 8)));
    const double a = axis.position();
    const double v = axis.velocityPerSample();
    const AxisStep s = ctrl.stepTraced(r, a, v);
    const double rf = blocks.zpetc.step(r);
    const double u = blocks.feedback.step(rf, a);
    ASSERT_EQ(s.reference_filtered, rf) << k;
    ASSERT_EQ(s.control, u) << k;
    ASSERT_EQ(s.command, blocks.ddob.step(u, v)) << k;
    // The drive applied 90 % of it (a limit): the DDOB's N_n·e must see what was applied.
    ctrl.applied(0.9 * s.command);
    blocks.ddob.applied(0.9 * s.command);
    axis.apply(0.9 * s.command);
  }
  EXPECT_GT(std::abs(ctrl.ddob().estimate()), 1e-9) << "the true plant and the limit disturb it";
  EXPECT_NE(ctrl.feedback().error(), 0.0);

  ctrl.reset();
  ctrl.prime(0.02);
  AxisController fresh(rd, 8);
  fresh.prime(0.02);
  EXPECT_EQ(ctrl.ddob().estimate(), 0.0);
  for (std::size_t k = 0; k < 100; ++k) {
    const double r = 0.02 + 1e-6 * static_cast<double>(k);
    ASSERT_EQ(ctrl.step(r, 0.02, 0.0), fresh.step(r, 0.02, 0.0)) << k;
  }
}

// Largest cycle-to-cycle command change around a switch of alpha at cycle 1000 while the axis
// follows a sine, blending over `blend` cycles; `before` gets the largest change of normal cycles.
double switchStep(const std::string& case_name, std::size_t blend, double* before) {
  const CellDesign d1 = test::paperCase(case_name);
  CaseSpec spec = test::paperConfig().caseSpec(case_name);
  spec.alpha = Polynomial({3.0e-5});
  const CellDesign d2 = designCell(test::paperConfig().machine, spec);
  AxisController ctrl(runtimeDesign(d1.axes[0]), 8);
  LinearAxis axis(test::paperConfig().machine.plants[0]);
  ctrl.prime(0.0);
  double last = 0.0;
  double after = 0.0;
  *before = 0.0;
  for (std::size_t k = 0; k < 2000; ++k) {
    if (k == 1000) {
      AxisBlocks next = makeAxisBlocks(runtimeDesign(d2.axes[0]), 8);
      ctrl.adopt(next, blend);
    }
    const double t = 1e-3 * static_cast<double>(k + 8);
    const double r = 0.01 * (1.0 - std::cos(20.0 * t));  // from rest
    const double e = ctrl.step(r, axis.position(), axis.velocityPerSample());
    const double change = std::abs(e - last);
    if (k >= 500 && k < 1000) *before = std::max(*before, change);
    if (k >= 1000 && k < 1100) after = std::max(after, change);
    last = e;
    axis.apply(e);
  }
  return after;
}

TEST(AxisController, DesignSwitchIsBumpless) {
  for (const char* c : {"v", "vi"}) {
    SCOPED_TRACE(c);
    double before = 0.0;
    const double blended = switchStep(c, 50, &before);
    EXPECT_LT(blended, 1.5 * before)
        << "switching changes the command no faster than normal cycles";
    const double abrupt = switchStep(c, 0, &before);
    EXPECT_GT(abrupt, 3.0 * before) << "without the blend the gain change steps the command";
  }
}

TEST(LinearAxis, IsThePositionPlant) {
  const TransferFunction& vx = test::paperConfig().machine.plants[0];
  LinearAxis axis(vx);
  const std::vector<double> e = randomSignal(500, 11, 1e-5);
  std::vector<double> a;
  for (double x : e) {
    axis.apply(x);
    a.push_back(axis.position());
  }
  // a(k + 1) = P e(k): P · e shifted by one sample.
  const std::vector<double> p = positionPlant(vx).simulate(e);
  for (std::size_t k = 0; k + 1 < e.size(); ++k) ASSERT_NEAR(a[k], p[k + 1], 1e-18) << k;
  EXPECT_THROW(LinearAxis(TransferFunction({0.5, 0.1}, {1.0, -0.5}, 1e-3)), DesignError);
}

}  // namespace
}  // namespace pmfbc_motion
