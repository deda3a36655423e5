// CpuLatencyRequest: the kernel keeps to the request while it is held and forgets it when the
// object goes; a request that cannot be made says why and holds nothing.
#include <gtest/gtest.h>

#include <utility>

#include "pmfbc_motion/realtime/cpu_latency_request.hpp"

namespace pmfbc_motion {
namespace {

TEST(CpuLatencyRequest, HeldWhileTheObjectLivesAndDroppedWhenItGoes) {
  const std::int64_t before = CpuLatencyRequest::current();
  if (before < 0) GTEST_SKIP() << CpuLatencyRequest::kDevice << " is not readable here (not root?)";
  ASSERT_GT(before, 0) << "another process holds a request of 0 us: the test cannot tell";
  {
    CpuLatencyRequest request(0);
    ASSERT_TRUE(request.held()) << request.error();
    EXPECT_EQ(request.microseconds(), 0);
    EXPECT_EQ(CpuLatencyRequest::current(), 0);
    CpuLatencyRequest moved = std::move(request);  // the request goes with the file
    EXPECT_FALSE(request.held());                  // NOLINT(bugprone-use-after-move)
    EXPECT_TRUE(moved.held());
    EXPECT_EQ(CpuLatencyRequest::current(), 0);
  }
  EXPECT_EQ(CpuLatencyRequest::current(), before);
}

TEST(CpuLatencyRequest, ARequestThatCannotBeMadeSaysWhy) {
  const CpuLatencyRequest none;
  EXPECT_FALSE(none.held());
  const CpuLatencyRequest negative(-1);
  EXPECT_FALSE(negative.held());
  EXPECT_FALSE(negative.error().empty());
  const CpuLatencyRequest missing(0, "/nonexistent/cpu_dma_latency");
  EXPECT_FALSE(missing.held());
  EXPECT_NE(missing.error().find("/nonexistent/cpu_dma_latency"), std::string::npos)
      << missing.error();
  EXPECT_EQ(CpuLatencyRequest::current("/nonexistent/cpu_dma_latency"), -1);
}

}  // namespace
}  // namespace pmfbc_motion
