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

TEST(CpuLatencyRequest, AcceptsNoRequestOrZeroToOneSecondAndParsesOnlyAWholeInteger) {
  EXPECT_TRUE(CpuLatencyRequest::valid(CpuLatencyRequest::kNone));
  EXPECT_TRUE(CpuLatencyRequest::valid(0));
  EXPECT_TRUE(CpuLatencyRequest::valid(1000000));
  EXPECT_FALSE(CpuLatencyRequest::valid(-2));
  EXPECT_FALSE(CpuLatencyRequest::valid(1000001));
  std::int32_t us = 7;
  EXPECT_TRUE(CpuLatencyRequest::parse("-1", &us));
  EXPECT_EQ(us, -1);
  EXPECT_TRUE(CpuLatencyRequest::parse("25", &us));
  EXPECT_EQ(us, 25);
  for (const char* bad : {"", "abc", "5us", "-5", "2000000", "99999999999999999999"}) {
    EXPECT_FALSE(CpuLatencyRequest::parse(bad, &us)) << "'" << bad << "'";
    EXPECT_EQ(us, 25) << "'" << bad << "' changed the value";
  }
}

}  // namespace
}  // namespace pmfbc_motion
