// Cancelling near pole-zero pairs (design/minimal_realization.hpp): real and complex pairs within
// the tolerance go, the rest of the model (roots, delay, DC gain) stays.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "pmfbc_motion/design/design_error.hpp"
#include "pmfbc_motion/design/minimal_realization.hpp"

namespace pmfbc_motion {
namespace {

constexpr double kTs = 1e-3;

std::vector<Complex> pair(double re, double im) {
  return {{re, im}, {re, -im}};
}

void expectRoots(std::vector<Complex> got, std::vector<Complex> want) {
  ASSERT_EQ(got.size(), want.size());
  const auto byValue = [](Complex a, Complex b) {
    return a.real() != b.real() ? a.real() < b.real() : a.imag() < b.imag();
  };
  std::sort(got.begin(), got.end(), byValue);
  std::sort(want.begin(), want.end(), byValue);
  for (std::size_t i = 0; i < got.size(); ++i) EXPECT_LT(std::abs(got[i] - want[i]), 1e-9) << i;
}

TEST(MinimalRealization, NearPairsGoTheRestStays) {
  // Poles 0.5, 0.9 and -0.2 +- 0.87j; zeros 3 (kept), 0.91 (next to 0.9), -0.22 +- 0.85j (next to
  // the complex pair), after a delay of one sample.
  std::vector<Complex> poles = pair(-0.2, 0.87);
  poles.push_back(0.5);
  poles.push_back(0.9);
  std::vector<Complex> zeros = pair(-0.22, 0.85);
  zeros.push_back(3.0);
  zeros.push_back(0.91);
  const TransferFunction tf(Polynomial::delay(1) * Polynomial::fromRoots(zeros) * 0.02,
                            Polynomial::fromRoots(poles), kTs);
  const MinimalRealization r = cancelNearPoleZeroPairs(tf, 0.05);
  EXPECT_EQ(r.cancelled, 2u);
  expectRoots(r.model.zeros(), {3.0});
  expectRoots(r.model.poles(), {0.5});
  EXPECT_EQ(r.model.num().delay(), 1u);
  EXPECT_NEAR(r.model.dcGain(), tf.dcGain(), 1e-12 * std::abs(tf.dcGain()));
  // Tighter: only the real pair (0.01 apart; the complex one is 0.028 apart).
  const MinimalRealization tight = cancelNearPoleZeroPairs(tf, 0.02);
  EXPECT_EQ(tight.cancelled, 1u);
  expectRoots(tight.model.poles(), {pair(-0.2, 0.87)[0], pair(-0.2, 0.87)[1], 0.5});
  // Zero tolerance: the model unchanged.
  const MinimalRealization none = cancelNearPoleZeroPairs(tf, 0.0);
  EXPECT_EQ(none.cancelled, 0u);
  EXPECT_EQ(none.model.num().coefficients(), tf.num().coefficients());
  EXPECT_THROW(cancelNearPoleZeroPairs(tf, -1.0), DesignError);
}

TEST(MinimalRealization, ARealZeroDoesNotCancelOneOfAComplexPair) {
  const TransferFunction tf(Polynomial::delay(1) * Polynomial::fromRoots({0.9}),
                            Polynomial::fromRoots(pair(0.9, 0.01)), kTs);
  const MinimalRealization r = cancelNearPoleZeroPairs(tf, 0.05);
  EXPECT_EQ(r.cancelled, 0u);
  expectRoots(r.model.poles(), pair(0.9, 0.01));
}

}  // namespace
}  // namespace pmfbc_motion
