#pragma once

// 95% confidence intervals for the Monte Carlo figures (wellclear-sim batch).

#include <cstdint>
#include <span>

namespace wellclear::sim {

/// z of the two-sided 95% normal interval, Φ⁻¹(0.975).
inline constexpr double kZ95 = 1.959963984540054;

/// A proportion with its 95% Wilson score interval:
/// (p̂ + z²/2n ± z sqrt(p̂(1 − p̂)/n + z²/4n²)) / (1 + z²/n). Unlike the
/// normal interval it stays inside [0, 1] and is not empty for 0 or n events.
struct RateEstimate {
  std::uint64_t events = 0;
  std::uint64_t trials = 0;
  double rate = 0.0;  ///< events / trials (0 for no trials)
  double low = 0.0;
  double high = 1.0;
};

/// Precondition: events ≤ trials. No trials: rate 0 and the interval [0, 1].
RateEstimate WilsonInterval(std::uint64_t events, std::uint64_t trials);

/// A mean with its 95% Student-t interval, mean ± t(0.975, n − 1) s/√n
/// (s the sample standard deviation); for n < 2 the interval is the mean.
struct MeanEstimate {
  std::uint64_t samples = 0;
  double mean = 0.0;
  double std_dev = 0.0;
  double low = 0.0;
  double high = 0.0;
};

MeanEstimate MeanInterval(std::span<const double> samples);

/// t(0.975, ν), the 97.5% quantile of Student's t with ν ≥ 1 degrees of
/// freedom: exact for ν = 1, 2; otherwise the Cornish–Fisher expansion in 1/ν
/// to the fourth order (within 4e-3 of the table at ν = 3, 1e-5 from ν = 10).
double StudentT975(std::uint64_t degrees_of_freedom);

}  // namespace wellclear::sim
