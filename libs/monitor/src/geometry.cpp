#include "wellclear/monitor/geometry.hpp"

#include <algorithm>
#include <array>

#include "wellclear/avoidance/functions.hpp"

namespace wellclear::monitor {
namespace {

// Below this |Δv|² (m²/s²) the pair is taken as not moving relative to
// each other: the closest approach is now.
constexpr double kStillRelativeSpeed2 = 1e-12;

}  // namespace

ClosestApproach ComputeClosestApproach(const Vec2& relative_position,
                                       const Vec2& relative_velocity) {
  const double speed2 = relative_velocity.squaredNorm();
  if (speed2 < kStillRelativeSpeed2) return {0.0, relative_position.norm()};
  const double t = std::max(0.0, -relative_position.dot(relative_velocity) / speed2);
  return {t, (relative_position + relative_velocity * t).norm()};
}

namespace {

struct Thresholds {
  double advisory_m;
  double safety_m;
  double collision_m;
};

Thresholds PairThresholds(const Object& vehicle, const Object& other) {
  Thresholds t{vehicle.avoidance_radius_m + other.radius_m, vehicle.radius_m + other.radius_m,
               vehicle.body_radius_m + other.body_radius_m};
  if (other.vehicle) {
    t.advisory_m = std::max(t.advisory_m, other.avoidance_radius_m + vehicle.radius_m);
  }
  return t;
}

}  // namespace

double ReachOf(const Object& vehicle, const Object& other, double look_ahead_s) {
  const Thresholds t = PairThresholds(vehicle, other);
  const double other_l = other.vehicle ? other.gain_l : vehicle.gain_l;
  const double filtering =
      vehicle.velocity.norm() / vehicle.gain_l + other.velocity.norm() / other_l;
  const double closing = look_ahead_s * (other.velocity - vehicle.velocity).norm();
  const double reach = std::max(
      {t.collision_m, std::max(t.advisory_m, t.safety_m) + filtering, t.safety_m + closing});
  return reach * (1.0 + 1e-9) + 1e-9;
}

PairAssessment AssessPair(const Object& vehicle, const Object& other, std::size_t first,
                          std::size_t second, double look_ahead_s) {
  PairAssessment a;
  a.first = first;
  a.second = second;
  const Vec2 dp = other.position - vehicle.position;
  a.distance_m = dp.norm();
  const double other_l = other.vehicle ? other.gain_l : vehicle.gain_l;
  const Vec2 xi = avoidance::FilteredPosition(vehicle.position, vehicle.velocity, vehicle.gain_l);
  const Vec2 xi_other = avoidance::FilteredPosition(other.position, other.velocity, other_l);
  a.filtered_distance_m = (xi_other - xi).norm();
  a.cpa = ComputeClosestApproach(dp, other.velocity - vehicle.velocity);
  const Thresholds t = PairThresholds(vehicle, other);
  a.advisory_threshold_m = t.advisory_m;
  a.safety_threshold_m = t.safety_m;
  a.collision_threshold_m = t.collision_m;
  a.level = LevelWithin(a, 0.0, look_ahead_s);
  return a;
}

bool LevelHolds(const PairAssessment& pair, AlertLevel level, double margin_m,
                double look_ahead_s) {
  switch (level) {
    case AlertLevel::kClear:
      return true;
    case AlertLevel::kAdvisory:
      return pair.filtered_distance_m <= pair.advisory_threshold_m + margin_m;
    case AlertLevel::kWarning:
      return pair.cpa.time_s <= look_ahead_s &&
             pair.cpa.distance_m <= pair.safety_threshold_m + margin_m;
    case AlertLevel::kConflict:
      return pair.filtered_distance_m <= pair.safety_threshold_m + margin_m;
    case AlertLevel::kCollision:
      return pair.distance_m <= pair.collision_threshold_m + margin_m;
  }
  return false;
}

AlertLevel LevelWithin(const PairAssessment& pair, double margin_m, double look_ahead_s) {
  static constexpr std::array<AlertLevel, 4> kDescending = {
      AlertLevel::kCollision, AlertLevel::kConflict, AlertLevel::kWarning, AlertLevel::kAdvisory};
  for (AlertLevel level : kDescending) {
    if (LevelHolds(pair, level, margin_m, look_ahead_s)) return level;
  }
  return AlertLevel::kClear;
}

}  // namespace wellclear::monitor
