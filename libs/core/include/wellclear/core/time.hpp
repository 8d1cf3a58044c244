#pragma once

#include <cstdint>

namespace wellclear {

/// Time stamps are UNIX epoch nanoseconds, the time the state refers to
/// (measurement time, DESIGN.md §2).
using StampNs = std::int64_t;

inline constexpr std::int64_t kNsPerSecond = 1'000'000'000;

/// Seconds (may be fractional) to nanoseconds, rounded to the nearest ns.
constexpr std::int64_t SecondsToNs(double seconds) {
  const double ns = seconds * static_cast<double>(kNsPerSecond);
  return static_cast<std::int64_t>(ns < 0.0 ? ns - 0.5 : ns + 0.5);
}

/// Nanoseconds to seconds.
constexpr double NsToSeconds(std::int64_t ns) {
  return static_cast<double>(ns) / static_cast<double>(kNsPerSecond);
}

/// A time given only within a period — UTC seconds since midnight (ASTERIX
/// I048/140), seconds since the full hour (Remote ID's timestamp) — placed
/// in the period that puts it nearest to `near_ns`, the receive time: within
/// half a period of it, so a report stamped 23:59:59 and received at
/// 00:00:01 is of the day before.
constexpr StampNs StampFromTimeInPeriod(double seconds, std::int64_t period_s, StampNs near_ns) {
  const StampNs period = period_s * kNsPerSecond;
  const StampNs start =
      (near_ns >= 0 ? near_ns / period : (near_ns - period + 1) / period) * period;
  StampNs t = start + SecondsToNs(seconds);
  if (t - near_ns > period / 2) t -= period;
  if (near_ns - t > period / 2) t += period;
  return t;
}
constexpr StampNs StampFromTimeOfDay(double seconds_of_day, StampNs near_ns) {
  return StampFromTimeInPeriod(seconds_of_day, 86400, near_ns);
}
constexpr StampNs StampFromTimeOfHour(double seconds_of_hour, StampNs near_ns) {
  return StampFromTimeInPeriod(seconds_of_hour, 3600, near_ns);
}

/// Wall-clock time now, UNIX epoch nanoseconds. Services stamp with this;
/// the maths libraries never read a clock (STYLE.md habit 2).
StampNs WallClockNowNs();

/// Monotonic time now in nanoseconds (arbitrary origin), for control loops
/// and timeouts that must not jump when the wall clock is set.
std::int64_t MonotonicNowNs();

}  // namespace wellclear
