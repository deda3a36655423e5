#include <gtest/gtest.h>

#include <random>

#include "pmfbc_motion/design/design_error.hpp"
#include "pmfbc_motion/design/state_space.hpp"
#include "pmfbc_motion/design/transfer_function.hpp"

namespace pmfbc_motion {
namespace {

const TransferFunction kVx({0.0, -0.0056, 0.0421, 0.1213, 0.0922},
                           {1.0, -0.1087, -0.3286, -0.1708, -0.1256, 0.0228}, 1e-3);  // eq. (5)

TEST(TransferFunction, CombinationsMatchPointwiseAlgebra) {
  const TransferFunction k({0.3, -0.1}, {1.0, -0.5}, 1e-3);
  for (double w : {1.0, 50.0, 400.0, 2500.0}) {
    const Complex a = kVx.at(w);
    const Complex b = k.at(w);
    EXPECT_LT(std::abs(kVx.series(k).at(w) - a * b), 1e-14);
    EXPECT_LT(std::abs(kVx.parallel(k).at(w) - (a + b)), 1e-14);
    EXPECT_LT(std::abs(kVx.feedback().at(w) - a / (1.0 + a)), 1e-14);
  }
  EXPECT_NEAR(kVx.dcGain(), 0.25 / 0.2891, 1e-14);
  EXPECT_TRUE(kVx.isStable());
  EXPECT_FALSE(TransferFunction({1.0}, {1.0, -1.2}, 1e-3).isStable());
  EXPECT_THROW(kVx.series(TransferFunction({1.0}, {1.0}, 2e-3)), DesignError);
}

TEST(TransferFunction, RejectsBadCoefficients) {
  EXPECT_THROW(TransferFunction({}, {1.0}, 1e-3), DesignError);
  EXPECT_THROW(TransferFunction({1.0}, {0.0, 1.0}, 1e-3), DesignError);
  EXPECT_THROW(TransferFunction({1.0}, {1.0, std::nan("")}, 1e-3), DesignError);
  EXPECT_THROW(TransferFunction({1.0}, {1.0}, 0.0), DesignError);
  EXPECT_THROW(TransferFunction({1.0}, {1.0}, -1e-3), DesignError);
}

TEST(TransferFunction, SimulationMatchesTheDifferenceEquation) {
  std::mt19937 rng(7);
  std::normal_distribution<double> noise;
  std::vector<double> u(200);
  for (double& x : u) x = noise(rng);
  const std::vector<double> y = kVx.simulate(u);
  for (std::size_t k = 5; k < u.size(); ++k) {
    double expected = 0.0;
    for (std::size_t i = 0; i < 5; ++i) expected += kVx.num()[i] * u[k - i];
    for (std::size_t i = 1; i < 6; ++i) expected -= kVx.den()[i] * y[k - i];
    EXPECT_NEAR(y[k], expected, 1e-14);
  }
}

TEST(StateSpace, RoundTripKeepsTheFrequencyResponse) {
  const TransferFunction h({0.2, -0.1, 0.05}, {2.0, -0.4, 0.1, 0.02}, 1e-3);
  const StateSpace ss = toStateSpace(h);
  EXPECT_EQ(ss.order(), 3);
  const TransferFunction back = toTransferFunction(ss);
  for (double w = 1.0; w < 3000.0; w *= 1.7) EXPECT_LT(std::abs(back.at(w) - h.at(w)), 1e-13);
  const StateSpace sv = toStateSpace(kVx);
  std::vector<double> u(100, 0.0);
  u[0] = 1.0;
  const std::vector<double> y = kVx.simulate(u);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(sv.order());
  for (std::size_t k = 0; k < u.size(); ++k) {
    EXPECT_NEAR(sv.c.dot(x) + sv.d * u[k], y[k], 1e-14);
    x = sv.a * x + sv.b * u[k];
  }
}

TEST(StateSpace, DiscreteLyapunovSolutionSatisfiesTheEquation) {
  const StateSpace ss = toStateSpace(kVx);
  const Eigen::MatrixXd q = ss.b * ss.b.transpose();
  const Eigen::MatrixXd x = solveDiscreteLyapunov(ss.a, q);
  EXPECT_LT((ss.a * x * ss.a.transpose() - x + q).norm(), 1e-12);
  Eigen::MatrixXd unstable = Eigen::MatrixXd::Identity(2, 2);
  EXPECT_THROW(solveDiscreteLyapunov(unstable, unstable), DesignError);
}

}  // namespace
}  // namespace pmfbc_motion
