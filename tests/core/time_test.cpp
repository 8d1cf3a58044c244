#include "wellclear/core/time.hpp"

#include <gtest/gtest.h>

namespace wellclear {
namespace {

TEST(Time, SecondsAndNanosecondsRoundTrip) {
  EXPECT_EQ(SecondsToNs(1.5), 1'500'000'000);
  EXPECT_EQ(SecondsToNs(-0.25), -250'000'000);
  EXPECT_EQ(SecondsToNs(0.01), 10'000'000);
  EXPECT_DOUBLE_EQ(NsToSeconds(2'500'000'000), 2.5);
}

TEST(Time, WallClockIsUnixEpochNanoseconds) {
  // 2020-01-01 < now < 2100-01-01, in ns since the epoch.
  const StampNs now = WallClockNowNs();
  EXPECT_GT(now, 1'577'836'800LL * kNsPerSecond);
  EXPECT_LT(now, 4'102'444'800LL * kNsPerSecond);
}

TEST(Time, MonotonicClockDoesNotGoBack) {
  const auto a = MonotonicNowNs();
  const auto b = MonotonicNowNs();
  EXPECT_LE(a, b);
}

}  // namespace
}  // namespace wellclear
