#include "wellclear/guidance/step.hpp"

#include <algorithm>
#include <limits>
#include <stdexcept>

#include "wellclear/avoidance/functions.hpp"

namespace wellclear::guidance {
namespace {

// Route progress: move on to the next waypoint once ξ is within tolerance of
// this one; arrived at the last one by the true position.
void FollowRoute(const Goal& goal, const avoidance::Kinematics& own, const Vec2& xi,
                 StepResult& out) {
  if (goal.route.empty()) throw std::invalid_argument("Guidance: no route to fly");
  std::uint32_t index = std::min<std::uint32_t>(goal.waypoint_index,
                                                static_cast<std::uint32_t>(goal.route.size() - 1));
  out.waypoint_passed = false;
  if (index + 1 < goal.route.size() &&
      (xi - goal.route[index]).norm() <= goal.arrival_tolerance_m) {
    ++index;
    out.waypoint_passed = true;
  }
  out.waypoint_index = index;
  out.target = goal.route[index];
  out.arrived = index + 1 == goal.route.size() &&
                (own.position - out.target).norm() <= goal.arrival_tolerance_m;
  out.mode = out.arrived ? VehicleMode::kArrived : VehicleMode::kEnRoute;
}

// Calls visit(k) for k in 0..count in ascending order: every k, or (indexed
// world) those the grid finds within `radius_m` of ξ — all that can be
// active, so the law sees the same active obstacles in the same order.
// Within the radius there are a few (the area around one vehicle), sorted by
// insertion; the grid gives them row by row.
template <typename Visit>
void ForEachInOrder(const World& world, const PointGrid& grid, std::size_t count, const Vec2& xi,
                    double radius_m, std::vector<std::uint32_t>& candidates, Visit&& visit) {
  if (!world.options().index) {
    for (std::size_t k = 0; k < count; ++k) visit(k);
    return;
  }
  if (candidates.size() < grid.size()) candidates.resize(grid.size());
  const std::size_t found = grid.CollectWithin(xi, radius_m, candidates.data());
  const auto first = candidates.begin(), last = first + static_cast<std::ptrdiff_t>(found);
  if (found > 16) {
    std::sort(first, last);
  } else {
    for (std::size_t a = 1; a < found; ++a) {
      const std::uint32_t k = candidates[a];
      std::size_t b = a;
      for (; b > 0 && candidates[b - 1] > k; --b) candidates[b] = candidates[b - 1];
      candidates[b] = k;
    }
  }
  for (auto it = first; it != last; ++it) visit(*it);
}

}  // namespace

Nearest FindNearest(const World& world, const Vec2& xi, double gain_l, int self_index,
                    const VerticalExtent& band) {
  Nearest out;
  double nearest = std::numeric_limits<double>::infinity();
  const auto obstacles = world.obstacles();
  const std::vector<VerticalExtent>& vertical = world.plain().vertical;
  for (std::size_t k = 0; k < obstacles.size(); ++k) {
    if (!VerticallyOverlap(band, vertical[k])) continue;
    const Obstacle& o = obstacles[k];
    const double clearance =
        (xi - avoidance::FilteredPosition(o.position, o.velocity, gain_l)).norm() - o.radius_m;
    if (clearance < nearest) {
      nearest = clearance;
      out = {false, static_cast<int>(k), clearance};
    }
  }
  const auto vehicles = world.vehicles();
  for (std::size_t j = 0; j < vehicles.size(); ++j) {
    if (static_cast<int>(j) == self_index) continue;
    const Vehicle& v = vehicles[j];
    if (!VerticallyOverlap(band, v.vertical)) continue;
    const Vec2 xi_j = v.gain_l > 0.0 ? v.filtered_position
                                     : avoidance::FilteredPosition(v.position, v.velocity, gain_l);
    const double clearance = (xi - xi_j).norm() - v.radius_m;
    if (clearance < nearest) {
      nearest = clearance;
      out = {true, static_cast<int>(j), clearance};
    }
  }
  return out;
}

const StepResult& Guidance::Step(const World& world, const VehicleInput& in) {
  StepResult& out = result_;
  out.filtered_position =
      avoidance::FilteredPosition(in.own.position, in.own.velocity, in.vehicle.gain_l);
  const Vec2& xi = out.filtered_position;
  if (in.goal.hold_point) {
    out.target = *in.goal.hold_point;
    out.mode = in.goal.hold_mode;
    out.waypoint_index = in.goal.waypoint_index;
    out.waypoint_passed = false;
    out.arrived = false;
  } else {
    FollowRoute(in.goal, in.own, xi, out);
  }

  law_count_ = 0;
  out.obstacle_set = nullptr;
  if (in.avoid) {
    const ObstacleSet& set = world.ForReader({in.vehicle.avoidance_radius_m, in.band});
    FillLawObstacles(world, in, xi, set);
    out.obstacle_set = &set;
  }
  const std::span<const avoidance::FilteredObstacle> law_obstacles(law_obstacles_.data(),
                                                                   law_count_);
  // The extensions take the velocities FillLawObstacles put beside the obstacles.
  const bool extended = in.law.extended();
  const avoidance::Motion motion{
      in.own.velocity, extended ? std::span<const Vec2>(law_velocities_.data(), law_count_)
                                : std::span<const Vec2>()};
  avoidance::ComputeCommand(xi, out.target, law_obstacles, in.vehicle, in.law, command_,
                            extended ? &motion : nullptr);
  out.command = command_.command;
  out.law = &command_;
  out.law_obstacles = law_obstacles;
  // Avoiding only interrupts flying the route (IDLE and FAILSAFE stay).
  if (command_.active_count > 0 &&
      (out.mode == VehicleMode::kEnRoute || out.mode == VehicleMode::kArrived)) {
    out.mode = VehicleMode::kAvoiding;
  }
  return out;
}

// The law's obstacles: those of `set` (as they are, or combined for this
// r_a), then the other vehicles, each in the World's order, those whose
// volumes meet the vehicle's band (a combined set holds only its band's).
// Obstacles beyond the avoidance area and what the extensions look ahead are
// left out (inactive: the law adds nothing for them), so the command is the
// same; an indexed World leaves out such vehicles too.
void Guidance::FillLawObstacles(const World& world, const VehicleInput& in, const Vec2& xi,
                                const ObstacleSet& set) {
  const double l = in.vehicle.gain_l;
  const double r_a = in.vehicle.avoidance_radius_m;
  const auto vehicles = world.vehicles();
  const std::size_t most = set.obstacles.size() + vehicles.size();
  if (law_obstacles_.size() < most) law_obstacles_.resize(most);
  avoidance::FilteredObstacle* out = law_obstacles_.data();
  // The extensions' velocities: v_k beside each law obstacle.
  const bool motion = in.law.extended();
  if (motion && law_velocities_.size() < most) law_velocities_.resize(most);
  Vec2* velocity = law_velocities_.data();
  std::size_t n = 0;
  const VerticalExtent& band = in.band;
  const bool filter = !set.combined && band.bounded();
  // The extensions look τ ahead (the grown area, the look-ahead, the VO
  // filter's horizon): an obstacle τ (‖v‖ + ‖v_k‖) further can matter.
  const double tau =
      std::max({in.law.closing_speed_tau_s, in.law.look_ahead_s, in.law.vo_filter_horizon_s});
  const double own_speed = in.own.velocity.norm();
  const double obstacle_growth = tau > 0.0 ? tau * (own_speed + set.max_speed_mps) : 0.0;
  auto add = [&](std::size_t k) {
    if (filter && !VerticallyOverlap(band, set.vertical[k])) return;
    const Obstacle& o = set.obstacles[k];
    if (motion) velocity[n] = o.velocity;
    out[n++] = {avoidance::FilteredPosition(o.position, o.velocity, l), o.radius_m};
  };
  // Every obstacle that can be active has its p_k within this of ξ: the
  // grid of an indexed World finds those; without one each is checked here
  // (with the grid's margin for rounding).
  const double reach = r_a + set.max_radius_m + set.max_speed_mps / l + obstacle_growth;
  if (world.options().index) {
    ForEachInOrder(world, set.grid, set.obstacles.size(), xi, reach, candidates_, add);
  } else {
    const double margined = reach * (1.0 + 1e-9);
    const double reach_sq = margined * margined;
    for (std::size_t k = 0; k < set.obstacles.size(); ++k) {
      if ((set.obstacles[k].position - xi).squaredNorm() <= reach_sq) add(k);
    }
  }
  if (world.options().vehicles_are_obstacles) {
    const int self = in.self_index;
    const double vehicle_growth =
        tau > 0.0 ? tau * (own_speed + world.max_vehicle_speed_mps()) : 0.0;
    ForEachInOrder(
        world, world.vehicle_grid(), vehicles.size(), xi,
        r_a + world.max_vehicle_radius_m() + vehicle_growth, candidates_, [&](std::size_t j) {
          if (static_cast<int>(j) == self) return;
          const Vehicle& v = vehicles[j];
          if (!VerticallyOverlap(band, v.vertical)) return;
          if (motion) velocity[n] = v.velocity;
          out[n++] = {v.gain_l > 0.0 ? v.filtered_position
                                     : avoidance::FilteredPosition(v.position, v.velocity, l),
                      v.radius_m};
        });
  }
  law_count_ = n;
}

}  // namespace wellclear::guidance
