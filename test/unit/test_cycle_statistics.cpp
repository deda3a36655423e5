#include <gtest/gtest.h>

#include <cmath>

#include "pmfbc_motion/drive/cycle_statistics.hpp"

namespace pmfbc_motion {
namespace {

TEST(CycleStatistics, ResolvesATenthOfAMicrosecondBelow100us) {
  CycleStatistics s;
  for (int i = 0; i < 99; ++i) s.add(5.23e-6);
  s.add(5.87e-6);
  // The upper edge of the bin [5.2, 5.3) us: 1 us bins would have said 6 us for both.
  EXPECT_NEAR(s.quantile(0.5), 5.3e-6, 1e-12);
  EXPECT_NEAR(s.quantile(1.0), 5.9e-6, 1e-12);
  EXPECT_NEAR(s.mean(), (99 * 5.23e-6 + 5.87e-6) / 100, 1e-15);
  EXPECT_EQ(s.count(), 100u);
  EXPECT_DOUBLE_EQ(s.min(), 5.23e-6);
  EXPECT_DOUBLE_EQ(s.max(), 5.87e-6);
}

TEST(CycleStatistics, BinsAreContiguousAcrossTheFineAndCoarseRanges) {
  EXPECT_EQ(CycleStatistics::bin(0.0), 0u);
  EXPECT_EQ(CycleStatistics::bin(-1.0), 0u);
  EXPECT_EQ(CycleStatistics::bin(99.95e-6), CycleStatistics::kFineBins - 1);
  EXPECT_NEAR(CycleStatistics::upperEdge(CycleStatistics::kFineBins - 1), 100e-6, 1e-12);
  EXPECT_EQ(CycleStatistics::bin(100.5e-6), CycleStatistics::kFineBins);
  EXPECT_NEAR(CycleStatistics::upperEdge(CycleStatistics::kFineBins), 101e-6, 1e-12);
  EXPECT_NEAR(CycleStatistics::upperEdge(CycleStatistics::bin(1234.5e-6)), 1235e-6, 1e-12);
  // Every value's bin edge lies at or above it, within the bin's width.
  for (double v = 1e-8; v < 19.9e-3; v *= 1.01) {
    const double edge = CycleStatistics::upperEdge(CycleStatistics::bin(v));
    EXPECT_GE(edge + 1e-12, v) << v;
    EXPECT_LE(edge - v, v < 100e-6 ? 1.0001e-7 : 1.0001e-6) << v;
  }
}

TEST(CycleStatistics, ValuesBeyondTheLastBinCountInMaxAndTheTopQuantile) {
  CycleStatistics s;
  for (int i = 0; i < 9; ++i) s.add(1.0005e-3);
  s.add(0.25);  // a quarter of a second: beyond 20 ms
  EXPECT_EQ(s.count(), 10u);
  EXPECT_DOUBLE_EQ(s.max(), 0.25);
  EXPECT_NEAR(s.quantile(0.5), 1.001e-3, 1e-12);
  EXPECT_EQ(CycleStatistics::bin(std::nan("")), 0u);  // never out of bounds
  EXPECT_DOUBLE_EQ(s.quantile(1.0), 0.25);
  s.reset();
  EXPECT_EQ(s.count(), 0u);
  EXPECT_EQ(s.quantile(0.5), 0.0);
}

}  // namespace
}  // namespace pmfbc_motion
