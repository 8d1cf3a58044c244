#include "wellclear/service/schedule.hpp"

#include <cmath>
#include <stdexcept>

namespace wellclear::service {

Schedule::Schedule(std::int64_t period_ns, std::int64_t first_ns)
    : period_ns_(period_ns), next_ns_(first_ns) {
  if (period_ns <= 0) throw std::invalid_argument("Schedule: period must be positive");
}

void Schedule::Advance(std::int64_t now_ns) {
  next_ns_ += period_ns_;
  if (next_ns_ < now_ns) next_ns_ = now_ns + period_ns_;  // overran: do not burst
}

std::int64_t PeriodNs(double rate_hz) { return std::llround(1e9 / rate_hz); }

}  // namespace wellclear::service
