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

// 2026-12-18 12:00:00 UTC and times around midnight and the full hour.
TEST(Time, ATimeOfDayGoesOnTheNearestDay) {
  constexpr StampNs kNoon = 1797595200LL * kNsPerSecond;  // date -d 2026-12-18T12:00Z +%s
  constexpr StampNs kMidnight = kNoon - 12 * 3600 * kNsPerSecond;
  EXPECT_EQ(StampFromTimeOfDay(43200.5, kNoon), kNoon + 500'000'000);
  EXPECT_EQ(StampFromTimeOfDay(43199.0, kNoon + 2 * kNsPerSecond), kNoon - kNsPerSecond);
  // Stamped a second before midnight, received a second after: the day before.
  EXPECT_EQ(StampFromTimeOfDay(86399.0, kMidnight + kNsPerSecond), kMidnight - kNsPerSecond);
  // Stamped a second after midnight, received a second before: the next day.
  EXPECT_EQ(StampFromTimeOfDay(1.0, kMidnight - kNsPerSecond), kMidnight + kNsPerSecond);
  EXPECT_EQ(StampFromTimeOfHour(3599.9, kNoon + 100'000'000), kNoon - 100'000'000);
  EXPECT_EQ(StampFromTimeOfHour(0.2, kNoon + 100'000'000), kNoon + 200'000'000);
  // Before 1970 (a negative stamp) the period still starts on its boundary.
  EXPECT_EQ(StampFromTimeOfHour(1800.0, -1800 * kNsPerSecond), -1800 * kNsPerSecond);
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
