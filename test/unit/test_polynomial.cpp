#include <gtest/gtest.h>

#include <random>

#include "pmfbc_motion/design/design_error.hpp"
#include "pmfbc_motion/design/polynomial.hpp"
#include "pmfbc_motion/design/zero_split.hpp"

namespace pmfbc_motion {
namespace {

TEST(Polynomial, ArithmeticAndConvolution) {
  const Polynomial a({1.0, 2.0});
  const Polynomial b({3.0, 0.0, -1.0});
  EXPECT_EQ((a + b).coefficients(), (std::vector<double>{4.0, 2.0, -1.0}));
  EXPECT_EQ((a - b).coefficients(), (std::vector<double>{-2.0, 2.0, 1.0}));
  EXPECT_EQ((a * b).coefficients(), (std::vector<double>{3.0, 6.0, -1.0, -2.0}));
  EXPECT_EQ((2.0 * a).coefficients(), (std::vector<double>{2.0, 4.0}));
  EXPECT_EQ(Polynomial::delay(2).coefficients(), (std::vector<double>{0.0, 0.0, 1.0}));
  EXPECT_EQ(Polynomial({0.0, 0.0, 1.0, 2.0, 0.0}).delay(), 2u);
  EXPECT_EQ(Polynomial({0.0, 0.0, 1.0, 2.0, 0.0}).degree(), 3u);
  EXPECT_DOUBLE_EQ(b.sum(), 2.0);
}

TEST(Polynomial, EvaluatesOnTheUnitCircle) {
  const Polynomial p({0.5, -1.0, 0.25});
  const double w = 700.0;
  const double ts = 1e-3;
  const Complex zi = std::polar(1.0, -w * ts);
  const Complex expected = 0.5 - zi + 0.25 * zi * zi;
  EXPECT_NEAR(std::abs(p.onUnitCircle(w, ts) - expected), 0.0, 1e-15);
}

TEST(Polynomial, RootsAndFromRootsRoundTrip) {
  const std::vector<Complex> roots = {Complex(0.5, 0.3), Complex(0.5, -0.3), Complex(-1.9, 0.0),
                                      Complex(11.5, 0.0)};
  const Polynomial p = Polynomial::fromRoots(roots);
  EXPECT_DOUBLE_EQ(p[0], 1.0);
  std::vector<Complex> found = p.roots();
  ASSERT_EQ(found.size(), roots.size());
  for (const Complex& r : roots) {
    double best = 1e9;
    for (const Complex& f : found) best = std::min(best, std::abs(f - r));
    EXPECT_LT(best, 1e-10 * std::max(1.0, std::abs(r)));
  }
  // A delay is not a root: z^-2 (1 - 0.5 z^-1) has the single root 0.5.
  const std::vector<Complex> delayed = Polynomial({0.0, 0.0, 1.0, -0.5}).roots();
  ASSERT_EQ(delayed.size(), 1u);
  EXPECT_NEAR(delayed[0].real(), 0.5, 1e-15);
}

TEST(Polynomial, ReflectionIsAllPassAndInvertsRoots) {
  // N^u of eq. (7): b1 z^-1 + b2 z^-2 + b3 z^-3; [N^u]* = b3 + b2 z^-1 + b1 z^-2 (eq. 12).
  const Polynomial nu({0.0, -0.00437948, 0.04225802, 0.09618655});
  const Polynomial star = nu.reflected();
  EXPECT_EQ(star.coefficients(), (std::vector<double>{0.09618655, 0.04225802, -0.00437948}));
  for (double w = 0.0; w < 3141.0; w += 97.0)
    EXPECT_NEAR(std::abs(nu.onUnitCircle(w, 1e-3)) / std::abs(star.onUnitCircle(w, 1e-3)), 1.0,
                1e-12);
  const auto r = nu.roots();
  const auto rs = star.roots();
  ASSERT_EQ(r.size(), rs.size());
  for (const Complex& z : r) {
    double best = 1e9;
    for (const Complex& s : rs) best = std::min(best, std::abs(s - 1.0 / z));
    EXPECT_LT(best, 1e-10);
  }
}

TEST(Polynomial, ExactDivisionAndRemainder) {
  const Polynomial a({1.0, -0.3});
  const Polynomial b({2.0, 1.0, 0.5});
  double rem = 1.0;
  const Polynomial q = (a * b).dividedBy(a, &rem);
  EXPECT_LT(rem, 1e-15);
  for (std::size_t i = 0; i < 3; ++i) EXPECT_NEAR(q[i], b[i], 1e-15);
  (a * b + Polynomial({0.0, 0.0, 0.0, 1.0})).dividedBy(a, &rem);
  EXPECT_GT(rem, 0.1);
  EXPECT_THROW(b.dividedBy(Polynomial({0.0, 1.0})), DesignError);
}

TEST(ZeroSplit, UnacceptablePartIsMonicAndAcceptableCarriesTheGain) {
  // 0.3 z^-1 (1 - 0.5 z^-1)(1 + 1.9 z^-1)(1 - 0.85 z^-1): zeros 0.5 (acceptable), -1.9 and 0.85.
  const Polynomial b = Polynomial({0.0, 0.3}) * Polynomial({1.0, -0.5}) * Polynomial({1.0, 1.9}) *
                       Polynomial({1.0, -0.85});
  const ZeroSplit s = splitZeros(b, 0.8);
  EXPECT_EQ(s.delay, 1u);
  EXPECT_EQ(s.acceptable_zeros.size(), 1u);
  EXPECT_EQ(s.unacceptable_zeros.size(), 2u);
  EXPECT_DOUBLE_EQ(s.unacceptable[0], 1.0);
  EXPECT_NEAR(s.acceptable[0], 0.3, 1e-15);
  EXPECT_NEAR(s.acceptable[1], -0.15, 1e-14);
  const Polynomial back = Polynomial::delay(s.delay) * s.acceptable * s.unacceptable;
  for (std::size_t i = 0; i < b.size(); ++i) EXPECT_NEAR(back[i], b[i], 1e-14);
  // With radius 0.9 the zero at 0.85 becomes acceptable.
  EXPECT_EQ(splitZeros(b, 0.9).acceptable_zeros.size(), 2u);
}

TEST(ZeroSplit, AllUnacceptableGivesBOverB0Exactly) {
  const Polynomial b({-0.00437948, 0.04225802, 0.09618655});
  const ZeroSplit s = splitZeros(b, 0.8);
  ASSERT_EQ(s.acceptable.size(), 1u);
  EXPECT_EQ(s.acceptable[0], -0.00437948);
  for (std::size_t i = 0; i < 3; ++i) EXPECT_EQ(s.unacceptable[i], b[i] / -0.00437948);
}

TEST(ZeroSplit, RejectsBadInput) {
  EXPECT_THROW(splitZeros(Polynomial(), 0.8), DesignError);
  EXPECT_THROW(splitZeros(Polynomial({0.0, 0.0}), 0.8), DesignError);
  EXPECT_THROW(splitZeros(Polynomial({1.0, std::nan("")}), 0.8), DesignError);
  EXPECT_THROW(splitZeros(Polynomial({1.0, 0.5}), 0.0), DesignError);
  EXPECT_THROW(splitZeros(Polynomial({1.0, 0.5}), std::numeric_limits<double>::infinity()),
               DesignError);
}

}  // namespace
}  // namespace pmfbc_motion
