// The controllers of Yeh & Hsu (2004) from config/dyna1007.yaml, against the printed coefficients.
#include <gtest/gtest.h>

#include "pmfbc_motion/design/baseline_designer.hpp"
#include "pmfbc_motion/design/frequency_response.hpp"
#include "pmfbc_motion/design/pmfbc_designer.hpp"
#include "test_support.hpp"

namespace pmfbc_motion {
namespace {

using test::agreesToDigits;
using test::paperCase;
using test::withinRelative;

void expectCoefficients(const Polynomial& p, const std::vector<double>& printed, int digits) {
  ASSERT_EQ(p.size(), printed.size());
  for (std::size_t i = 0; i < printed.size(); ++i)
    EXPECT_TRUE(agreesToDigits(p[i], printed[i], digits)) << "coefficient z^-" << i;
}

// Case (iv), Sec. 2.2: every printed digit (the denominator of K_px, lost in the text, is
// -0.00437948, the leading numerator coefficient of eq. 7).
TEST(PaperDesigns, CaseIvControllersToEveryPrintedDigit) {
  const CellDesign d = paperCase("iv");
  ASSERT_EQ(d.axes.size(), 2u);
  expectCoefficients(d.axes[0].feedback.num(),
                     {2.2e-5, -7.0594e-4, -8.4038e-4, 1.1262e-3, -2.1513e-4, 2.8438e-4}, 4);
  expectCoefficients(d.axes[0].feedback.den(), {-0.00437948}, 6);
  expectCoefficients(d.axes[1].feedback.num(),
                     {2.2e-5, -2.3061e-4, -3.0718e-4, 4.1259e-4, 1.3881e-5, -1.5652e-5}, 4);
  expectCoefficients(d.axes[1].feedback.den(), {-1.4112e-3}, 4);
  // To the last printed (5th) digit: the paper truncates rather than rounds, so each computed value
  // is within one unit of that digit (e.g. -8.40389e-4 printed as -8.4038e-4).
  const std::vector<std::vector<double>> printed = {
      {2.2e-5, -7.0594e-4, -8.4038e-4, 1.1262e-3, -2.1513e-4, 2.8438e-4},
      {2.2e-5, -2.3061e-4, -3.0718e-4, 4.1259e-4, 1.3881e-5, -1.5652e-5}};
  for (std::size_t a = 0; a < 2; ++a) {
    for (std::size_t i = 0; i < printed[a].size(); ++i) {
      const double unit = std::pow(10.0, std::floor(std::log10(std::abs(printed[a][i]))) - 4);
      EXPECT_LT(std::abs(d.axes[a].feedback.num()[i] - printed[a][i]), unit)
          << d.axes[a].name << " z^-" << i;
    }
  }
}

// Case (iii) was computed from plant coefficients with more digits than printed: ~1-3 %. The
// printed z^-3 coefficient of K_px, 1.666e-4, does not follow from the printed plant (about 3.7e-4
// does).
TEST(PaperDesigns, CaseIiiControllersWithinThreePercent) {
  const CellDesign d = paperCase("iii");
  const Polynomial& nx = d.axes[0].feedback.num();
  const std::vector<double> px = {2.2e-5,  -6.742e-4, -1.383e-3, 1.666e-4,
                                  5.88e-4, 3.323e-4,  1.666e-4,  -3.301e-5};
  ASSERT_EQ(nx.size(), px.size());
  for (std::size_t i = 0; i < px.size(); ++i) {
    if (i == 3) {
      EXPECT_TRUE(withinRelative(nx[i], 3.7e-4, 0.03)) << "the misprinted z^-3 term";
      EXPECT_FALSE(withinRelative(nx[i], px[i], 0.5)) << "the misprint is still a misprint";
      continue;
    }
    EXPECT_TRUE(withinRelative(nx[i], px[i], 0.03)) << "K_px z^-" << i;
  }
  ASSERT_EQ(d.axes[0].feedback.den().size(), 1u) << "all three zeros of V_x are unacceptable";
  EXPECT_TRUE(withinRelative(d.axes[0].feedback.den()[0], -5.612e-3, 0.03));

  const Polynomial& ny = d.axes[1].feedback.num();
  const std::vector<double> py = {2.2e-5,   -1.702e-4, -4.45e-4,  -1.886e-4, 2.976e-4,
                                  2.441e-4, 8.421e-5,  -4.021e-5, -5.840e-5};
  ASSERT_EQ(ny.size(), py.size());
  for (std::size_t i = 0; i < py.size(); ++i)
    EXPECT_TRUE(withinRelative(ny[i], py[i], 0.03)) << "K_py z^-" << i;
  const Polynomial& dy = d.axes[1].feedback.den();
  ASSERT_EQ(dy.size(), 2u) << "one zero of V_y (about -0.55) is acceptable";
  EXPECT_TRUE(withinRelative(dy[0], -1.486e-3, 0.03));
  EXPECT_TRUE(withinRelative(dy[1], -8.904e-4, 0.03));
}

// Case (v): Q_x, Q_y of Sec. 3.2 to 6 significant digits. The printed denominators carry rounding
// noise of a few 1e-7 (printed Q_x den is not divisible by [N^u]* to better than 3.5e-7), so the
// check is relative, 5e-6: a half unit of the 6th digit for a leading digit of 1. The computed
// values agree to <= 1.4e-6 relative; 0.00883831 (Q_x z^-7) reads 0.00883830 at 6 digits.
TEST(PaperDesigns, CaseVQFiltersToSixSignificantDigits) {
  const CellDesign d = paperCase("v");
  const std::vector<std::vector<double>> num = {
      {0.00497194, 0.024859747, 0.04971949, 0.04971949, 0.02485974, 0.004971949},
      {0.00511975, 0.02559877, 0.05119755, 0.05119755, 0.02559877, 0.00511975}};
  const std::vector<std::vector<double>> den = {
      {1, -2.94719898, 3.23989221, -1.20983151, -0.4541163, 0.52748002, -0.14373367, 0.00883831},
      {1, -2.91517429, 3.16186245, -1.1599981, -0.41974012, 0.46329684, -0.11089379, 0.00293275}};
  for (std::size_t a = 0; a < 2; ++a) {
    SCOPED_TRACE(d.axes[a].name);
    ASSERT_TRUE(d.axes[a].ddob.has_value());
    const TransferFunction& q = d.axes[a].ddob->q;
    ASSERT_EQ(q.num().size(), num[a].size());
    ASSERT_EQ(q.den().size(), den[a].size());
    for (std::size_t i = 0; i < num[a].size(); ++i)
      EXPECT_TRUE(withinRelative(q.num()[i], num[a][i], 5e-6)) << "q_num z^-" << i;
    for (std::size_t i = 0; i < den[a].size(); ++i)
      EXPECT_TRUE(withinRelative(q.den()[i], den[a][i], 5e-6)) << "q_den z^-" << i;
    // N^a = 1: both zeros of each reduced model are unacceptable, and Q·N_n(1) = 1.
    EXPECT_TRUE(d.axes[a].ddob->split.acceptable_zeros.empty());
    EXPECT_NEAR((q.at(0.0) * d.axes[a].ddob->nominal.num().sum()).real(), 1.0, 1e-12);
    ASSERT_TRUE(d.axes[a].lemma31.has_value());
    EXPECT_TRUE(d.axes[a].lemma31->stable) << d.axes[a].lemma31->reason;
  }
  // Fig. 9: |Q N_n| is the 500 rad/s Butterworth, -3 dB at 500 rad/s.
  const AxisDesign& x = d.axes[0];
  EXPECT_NEAR(magnitudeDb(x.ddob->q.at(500.0) * x.ddob->nominal.num().onUnitCircle(500.0, 1e-3)),
              -3.0103, 1e-3);
}

TEST(PaperDesigns, CaseIiMatchesTheDcGainOfCaseI) {
  const CellDesign d = paperCase("ii");
  EXPECT_DOUBLE_EQ(d.axes[0].feedback.num()[0], 0.07);
  EXPECT_TRUE(agreesToDigits(d.axes[1].feedback.num()[0], 0.0694, 3));
  // Same velocity constant K_i V_i(1): the loops agree at low frequency but not at high frequency.
  const MachineModel& m = test::paperConfig().machine;
  EXPECT_NEAR(0.07 * m.plants[0].dcGain(), d.axes[1].feedback.num()[0] * m.plants[1].dcGain(),
              1e-15);
  EXPECT_LT(std::abs(d.axes[0].closed_loop.at(5.0) - d.axes[1].closed_loop.at(5.0)), 1e-3);
  EXPECT_GT(std::abs(d.axes[0].closed_loop.at(300.0) - d.axes[1].closed_loop.at(300.0)), 1e-2);
}

TEST(PaperDesigns, CaseIIsMismatched) {
  const CellDesign d = paperCase("i");
  EXPECT_FALSE(d.matched);
  EXPECT_DOUBLE_EQ(d.axes[0].feedback.num()[0], 0.07);
  EXPECT_DOUBLE_EQ(d.axes[1].feedback.num()[0], 0.1);
  EXPECT_GT(std::abs(d.axes[0].closed_loop.at(30.0) - d.axes[1].closed_loop.at(30.0)), 1e-2);
}

// Cases (iii)-(vi): every axis's loop K_i P_i / (1 + K_i P_i), evaluated without using the design's
// T, is the same on the design model.
TEST(PaperDesigns, PmfbcCasesMatchEveryAxisOnTheDesignModel) {
  const MachineModel& m = test::paperConfig().machine;
  for (const std::string name : {"iii", "iv", "v", "vi"}) {
    SCOPED_TRACE(name);
    const CellDesign d = paperCase(name);
    EXPECT_TRUE(d.matched);
    const std::vector<TransferFunction>& model = name == "iii" ? m.plants : m.nominal;
    for (double w : logSpace(1.0, 3000.0, 200)) {
      const Complex l0 = d.axes[0].feedback.at(w) * positionPlant(model[0]).at(w);
      const Complex l1 = d.axes[1].feedback.at(w) * positionPlant(model[1]).at(w);
      EXPECT_LT(std::abs(l0 / (1.0 + l0) - l1 / (1.0 + l1)), 1e-9) << "w = " << w;
      EXPECT_LT(std::abs(l0 / (1.0 + l0) - d.axes[0].closed_loop.at(w)), 1e-9);
    }
    EXPECT_NEAR(d.axes[0].closed_loop.dcGain(), 1.0, 1e-12);
  }
}

// Fig. 6: on the true 5th-order plants the reduced-model PMFBC loops stay virtually matched up to
// about 1000 rad/s: their largest difference |T_x - T_y| is a quarter of the matched-DC-gain
// design's and a fifteenth of the mismatched design's.
double trueLoopMismatch(const std::string& name) {
  const MachineModel& m = test::paperConfig().machine;
  const CellDesign d = paperCase(name);
  const TransferFunction tx = closedPositionLoop(d.axes[0].feedback, m.plants[0]);
  const TransferFunction ty = closedPositionLoop(d.axes[1].feedback, m.plants[1]);
  double worst = 0.0;
  for (double w : logSpace(1.0, 1000.0, 400))
    worst = std::max(worst, std::abs(tx.at(w) - ty.at(w)));
  return worst;
}

TEST(PaperDesigns, CaseIvIsVirtuallyMatchedOnTheTruePlants) {
  const double iv = trueLoopMismatch("iv");
  EXPECT_LT(iv, 0.03);
  EXPECT_LT(iv, trueLoopMismatch("ii") / 4.0);
  EXPECT_LT(iv, trueLoopMismatch("i") / 15.0);
  EXPECT_LT(trueLoopMismatch("iii"), 1e-12) << "case iii designs on the true plants";
}

// Case (vi), Fig. 11: the optimal ZPETC keeps |F·T| within 0.5 dB of unity past 785 rad/s, the
// plain ZPETC only to ~425 rad/s; F·T has zero phase and DC gain exactly 1.
TEST(PaperDesigns, CaseViFeedforwardUnityGainRegion) {
  const CellDesign d = paperCase("vi");
  for (const AxisDesign& a : d.axes) {
    SCOPED_TRACE(a.name);
    ASSERT_TRUE(a.zpetc.has_value());
    const auto ft = [&a](double w) { return a.zpetc->at(w) * a.closed_loop.at(w); };
    EXPECT_GE(unityGainBand(ft, 0.5, 3000.0), 785.0);
    EXPECT_NEAR(ft(0.0).real(), 1.0, 1e-12);
    for (double w : logSpace(1.0, 3000.0, 200)) EXPECT_LT(std::abs(std::arg(ft(w))), 1e-9);
    ZpetcOptions plain;
    const ZpetcDesign z = designZpetc(a.closed_loop, plain);
    const auto ft0 = [&](double w) { return z.at(w) * a.closed_loop.at(w); };
    const double band0 = unityGainBand(ft0, 0.5, 3000.0);
    EXPECT_GT(band0, 400.0);
    EXPECT_LT(band0, 450.0);
    EXPECT_EQ(z.preview, 5u) << "d = 1 plus the 4 unacceptable zeros of T";
    EXPECT_EQ(a.zpetc->preview, 5u + a.zpetc->symmetric.size() - 1);
  }
}

}  // namespace
}  // namespace pmfbc_motion
