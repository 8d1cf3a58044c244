#include "wellclear/avoidance/velocity_obstacle.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "wellclear/avoidance/functions.hpp"

namespace wellclear::avoidance {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

// The first violated precondition of ComputeVelocityObstacleCommand, if any:
// the vehicle and law fields it uses, then its own parameters. The pass path
// is the inline checks of checks.hpp and allocates nothing.
std::optional<Issue> FirstViolation(const VehicleParams& vehicle, const LawParams& law,
                                    const VelocityObstacleParams& params) {
  if (auto issue = CheckPositive("max_speed_mps", vehicle.max_speed_mps)) return issue;
  if (auto issue = CheckPositive("safety_radius_m", vehicle.safety_radius_m)) return issue;
  if (auto issue = CheckPositive("k1", law.k1)) return issue;
  if (!IsPositive(params.time_horizon_s) || params.headings <= 0 || params.speed_rings <= 0 ||
      !IsPositive(params.penalty_weight_m)) {
    Validation v = Validate(params);
    if (!v.errors.empty()) return std::move(v.errors.front());
  }
  return std::nullopt;
}

// How much better a later candidate must be to replace an earlier one, as a
// fraction of v_m² (distances²) or v_m (penalties). Mirrored samples are
// equally far from v_pref but for the rounding of their sines and cosines;
// without a margin that rounding, not the order, would pick the side, and
// could flip it from one step to the next.
constexpr double kTieTolerance = 1e-9;

// What the candidate loop keeps: the best admissible candidate (closest to
// v_pref) and the best by the RVO penalty, each the first of its ties.
struct Choice {
  Vec2 admissible = Vec2::Zero();
  double admissible_distance_sq = kInfinity;
  bool any_admissible = false;
  Vec2 penalised = Vec2::Zero();
  double penalty = kInfinity;
  bool any_penalised = false;
};

}  // namespace

Validation Validate(const VelocityObstacleParams& params) {
  Validation result;
  auto require = [&](std::optional<Issue> issue) {
    if (issue) result.errors.push_back(std::move(*issue));
  };
  require(CheckPositive("time_horizon_s", params.time_horizon_s));
  require(CheckPositive("headings", params.headings));
  require(CheckPositive("speed_rings", params.speed_rings));
  require(CheckPositive("penalty_weight_m", params.penalty_weight_m));
  return result;
}

double TimeToCollision(const Vec2& relative_position, const Vec2& relative_velocity,
                       double combined_radius_m) {
  // ‖Δp + Δv t‖² − R² = a t² + 2 b t + c.
  const double c = relative_position.squaredNorm() - combined_radius_m * combined_radius_m;
  if (c <= 0.0) return 0.0;
  const double b = relative_position.dot(relative_velocity);
  if (b >= 0.0) return kInfinity;  // not closing (also Δv = 0): the distance only grows
  const double a = relative_velocity.squaredNorm();
  const double discriminant = b * b - a * c;
  if (discriminant < 0.0) return kInfinity;  // the relative path passes outside the disc
  // The smaller root (−b − √D)/a = c/(−b + √D): −b > 0, so no cancellation.
  return c / (-b + std::sqrt(discriminant));
}

namespace {

// The VO choice among the candidates for `preferred` (see the header), with
// `active[k]` set for the obstacles whose truncated VO holds `preferred`
// (null: not wanted). `nearest_inside`: the obstacle with the smallest
// clearance when the vehicle is inside some combined disc, else −1.
// Once a candidate is admissible, candidates no closer to `preferred` are
// skipped and a candidate's obstacles are tried only until one blocks it:
// the choice is the same as trying every candidate against every obstacle.
Vec2 Choose(const Vec2& position, const Vec2& preferred, std::span<const MovingObstacle> obstacles,
            double safety_radius_m, double v_m, const VelocityObstacleParams& params,
            int nearest_inside, ObstacleTerm* active) {
  const double horizon = params.time_horizon_s;
  Choice choice;
  const double distance_tie = kTieTolerance * v_m * v_m;
  const double penalty_tie = kTieTolerance * v_m;
  auto time_to_collision = [&](const Vec2& candidate, std::size_t k) {
    return TimeToCollision(position - obstacles[k].position, candidate - obstacles[k].velocity,
                           safety_radius_m + obstacles[k].radius_m);
  };
  // One candidate: admissible (closer than the best so far), or penalised by
  // its smallest time to collision while nothing is admissible.
  auto consider = [&](const Vec2& candidate) {
    const double distance_sq = (candidate - preferred).squaredNorm();
    if (choice.any_admissible) {
      if (distance_sq >= choice.admissible_distance_sq - distance_tie) return;
      for (std::size_t k = 0; k < obstacles.size(); ++k) {
        if (time_to_collision(candidate, k) <= horizon) return;
      }
      choice.admissible = candidate;
      choice.admissible_distance_sq = distance_sq;
      return;
    }
    double t_min = kInfinity;
    for (std::size_t k = 0; k < obstacles.size(); ++k)
      t_min = std::min(t_min, time_to_collision(candidate, k));
    if (t_min > horizon) {
      choice.admissible = candidate;
      choice.admissible_distance_sq = distance_sq;
      choice.any_admissible = true;
      return;
    }
    // van den Berg et al.'s penalty; t_min = 0 (inside) gives +∞.
    const double penalty = params.penalty_weight_m / t_min + std::sqrt(distance_sq);
    if (!choice.any_penalised || penalty < choice.penalty - penalty_tie) {
      choice.penalised = candidate;
      choice.penalty = penalty;
      choice.any_penalised = true;
    }
  };
  if (active != nullptr) {
    for (std::size_t k = 0; k < obstacles.size(); ++k)
      active[k].active = time_to_collision(preferred, k) <= horizon;
  }

  if (nearest_inside >= 0) {
    // t_c = 0 for every velocity: no candidate helps, the way out is radial.
    const Vec2 away = position - obstacles[static_cast<std::size_t>(nearest_inside)].position;
    const double norm = away.norm();
    return norm > 0.0 ? Vec2(away * (v_m / norm)) : Vec2(v_m, 0.0);
  }
  consider(preferred);
  // v_pref outside every truncated VO: nothing can be closer to it.
  if (choice.any_admissible) return preferred;
  consider(Vec2::Zero());
  // Headings from v_pref's direction, so that heading 0 holds the slower
  // velocities along the way and the grid turns with the route; clockwise,
  // so that of two mirrored samples the right turn comes first and wins the
  // tie (head-on, the vehicle alters course to the right, as 14 CFR
  // 91.113(e) has aircraft do).
  const double base_angle =
      preferred.squaredNorm() > 0.0 ? std::atan2(preferred.y(), preferred.x()) : 0.0;
  const double heading_step = 2.0 * std::numbers::pi / params.headings;
  for (int j = 0; j < params.headings; ++j) {
    const double angle = base_angle - heading_step * j;
    const Vec2 direction(std::cos(angle), std::sin(angle));
    for (int i = 1; i <= params.speed_rings; ++i) {
      consider(direction * (v_m * i / params.speed_rings));
    }
  }
  return choice.any_admissible ? choice.admissible : choice.penalised;
}

// The obstacle with the smallest clearance if the vehicle is inside its
// combined disc (‖p − p_k‖ ≤ r_s + r_k), else −1.
int NearestInside(const Vec2& position, std::span<const MovingObstacle> obstacles,
                  double safety_radius_m) {
  int nearest = -1;
  double smallest = kInfinity;
  bool inside = false;
  for (std::size_t k = 0; k < obstacles.size(); ++k) {
    const double distance_sq = (position - obstacles[k].position).squaredNorm();
    const double clearance = std::sqrt(distance_sq) - obstacles[k].radius_m;
    if (clearance < smallest) {
      smallest = clearance;
      nearest = static_cast<int>(k);
    }
    // TimeToCollision's test for t = 0, on the same numbers.
    const double combined = safety_radius_m + obstacles[k].radius_m;
    if (distance_sq - combined * combined <= 0.0) inside = true;
  }
  return inside ? nearest : -1;
}

}  // namespace

Vec2 ClosestVelocityOutside(const Vec2& position, const Vec2& preferred,
                            std::span<const MovingObstacle> obstacles, double safety_radius_m,
                            double max_speed_mps, const VelocityObstacleParams& params) {
  return Choose(position, preferred, obstacles, safety_radius_m, max_speed_mps, params,
                NearestInside(position, obstacles, safety_radius_m), nullptr);
}

void ComputeVelocityObstacleCommand(const Vec2& position, [[maybe_unused]] const Vec2& velocity,
                                    const Vec2& waypoint, std::span<const MovingObstacle> obstacles,
                                    const VehicleParams& vehicle, const LawParams& law,
                                    const VelocityObstacleParams& params, CommandResult& out) {
  if (std::optional<Issue> issue = FirstViolation(vehicle, law, params)) {
    throw std::invalid_argument("ComputeVelocityObstacleCommand: " + issue->message);
  }
  // Every field at its default (whatever other laws filled in before),
  // keeping the terms' buffer.
  std::vector<ObstacleTerm> terms = std::move(out.terms);
  out = CommandResult{};
  out.terms = std::move(terms);
  out.terms.resize(obstacles.size());

  const double v_m = vehicle.max_speed_mps;
  const Vec2 preferred = Sat(law.k1 * (waypoint - position), v_m);
  out.attraction = -preferred;
  for (std::size_t k = 0; k < obstacles.size(); ++k) {
    ObstacleTerm& term = out.terms[k];
    term = ObstacleTerm{};
    term.distance_m = (position - obstacles[k].position).norm();
    term.clearance_m = term.distance_m - obstacles[k].radius_m;
    if (term.clearance_m < out.nearest_clearance_m) {
      out.nearest_clearance_m = term.clearance_m;
      out.nearest_index = static_cast<int>(k);
    }
  }
  out.command =
      Choose(position, preferred, obstacles, vehicle.safety_radius_m, v_m, params,
             NearestInside(position, obstacles, vehicle.safety_radius_m), out.terms.data());
  out.repulsion = out.command - preferred;
  for (const ObstacleTerm& term : out.terms) out.active_count += term.active ? 1 : 0;
}

}  // namespace wellclear::avoidance
