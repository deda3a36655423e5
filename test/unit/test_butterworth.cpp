#include <gtest/gtest.h>

#include <cmath>

#include "pmfbc_motion/design/butterworth.hpp"
#include "pmfbc_motion/design/design_error.hpp"

namespace pmfbc_motion {
namespace {

// The bilinear Butterworth satisfies |H|^2 = 1 / (1 + (tan(wT/2) / tan(w_c T/2))^(2n)) exactly.
TEST(Butterworth, MatchesTheBilinearButterworthMagnitude) {
  const double ts = 1e-3;
  for (int order : {1, 2, 3, 5}) {
    for (double wc : {200.0, 500.0, 2000.0}) {
      const TransferFunction h = butterworthLowPass(order, wc, ts);
      EXPECT_DOUBLE_EQ(h.den()[0], 1.0);
      EXPECT_NEAR(h.dcGain(), 1.0, 1e-12);
      EXPECT_TRUE(h.isStable());
      for (double w = 10.0; w < M_PI / ts; w += 137.0) {
        const double ratio = std::tan(w * ts / 2.0) / std::tan(wc * ts / 2.0);
        const double expected = 1.0 / std::sqrt(1.0 + std::pow(ratio, 2.0 * order));
        EXPECT_NEAR(std::abs(h.at(w)), expected, 1e-9) << "order " << order << " wc " << wc;
      }
      EXPECT_NEAR(magnitudeDb(h.at(wc)), -10.0 * std::log10(2.0), 1e-9);
    }
  }
}

// High order at a low w_c T crowds the poles at z = 1, where the direct-form coefficients lose
// digits; the DC gain is still exact in the coefficients.
TEST(Butterworth, IllConditionedCaseKeepsTheDcGain) {
  const TransferFunction h = butterworthLowPass(8, 100.0, 1e-3);
  EXPECT_NEAR(h.dcGain(), 1.0, 1e-12);
  EXPECT_TRUE(h.isStable());
  EXPECT_NEAR(magnitudeDb(h.at(100.0)), -3.0103, 1e-3);
}

TEST(Butterworth, FifthOrderAt500RadPerSecondHasTheZerosAtNyquist) {
  const TransferFunction h = butterworthLowPass(5, 500.0, 1e-3);
  const std::vector<double> binomial = {1, 5, 10, 10, 5, 1};
  for (std::size_t i = 0; i < 6; ++i) EXPECT_NEAR(h.num()[i] / h.num()[0], binomial[i], 1e-12);
}

TEST(Butterworth, RejectsBadOrderAndCutoff) {
  EXPECT_THROW(butterworthLowPass(0, 500.0, 1e-3), DesignError);
  EXPECT_THROW(butterworthLowPass(5, 0.0, 1e-3), DesignError);
  EXPECT_THROW(butterworthLowPass(5, M_PI / 1e-3, 1e-3), DesignError);
  EXPECT_THROW(butterworthLowPass(5, 4000.0, 1e-3), DesignError);
  EXPECT_THROW(butterworthLowPass(5, 500.0, 0.0), DesignError);
}

}  // namespace
}  // namespace pmfbc_motion
