#include "wellclear/avoidance/law.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "wellclear/avoidance/functions.hpp"
#include "wellclear/avoidance/velocity_obstacle.hpp"
#include "wellclear/core/format.hpp"

namespace wellclear::avoidance {
namespace {

// Denominator of eq. (17), g(d) = (1 + ε) d − R s(d/R, ε_s), and its
// derivative. Below the first knot s(x) = x, so g = ε d exactly: written that
// way it avoids the cancellation of (1 + ε) d − d deep inside the safety area.
struct Denominator {
  double value;
  double derivative;
};

Denominator BarrierDenominator(double d, double inner, const LawParams& law) {
  const double x = d / inner;
  if (x <= SmoothSatKnotsFor(law.epsilon_s).x1) return {law.epsilon * d, law.epsilon};
  return {(1.0 + law.epsilon) * d - inner * SmoothSat(x, law.epsilon_s),
          (1.0 + law.epsilon) - SmoothSatDerivative(x, law.epsilon_s)};
}

// A guard on the command's path against parameters that were never
// validated: the comparisons of Validate, which NaN fails. It does not test
// for infinity (Validate does, and every configuration, scenario and agent
// is validated on loading): that would add a tenth to the fixed cost of a
// command (callgrind: +16 of ~150 instructions).
bool PreconditionsHold(const VehicleParams& v, const LawParams& law) {
  return v.max_speed_mps > 0.0 && v.gain_l > 0.0 && v.safety_radius_m > 0.0 && law.gamma > 1.0 &&
         law.gamma * v.safety_radius_m < v.avoidance_radius_m && law.epsilon > 0.0 &&
         law.epsilon_s > 0.0 && law.epsilon_s <= kMaxEpsilonS && law.k1 > 0.0 && law.k2 > 0.0 &&
         law.closing_speed_tau_s >= 0.0 && law.look_ahead_s >= 0.0 &&
         law.vo_filter_horizon_s >= 0.0 && law.vo_filter_speed_ratio >= 0.0 &&
         law.overtaking_gain >= 0.0 && law.overtaking_gain <= 1.0;
}

}  // namespace

bool IsLawParameter(std::string_view name) {
  return name == "k1" || name == "k2" || name == "epsilon" || name == "epsilon_s" ||
         name == "gamma" || name == "closing_speed_tau_s" || name == "look_ahead_s" ||
         name == "vo_filter_horizon_s" || name == "vo_filter_speed_ratio" ||
         name == "overtaking_gain";
}

FieldPath IssueFieldPath(const Validation::Issue& issue, FieldPath owner) {
  if (IsLawParameter(issue.field)) owner.push_back({"law"});
  owner.push_back({issue.field});
  return owner;
}

Validation Validate(const LawParams& law, const VehicleParams& vehicle,
                    double largest_obstacle_radius_m) {
  Validation result;
  auto require = [&](std::optional<Issue> issue) {
    if (issue) result.errors.push_back(std::move(*issue));
  };
  require(CheckPositive("k1", law.k1));
  require(CheckPositive("k2", law.k2));
  require(CheckPositive("epsilon", law.epsilon));
  require(CheckRange(
      "epsilon_s", law.epsilon_s, 0.0, kMaxEpsilonS,
      "must be in (0, " + std::to_string(kMaxEpsilonS) + "] (tan67.5°/(tan67.5° sin45° − 1))",
      /*lo_open=*/true));
  require(CheckAbove("gamma", law.gamma, 1.0));
  require(CheckNonNegative("closing_speed_tau_s", law.closing_speed_tau_s));
  require(CheckNonNegative("look_ahead_s", law.look_ahead_s));
  require(CheckNonNegative("vo_filter_horizon_s", law.vo_filter_horizon_s));
  require(CheckNonNegative("vo_filter_speed_ratio", law.vo_filter_speed_ratio));
  require(CheckRange("overtaking_gain", law.overtaking_gain, 0.0, 1.0, "must be in [0, 1]"));
  require(CheckPositive("max_speed_mps", vehicle.max_speed_mps));
  require(CheckPositive("gain_l", vehicle.gain_l));
  require(CheckPositive("safety_radius_m", vehicle.safety_radius_m));
  if (IsAbove(law.gamma, 1.0) && IsPositive(vehicle.safety_radius_m)) {
    const double inner = law.gamma * vehicle.safety_radius_m;
    require(CheckAbove("avoidance_radius_m", vehicle.avoidance_radius_m, inner,
                       "must be > gamma * safety_radius_m = " + FormatNumber(law.gamma) + " * " +
                           FormatNumber(vehicle.safety_radius_m) + " = " + FormatNumber(inner)));
  }
  if (result.ok()) {
    const double inner = law.gamma * vehicle.safety_radius_m + largest_obstacle_radius_m;
    const double push = law.k2 / (law.epsilon * inner * inner);
    if (push < 10.0 * vehicle.max_speed_mps) {
      std::ostringstream out;
      out << "epsilon = " << law.epsilon
          << " is large: the push at the safety area edge, k2/(eps R^2) = " << push
          << " m/s with R = gamma r_s + r_k = " << inner
          << " m, is below 10 v_m = " << 10.0 * vehicle.max_speed_mps
          << " m/s: inside the safety area the push may not dominate the attraction";
      result.warnings.push_back({"epsilon", FormatNumber(law.epsilon), out.str()});
    }
  }
  return result;
}

double Barrier(double distance_m, const BarrierRange& range, const LawParams& law) {
  if (distance_m <= 0.0) return std::numeric_limits<double>::infinity();
  if (distance_m >= range.outer_m) return 0.0;
  const double sigma = Bump(distance_m, range.inner_m, range.outer_m);
  return law.k2 * sigma / BarrierDenominator(distance_m, range.inner_m, law).value;
}

double BarrierDerivative(double distance_m, const BarrierRange& range, const LawParams& law) {
  if (distance_m >= range.outer_m) return 0.0;
  const double d = std::max(distance_m, kMinDistance_m);
  const double sigma = Bump(d, range.inner_m, range.outer_m);
  const double sigma_prime = BumpDerivative(d, range.inner_m, range.outer_m);
  const Denominator g = BarrierDenominator(d, range.inner_m, law);
  return law.k2 * (sigma_prime * g.value - sigma * g.derivative) / (g.value * g.value);
}

double RepulsionGain(double distance_m, const BarrierRange& range, const LawParams& law) {
  if (distance_m >= range.outer_m) return 0.0;
  const double d = std::max(distance_m, kMinDistance_m);
  return -BarrierDerivative(d, range, law) / d;
}

namespace {

// RepulsionGain for one obstacle, inlined into the command loop with the
// knots of s computed once per command. The same operations in the same
// order as BarrierDerivative: the same gain, bit for bit (a 1-ulp
// difference, amplified over 30,000 steps, moved the super conflict's
// arrival times by seconds).
class FusedGain {
 public:
  FusedGain(const VehicleParams& vehicle, const LawParams& law)
      : inner_base_(law.gamma * vehicle.safety_radius_m),
        avoidance_radius_m_(vehicle.avoidance_radius_m),
        knots_(SmoothSatKnotsFor(law.epsilon_s)),
        epsilon_(law.epsilon),
        one_plus_epsilon_(1.0 + law.epsilon),
        epsilon_s_(law.epsilon_s),
        k2_(law.k2) {}

  // Precondition: distance_m < r_a + r_k + growth (the obstacle is active).
  // growth 0 (the paper's area) gives the paper's gain: x + 0 = x.
  [[nodiscard]] double operator()(double distance_m, double obstacle_radius_m,
                                  double growth_m) const {
    const double d = std::max(distance_m, kMinDistance_m);
    const double inner = inner_base_ + obstacle_radius_m;
    const double outer = avoidance_radius_m_ + obstacle_radius_m + growth_m;
    // σ and σ′ of eq. (13) as Bump and BumpDerivative.
    double sigma = 1.0, sigma_prime = 0.0;
    if (d >= outer) {
      sigma = 0.0;
    } else if (d > inner) {
      const double t = (d - inner) / (outer - inner);
      sigma = (1.0 - t) * (1.0 - t) * (1.0 + 2.0 * t);
      sigma_prime = -6.0 * t * (1.0 - t) / (outer - inner);
    }
    // g = (1 + ε) d − R s(d/R) and g′, as BarrierDenominator.
    const double x = d / inner;
    double g = epsilon_ * d, g_prime = epsilon_;
    if (x >= knots_.x2) {
      g = one_plus_epsilon_ * d - inner * 1.0;
      g_prime = one_plus_epsilon_ - 0.0;
    } else if (x > knots_.x1) {
      const double u = x - knots_.x2;
      const double root = std::sqrt(epsilon_s_ * epsilon_s_ - u * u);
      g = one_plus_epsilon_ * d - inner * ((1.0 - epsilon_s_) + root);
      g_prime = one_plus_epsilon_ - (-u / root);
    }
    return -(k2_ * (sigma_prime * g - sigma * g_prime) / (g * g)) / d;
  }

 private:
  double inner_base_;
  double avoidance_radius_m_;
  SmoothSatKnots knots_;
  double epsilon_;
  double one_plus_epsilon_;
  double epsilon_s_;
  double k2_;
};

}  // namespace

double OvertakingWeight(double distance_m, double safety_radius_m, double obstacle_radius_m,
                        const LawParams& law) {
  return 1.0 - Bump(distance_m, safety_radius_m + obstacle_radius_m,
                    law.gamma * safety_radius_m + obstacle_radius_m);
}

namespace {

// The look-ahead repulsions (LawParams::look_ahead_s): for each approaching
// obstacle, the law's a(d*) (ξ − ξ_k)* at the predicted miss vector
// (ξ − ξ_k)* = (ξ − ξ_k) + w t*, w = v − v_k, t* = min(time of closest
// approach, τ_p), weighted by 1 − t*/τ_p; obstacles whose miss is outside
// the avoidance area add nothing.
Vec2 LookAhead(const Vec2& xi, std::span<const FilteredObstacle> obstacles, const Motion& motion,
               const VehicleParams& vehicle, const LawParams& law) {
  const double horizon = law.look_ahead_s;
  const double r_a = vehicle.avoidance_radius_m;
  const FusedGain gain_of(vehicle, law);
  double look_x = 0.0, look_y = 0.0;
  for (std::size_t k = 0; k < obstacles.size(); ++k) {
    const FilteredObstacle& obstacle = obstacles[k];
    const Vec2 w = motion.own_velocity - motion.obstacle_velocities[k];
    const double ww = w.squaredNorm();
    const double rx = xi.x() - obstacle.filtered_position.x();
    const double ry = xi.y() - obstacle.filtered_position.y();
    const double rw = rx * w.x() + ry * w.y();
    if (!(ww > 0.0) || rw >= 0.0) continue;  // not approaching
    const double t = std::min(-rw / ww, horizon);
    const double mx = rx + w.x() * t, my = ry + w.y() * t;  // the predicted miss vector
    const double miss = std::sqrt(mx * mx + my * my);
    if (miss >= r_a + obstacle.radius_m) continue;
    const double weight = 1.0 - t / horizon;
    const double gain = weight * gain_of(miss, obstacle.radius_m, 0.0);
    look_x += gain * mx;
    look_y += gain * my;
  }
  return {look_x, look_y};
}

// The overtaking term T (LawParams::overtaking_gain): the nearest active
// obstacle that is ahead (its ξ_k on the waypoint's side of ξ), slower than
// v_m and not coming back along the way (v_k · u ≥ 0, u towards the
// waypoint). T = β v_m w(d) e⊥ with e = (ξ − ξ_k)/d and e⊥ = e turned 90°
// towards the side of the way the vehicle is already on (the shorter way
// round): anticlockwise when ξ is right of the obstacle's line along u,
// clockwise when left. When ξ is within 5 % of d of that line the vehicle
// passes on the right (14 CFR 91.113(f)). From behind, e⊥ points to that
// side; it keeps the vehicle circling that way round the obstacle until the
// obstacle is no longer ahead.
// Why the barrier is not weakened: w = 0 for d ≤ r_s + r_k, so inside the
// safety area the command is the paper's; outside it T ⊥ ∇V_k, so while the
// outer saturation is not reached it leaves d(V_k)/dt unchanged, and it is
// bounded by β v_m ≤ v_m where it is.
// Within this fraction of d of the obstacle's line the vehicle passes on the right.
constexpr double kOvertakingDeadband = 0.05;

void Overtake(const Vec2& xi, const Vec2& waypoint, std::span<const FilteredObstacle> obstacles,
              const Motion& motion, const VehicleParams& vehicle, const LawParams& law,
              CommandResult& out) {
  out.tangential = Vec2::Zero();
  out.overtaking_index = -1;
  const Vec2 to_waypoint = waypoint - xi;
  const double way = to_waypoint.norm();
  if (!(way > 0.0)) return;
  const Vec2 u = to_waypoint / way;
  const double v_m = vehicle.max_speed_mps;
  double nearest = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < obstacles.size(); ++k) {
    const ObstacleTerm& term = out.terms[k];
    if (!term.active || term.clearance_m >= nearest) continue;
    const Vec2& v_k = motion.obstacle_velocities[k];
    if ((obstacles[k].filtered_position - xi).dot(u) <= 0.0) continue;  // not ahead
    if (v_k.norm() >= v_m || v_k.dot(u) < 0.0) continue;  // not slower, or coming back
    nearest = term.clearance_m;
    out.overtaking_index = static_cast<int>(k);
  }
  if (out.overtaking_index < 0) return;
  const std::size_t k = static_cast<std::size_t>(out.overtaking_index);
  const double d = out.terms[k].distance_m;
  if (!(d > 0.0)) return;
  const Vec2 e = (xi - obstacles[k].filtered_position) / d;
  const double w = OvertakingWeight(d, vehicle.safety_radius_m, obstacles[k].radius_m, law);
  // e · left of u: > 0 when ξ is left of the obstacle's line along the way.
  const double left = e.dot(Vec2(-u.y(), u.x()));
  const Vec2 turn = left > kOvertakingDeadband ? Vec2(e.y(), -e.x()) : Vec2(-e.y(), e.x());
  out.tangential = law.overtaking_gain * v_m * w * turn;
}

// The velocity-obstacle filter (LawParams::vo_filter_horizon_s): its
// obstacles on actual positions, and the command moved out of their
// truncated VOs if it is in one.
void FilterByVelocityObstacles(const Vec2& xi, std::span<const FilteredObstacle> obstacles,
                               const Motion& motion, const VehicleParams& vehicle,
                               const LawParams& law, CommandResult& out) {
  const double l = vehicle.gain_l;
  const double slowest = law.vo_filter_speed_ratio * vehicle.max_speed_mps;
  out.filter_obstacles.clear();
  for (std::size_t k = 0; k < obstacles.size(); ++k) {
    const Vec2& v_k = motion.obstacle_velocities[k];
    if (v_k.norm() < slowest) continue;
    out.filter_obstacles.push_back(
        {obstacles[k].filtered_position - v_k / l, v_k, obstacles[k].radius_m});
  }
  if (out.filter_obstacles.empty()) return;
  VelocityObstacleParams params;
  params.time_horizon_s = law.vo_filter_horizon_s;
  const Vec2 position = xi - motion.own_velocity / l;
  const Vec2 filtered =
      ClosestVelocityOutside(position, out.command, out.filter_obstacles, vehicle.safety_radius_m,
                             vehicle.max_speed_mps, params);
  out.vo_filter = filtered - out.command;
  out.command = filtered;
}

}  // namespace

void ComputeCommand(const Vec2& filtered_position, const Vec2& waypoint,
                    std::span<const FilteredObstacle> obstacles, const VehicleParams& vehicle,
                    const LawParams& law, CommandResult& out, const Motion* motion) {
  if (!PreconditionsHold(vehicle, law)) {
    const Validation v = Validate(law, vehicle);
    throw std::invalid_argument("ComputeCommand: " + (v.errors.empty()
                                                          ? std::string("invalid parameters")
                                                          : v.errors.front().message));
  }
  const bool extended = law.extended();
  if (extended && (motion == nullptr || motion->obstacle_velocities.size() != obstacles.size())) {
    throw std::invalid_argument(
        "ComputeCommand: the law's extensions need one velocity per obstacle");
  }
  const double v_m = vehicle.max_speed_mps;
  out.attraction = Sat(law.k1 * (filtered_position - waypoint), v_m);
  out.terms.resize(obstacles.size());

  // Two passes: distances for all (a tight loop, most obstacles being
  // outside the avoidance area), then the gains of the active ones in input
  // order.
  const double r_a = vehicle.avoidance_radius_m;
  const double px = filtered_position.x(), py = filtered_position.y();
  double nearest = std::numeric_limits<double>::infinity();
  int nearest_index = -1;
  int active_count = 0;
  ObstacleTerm* terms = out.terms.data();
  const double tau = law.closing_speed_tau_s;
  for (std::size_t k = 0; k < obstacles.size(); ++k) {
    const FilteredObstacle& obstacle = obstacles[k];
    const double ox = px - obstacle.filtered_position.x();
    const double oy = py - obstacle.filtered_position.y();
    const double d = std::sqrt(ox * ox + oy * oy);
    const double clearance = d - obstacle.radius_m;
    if (clearance < nearest) {
      nearest = clearance;
      nearest_index = static_cast<int>(k);
    }
    double growth = 0.0;
    if (tau > 0.0 && d > 0.0) {
      // c = −d(d)/dt = −(ξ − ξ_k)·(ξ' − ξ_k')/d, ξ' taken as v, ξ_k' = v_k.
      const Vec2 relative = motion->own_velocity - motion->obstacle_velocities[k];
      const double closing = -(ox * relative.x() + oy * relative.y()) / d;
      growth = closing > 0.0 ? tau * closing : 0.0;
    }
    const bool active = d < r_a + obstacle.radius_m + growth;
    terms[k] = {d, clearance, 0.0, active, growth};
    active_count += active ? 1 : 0;
  }
  double repulsion_x = 0.0, repulsion_y = 0.0;
  if (active_count > 0) {
    const FusedGain gain_of(vehicle, law);
    for (std::size_t k = 0; k < obstacles.size(); ++k) {
      ObstacleTerm& term = terms[k];
      if (!term.active) continue;
      const FilteredObstacle& obstacle = obstacles[k];
      term.gain = gain_of(term.distance_m, obstacle.radius_m, term.growth_m);
      repulsion_x += term.gain * (px - obstacle.filtered_position.x());
      repulsion_y += term.gain * (py - obstacle.filtered_position.y());
    }
  }
  out.look_ahead = law.look_ahead_s > 0.0
                       ? LookAhead(filtered_position, obstacles, *motion, vehicle, law)
                       : Vec2::Zero();
  repulsion_x += out.look_ahead.x();
  repulsion_y += out.look_ahead.y();
  out.active_count = active_count;
  out.nearest_clearance_m = nearest;
  out.nearest_index = nearest_index;
  out.repulsion = Vec2(repulsion_x, repulsion_y);
  if (extended && law.overtaking_gain > 0.0) {
    Overtake(filtered_position, waypoint, obstacles, *motion, vehicle, law, out);
    out.command = -Sat(out.attraction - out.repulsion - out.tangential, v_m);
  } else {
    out.tangential = Vec2::Zero();
    out.overtaking_index = -1;
    out.command = -Sat(out.attraction - out.repulsion, v_m);
  }
  out.vo_filter = Vec2::Zero();
  if (extended && law.vo_filter_horizon_s > 0.0) {
    FilterByVelocityObstacles(filtered_position, obstacles, *motion, vehicle, law, out);
  }
}

CommandResult ComputeCommand(const Vec2& filtered_position, const Vec2& waypoint,
                             std::span<const FilteredObstacle> obstacles,
                             const VehicleParams& vehicle, const LawParams& law,
                             const Motion* motion) {
  CommandResult out;
  ComputeCommand(filtered_position, waypoint, obstacles, vehicle, law, out, motion);
  return out;
}

}  // namespace wellclear::avoidance
