#pragma once

#include <cstdint>

namespace wellclear::service {

/// The one period/overrun policy of every service loop (control ticks,
/// monitor and tracker cycles, state and truth publication, the status
/// heartbeat), on whatever clock the caller passes (monotonic ns in the
/// runtime). A cycle is due from next(); after running it at `now`,
/// Advance() moves next() one period on, keeping the phase, unless that is
/// already past, when it restarts one period after `now`: a loop that
/// overran skips the cycles it missed instead of bursting to make them up.
/// Pure: tests drive it with explicit instants.
class Schedule {
 public:
  /// Throws std::invalid_argument unless period_ns > 0.
  Schedule(std::int64_t period_ns, std::int64_t first_ns);

  [[nodiscard]] bool Due(std::int64_t now_ns) const { return now_ns >= next_ns_; }
  [[nodiscard]] std::int64_t next() const { return next_ns_; }
  [[nodiscard]] std::int64_t period() const { return period_ns_; }

  /// Call after running the cycle at `now_ns`.
  void Advance(std::int64_t now_ns);

 private:
  std::int64_t period_ns_;
  std::int64_t next_ns_;
};

/// The period of a rate in Hz, rounded to the nanosecond.
std::int64_t PeriodNs(double rate_hz);

}  // namespace wellclear::service
