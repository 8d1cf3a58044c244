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

/// Wall-clock time now, UNIX epoch nanoseconds. Services stamp with this;
/// the maths libraries never read a clock (STYLE.md habit 2).
StampNs WallClockNowNs();

/// Monotonic time now in nanoseconds (arbitrary origin), for control loops
/// and timeouts that must not jump when the wall clock is set.
std::int64_t MonotonicNowNs();

}  // namespace wellclear
