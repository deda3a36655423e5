#include <gtest/gtest.h>

#include "pmfbc_motion/design/balanced_truncation.hpp"
#include "pmfbc_motion/design/design_error.hpp"
#include "pmfbc_motion/design/frequency_response.hpp"
#include "test_support.hpp"

namespace pmfbc_motion {
namespace {

FrequencyResponse response(const TransferFunction& tf) {
  return [tf](double w) { return tf.at(w); };
}

// Sec. 2.2: reducing eq. (5)-(6) from 5th to 3rd order by balanced truncation gives eq. (7)-(8):
// the denominators within 5e-4; with the DC gain kept (see balanced_truncation.hpp) the frequency
// response within 1.5 % up to 1000 rad/s. Plain truncation is 0.7 % (X) and 2.7 % (Y) off: its
// Y model has a 2.7 % higher DC gain than eq. (6) and eq. (8).
TEST(BalancedTruncation, ReducesThePaperPlantsToEq7And8) {
  const MachineModel& m = test::paperConfig().machine;
  const std::vector<double> w = logSpace(1.0, 1000.0, 400);
  for (std::size_t i = 0; i < m.plants.size(); ++i) {
    SCOPED_TRACE(m.axis_names[i]);
    const TransferFunction plain = balancedTruncation(m.plants[i], 3).model.normalized();
    const TransferFunction red = balancedTruncation(m.plants[i], 3, true).model.normalized();
    ASSERT_EQ(red.den().degree(), 3u);
    EXPECT_EQ(red.num()[0], 0.0) << "the delay of the velocity loop is kept";
    for (std::size_t k = 0; k <= 3; ++k) {
      EXPECT_NEAR(red.den()[k], m.nominal[i].den()[k], 5e-4);
      EXPECT_EQ(red.den()[k], plain.den()[k]) << "DC matching scales the numerator only";
    }
    EXPECT_NEAR(red.dcGain(), m.plants[i].dcGain(), 1e-12);
    EXPECT_LT(maxRelativeDifference(response(red), response(m.nominal[i]), w), 0.015);
    EXPECT_LT(maxRelativeDifference(response(plain), response(m.nominal[i]), w), 0.03);
  }
  // Fig. 5 (X axis): the reduced model follows the 5th-order plant up to 1000 rad/s.
  const TransferFunction rx = balancedTruncation(m.plants[0], 3, true).model;
  EXPECT_LT(maxRelativeDifference(response(rx), response(m.plants[0]), w), 0.05);
}

TEST(BalancedTruncation, ErrorBoundHoldsAndHankelValuesDescend) {
  const TransferFunction& vx = test::paperConfig().machine.plants[0];
  const std::vector<double> s = hankelSingularValues(vx);
  ASSERT_EQ(s.size(), 5u);
  for (std::size_t i = 1; i < s.size(); ++i) EXPECT_GE(s[i - 1], s[i]);
  for (std::size_t order = 1; order <= 4; ++order) {
    const ReducedModel r = balancedTruncation(vx, order);
    double worst = 0.0;
    for (double w = 0.0; w < M_PI / 1e-3; w += 5.0)
      worst = std::max(worst, std::abs(r.model.at(w) - vx.at(w)));
    EXPECT_LE(worst, r.error_bound * (1.0 + 1e-9)) << "order " << order;
    EXPECT_GT(worst, 0.0);
  }
  const ReducedModel full = balancedTruncation(vx, 5);
  for (double w = 1.0; w < 3000.0; w *= 1.5)
    EXPECT_LT(std::abs(full.model.at(w) - vx.at(w)), 1e-12);
}

TEST(BalancedTruncation, OrderFromAnErrorBound) {
  const TransferFunction& vx = test::paperConfig().machine.plants[0];
  const std::vector<double> s = hankelSingularValues(vx);
  const double bound3 = 2.0 * (s[3] + s[4]);
  const ReducedModel r = balancedTruncationToBound(vx, bound3 * 1.0001);
  EXPECT_EQ(r.model.den().trimmed().degree(), 3u);
  EXPECT_LE(r.error_bound, bound3 * 1.0001);
  EXPECT_EQ(balancedTruncationToBound(vx, bound3 * 0.999).model.den().trimmed().degree(), 4u);
}

TEST(BalancedTruncation, RejectsUnstableSystemsAndBadOrders) {
  const TransferFunction unstable({0.0, 1.0}, {1.0, -1.5}, 1e-3);
  EXPECT_THROW(balancedTruncation(unstable, 1), DesignError);
  const TransferFunction& vx = test::paperConfig().machine.plants[0];
  EXPECT_THROW(balancedTruncation(vx, 0), DesignError);
  EXPECT_THROW(balancedTruncation(vx, 6), DesignError);
}

}  // namespace
}  // namespace pmfbc_motion
