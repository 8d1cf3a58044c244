#pragma once

// Seeded random numbers that are the same with every standard library:
// std::mt19937_64 turned into uniform and normal (Box–Muller) variates here
// rather than by <random>'s distributions, whose algorithms the standard
// leaves to the library.

#include <cmath>
#include <cstdint>
#include <numbers>
#include <optional>
#include <random>

namespace wellclear::sim {

/// SplitMix64's finaliser: a well-mixed 64-bit value of `x`, so that nearby
/// inputs (seed, index) give unrelated generator seeds.
inline std::uint64_t Mix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30U)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27U)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31U);
}

/// A seed for item `index` of a run seeded `seed`: items are independent of
/// each other and of the order they are computed in.
inline std::uint64_t StreamSeed(std::uint64_t seed, std::uint64_t index) {
  return Mix64(Mix64(seed) ^ index);
}

class Random {
 public:
  explicit Random(std::uint64_t seed) : engine_(seed) {}

  /// Uniform on [0, 1): the top 53 bits of one draw.
  double Uniform() { return static_cast<double>(engine_() >> 11U) * 0x1.0p-53; }

  /// Uniform on [low, high).
  double Uniform(double low, double high) { return low + (high - low) * Uniform(); }

  /// N(0, 1), two at a time by Box–Muller.
  double Normal() {
    if (spare_normal_) {
      const double z = *spare_normal_;
      spare_normal_.reset();
      return z;
    }
    const double u1 = 1.0 - Uniform();  // (0, 1], so the log is finite
    const double u2 = Uniform();
    const double radius = std::sqrt(-2.0 * std::log(u1));
    const double angle = 2.0 * std::numbers::pi * u2;
    spare_normal_ = radius * std::sin(angle);
    return radius * std::cos(angle);
  }

 private:
  std::mt19937_64 engine_;
  std::optional<double> spare_normal_;
};

}  // namespace wellclear::sim
