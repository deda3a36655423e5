// Seeded random 3-axis cells with nonminimum-phase plants: the design guarantees hold for any
// plants, not only the paper's.
#include <gtest/gtest.h>

#include "pmfbc_motion/design/cell_designer.hpp"
#include "pmfbc_motion/design/design_error.hpp"
#include "pmfbc_motion/design/frequency_response.hpp"
#include "random_plants.hpp"

namespace pmfbc_motion {
namespace {

constexpr double kTs = 1e-3;

// A cell of three random axes with an alpha that makes the matched loop stable.
CellDesign randomCell(std::mt19937& rng, MachineModel& m) {
  m = MachineModel{};
  m.sample_time = kTs;
  for (const char* name : {"x", "y", "z"}) {
    m.axis_names.push_back(name);
    m.plants.push_back(test::randomVelocityLoop(rng, 3 + rng() % 4, kTs));
  }
  m.nominal = m.plants;
  CaseSpec spec;
  spec.name = "random";
  spec.ddob = DdobOptions{5, 500.0};
  spec.zpetc = ZpetcOptions{2, 500.0, 400, 0.8};
  // alpha = g / prod B^u(1): a loop gain g per sample at low frequency, halved until stable.
  Polynomial bu({1.0});
  for (const TransferFunction& v : m.plants) bu *= splitZeros(v.num(), 0.8).unacceptable;
  for (double g = 0.05; g > 1e-6; g /= 2.0) {
    spec.alpha = Polynomial({g / bu.sum()});
    try {
      return designCell(m, spec);
    } catch (const DesignError&) {
    }
  }
  throw DesignError("no stable alpha found");
}

TEST(RandomDesigns, EveryGuaranteeHoldsOnSeededRandomCells) {
  std::mt19937 rng(20041789);
  // Up to 3000 rad/s (0.95 Nyquist): closer to Nyquist the LPF's five zeros at z = -1 leave
  // |LPF| < 1e-8, and its expanded coefficients evaluate with 1e-8 relative rounding there.
  const std::vector<double> w = logSpace(1.0, 3000.0, 200);
  for (int trial = 0; trial < 40; ++trial) {
    SCOPED_TRACE("trial " + std::to_string(trial));
    MachineModel m;
    const CellDesign d = randomCell(rng, m);
    ASSERT_EQ(d.axes.size(), 3u);
    for (const TransferFunction& v : m.plants) {
      bool nonminimum_phase = false;
      for (const Complex& z : v.zeros()) nonminimum_phase |= std::abs(z) > 1.0;
      EXPECT_TRUE(nonminimum_phase);
    }
    for (double wi : w) {
      // Every axis's closed loop from its own K_i and P_i, identical to 1e-9.
      Complex t[3];
      for (std::size_t i = 0; i < 3; ++i) {
        const Complex l =
            d.axes[i].feedback.at(wi) * m.plants[i].at(wi) / (1.0 - std::polar(1.0, -wi * kTs));
        t[i] = l / (1.0 + l);
      }
      EXPECT_LT(std::abs(t[1] - t[0]), 1e-9) << "w = " << wi;
      EXPECT_LT(std::abs(t[2] - t[0]), 1e-9) << "w = " << wi;
      for (std::size_t i = 0; i < 3; ++i) {
        const AxisDesign& a = d.axes[i];
        // F·T has zero phase.
        const Complex ft = a.zpetc->at(wi) * t[i];
        EXPECT_LT(std::abs(std::arg(ft)), 1e-9) << "axis " << a.name << " w = " << wi;
        // |Q N_n| = |LPF|: the reflected factor is all-pass.
        const double qn = std::abs(a.ddob->q.at(wi) * a.ddob->nominal.num().onUnitCircle(wi, kTs));
        const double lpf = std::abs(a.ddob->lpf.at(wi));
        EXPECT_NEAR(qn / lpf, 1.0, 1e-9) << "axis " << a.name << " w = " << wi;
      }
    }
    for (const AxisDesign& a : d.axes) {
      EXPECT_NEAR((a.zpetc->at(0.0) * a.closed_loop.at(0.0)).real(), 1.0, 1e-12);
      EXPECT_TRUE(a.ddob->q.isStable());
      EXPECT_TRUE(a.feedback.isStable()) << "K_i cancels only acceptable zeros";
      ASSERT_TRUE(a.lemma31.has_value());
      EXPECT_TRUE(a.lemma31->stable) << "nominal == plant: R = 0";
    }
  }
}

}  // namespace
}  // namespace pmfbc_motion
