#include "wellclear/sim/statistics.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace wellclear::sim {

RateEstimate WilsonInterval(std::uint64_t events, std::uint64_t trials) {
  if (events > trials) throw std::invalid_argument("WilsonInterval: events > trials");
  RateEstimate out;
  out.events = events;
  out.trials = trials;
  if (trials == 0) return out;
  const double n = static_cast<double>(trials);
  const double p = static_cast<double>(events) / n;
  const double z2 = kZ95 * kZ95;
  const double centre = (p + z2 / (2.0 * n)) / (1.0 + z2 / n);
  const double half = kZ95 * std::sqrt(p * (1.0 - p) / n + z2 / (4.0 * n * n)) / (1.0 + z2 / n);
  out.rate = p;
  // At 0 or n events one end is exactly 0 or 1; clamp the rounding there.
  out.low = events == 0 ? 0.0 : centre - half;
  out.high = events == trials ? 1.0 : centre + half;
  return out;
}

double StudentT975(std::uint64_t degrees_of_freedom) {
  if (degrees_of_freedom == 0) throw std::invalid_argument("StudentT975: 0 degrees of freedom");
  constexpr double p = 0.975;
  if (degrees_of_freedom == 1) return std::tan(std::numbers::pi * (p - 0.5));
  if (degrees_of_freedom == 2) return (2.0 * p - 1.0) * std::sqrt(2.0 / (4.0 * p * (1.0 - p)));
  // Cornish–Fisher (Abramowitz & Stegun 26.7.5).
  const double z = kZ95;
  const double z2 = z * z;
  const double nu = static_cast<double>(degrees_of_freedom);
  const double g1 = (z2 + 1.0) * z / 4.0;
  const double g2 = ((5.0 * z2 + 16.0) * z2 + 3.0) * z / 96.0;
  const double g3 = (((3.0 * z2 + 19.0) * z2 + 17.0) * z2 - 15.0) * z / 384.0;
  const double g4 =
      ((((79.0 * z2 + 776.0) * z2 + 1482.0) * z2 - 1920.0) * z2 - 945.0) * z / 92160.0;
  return z + g1 / nu + g2 / (nu * nu) + g3 / (nu * nu * nu) + g4 / (nu * nu * nu * nu);
}

MeanEstimate MeanInterval(std::span<const double> samples) {
  MeanEstimate out;
  out.samples = samples.size();
  if (samples.empty()) return out;
  // Welford's update: one pass, no cancellation of large sums.
  double mean = 0.0;
  double m2 = 0.0;
  std::uint64_t n = 0;
  for (double x : samples) {
    ++n;
    const double delta = x - mean;
    mean += delta / static_cast<double>(n);
    m2 += delta * (x - mean);
  }
  out.mean = mean;
  out.low = out.high = mean;
  if (n < 2) return out;
  out.std_dev = std::sqrt(m2 / static_cast<double>(n - 1));
  const double half = StudentT975(n - 1) * out.std_dev / std::sqrt(static_cast<double>(n));
  out.low = mean - half;
  out.high = mean + half;
  return out;
}

}  // namespace wellclear::sim
