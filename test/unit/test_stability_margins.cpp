// Stability margins (design/stability_margins.hpp): against the closed form of a delayed
// integrator, against the roots of the closed loop with the loop gain raised by the gain margin
// (feedback alone and with the DDOB, on the paper's designs), and PMFBC's matched margins.
#include <gtest/gtest.h>

#include <cmath>

#include "pmfbc_motion/design/design_error.hpp"
#include "pmfbc_motion/design/pmfbc_designer.hpp"
#include "pmfbc_motion/design/stability_margins.hpp"
#include "test_support.hpp"

namespace pmfbc_motion {
namespace {

constexpr double kPi = 3.14159265358979323846;

// L = k z^-1 / (1 - z^-1) = k / (z - 1): |L| = k / (2 sin(theta/2)), arg L = -(theta/2 + 90 deg),
// so the gain crossover is at theta = 2 asin(k/2) with a phase margin of 90 deg - theta/2, and the
// phase reaches -180 deg at the Nyquist frequency, where |L| = k/2.
TEST(StabilityMargins, DelayedIntegratorInClosedForm) {
  const double ts = 0.001;
  for (double k : {0.1, 0.5, 1.0, 1.5}) {
    const TransferFunction l({0.0, k}, {1.0, -1.0}, ts);
    const StabilityMargins m = loopMargins([&](double w) { return l.at(w); }, ts);
    const double theta = 2.0 * std::asin(k / 2.0);
    EXPECT_NEAR(m.gain_crossover, theta / ts, 1e-6 * theta / ts) << "k " << k;
    EXPECT_NEAR(m.phase_margin_deg, 90.0 - theta / 2.0 * 180.0 / kPi, 1e-6) << "k " << k;
    EXPECT_NEAR(m.gain_margin_db, -20.0 * std::log10(k / 2.0), 1e-9) << "k " << k;
    EXPECT_NEAR(m.phase_crossover, kPi / ts, 1e-9) << "k " << k;
    // |1 + k/(z-1)| = |z - 1 + k| / |z - 1|, smallest at the Nyquist frequency: (2 - k) / 2.
    EXPECT_NEAR(m.modulus_margin, (2.0 - k) / 2.0, 1e-6) << "k " << k;
  }
}

TEST(StabilityMargins, NoCrossingsGiveInfiniteMargins) {
  const TransferFunction l({0.2}, {1.0, -0.5}, 0.001);  // |L| <= 0.4, phase above -90 deg
  const StabilityMargins m = loopMargins([&](double w) { return l.at(w); }, 0.001);
  EXPECT_TRUE(std::isinf(m.gain_margin_db));
  EXPECT_TRUE(std::isinf(m.phase_margin_deg));
  EXPECT_TRUE(std::isnan(m.gain_crossover));
  EXPECT_GT(m.modulus_margin, 0.99);
}

TEST(StabilityMargins, BadArgumentsAreRefused) {
  const FrequencyResponse one = [](double) { return Complex(1.0); };
  EXPECT_THROW(loopMargins(one, 0.0), DesignError);
  EXPECT_THROW(loopMargins(one, 0.001, 0.0), DesignError);
  EXPECT_THROW(loopMargins(one, 0.001, 4000.0), DesignError);
  EXPECT_THROW(loopMargins(one, 0.001, 0.01, 1), DesignError);
}

// The largest pole radius of the closed loop of an axis with its loop gain multiplied by g: the
// characteristic polynomial of 1 + g·L, L = (K·P + Q·D_n·V) / (1 - Q·N_n) written out in
// polynomials (K·P = kn / kd, Q = qn / qd, V = vn / vd): kd·vd·(qd - qn·N_n) + g·(kn·qd·vd +
// qn·D_n·vn·kd). Without the DDOB: kd + g·kn.
double closedLoopRadius(const AxisDesign& a, const TransferFunction& v, double g) {
  const TransferFunction kp = a.feedback.series(positionPlant(v));
  Polynomial c;
  if (!a.ddob) {
    c = kp.den() + kp.num() * g;
  } else {
    const DdobDesign& d = *a.ddob;
    const Polynomial& qn = d.q.num();
    const Polynomial& qd = d.q.den();
    c = kp.den() * v.den() * (qd - qn * d.nominal.num()) +
        (kp.num() * qd * v.den() + qn * d.nominal.den() * v.num() * kp.den()) * g;
  }
  double r = 0.0;
  for (const Complex& z : c.trimmed(1e-14).roots()) r = std::max(r, std::abs(z));
  return r;
}

// The gain margin is where the closed loop's poles reach the unit circle: stable with the loop
// gain 3 % below it, unstable 3 % above it. For every PMFBC case of the paper, on the true plants
// (the actual margins).
TEST(StabilityMargins, GainMarginIsWhereTheClosedLoopBecomesUnstable) {
  for (const char* name : {"iii", "iv", "v", "vi"}) {
    const CellDesign d = test::paperCase(name);
    for (std::size_t i = 0; i < d.axes.size(); ++i) {
      const TransferFunction& v = test::paperConfig().machine.plants[i];
      const StabilityMargins m = axisMargins(d.axes[i], v);
      SCOPED_TRACE(std::string("case ") + name + " axis " + d.axes[i].name);
      ASSERT_TRUE(std::isfinite(m.gain_margin_db));
      std::printf(
          "case %-3s %s on the true plant: gain margin %.2f dB at %.0f rad/s, phase margin "
          "%.1f deg at %.1f rad/s, modulus margin %.3f\n",
          name, d.axes[i].name.c_str(), m.gain_margin_db, m.phase_crossover, m.phase_margin_deg,
          m.gain_crossover, m.modulus_margin);
      const double g = std::pow(10.0, m.gain_margin_db / 20.0);
      EXPECT_LT(closedLoopRadius(d.axes[i], v, 1.0), 1.0);
      EXPECT_LT(closedLoopRadius(d.axes[i], v, 0.97 * g), 1.0);
      EXPECT_GT(closedLoopRadius(d.axes[i], v, 1.03 * g), 1.0);
      EXPECT_GT(m.phase_margin_deg, 0.0);
      EXPECT_GT(m.modulus_margin, 0.0);
      EXPECT_LE(m.modulus_margin, 1.0);
    }
  }
}

// PMFBC gives every axis the same loop gain L on the design models, so the same margins.
TEST(StabilityMargins, PmfbcAxesHaveTheSameMarginsOnTheirDesignModels) {
  for (const char* name : {"iii", "iv"}) {
    const CellDesign d = test::paperCase(name);
    const MachineModel& m = test::paperConfig().machine;
    const auto& models = std::string(name) == "iii" ? m.plants : m.nominal;
    const StabilityMargins x = axisMargins(d.axes[0], models[0]);
    const StabilityMargins y = axisMargins(d.axes[1], models[1]);
    EXPECT_NEAR(x.gain_margin_db, y.gain_margin_db, 1e-6) << name;
    EXPECT_NEAR(x.phase_margin_deg, y.phase_margin_deg, 1e-6) << name;
    EXPECT_NEAR(x.modulus_margin, y.modulus_margin, 1e-9) << name;
  }
}

}  // namespace
}  // namespace pmfbc_motion
