#pragma once

// The one per-vehicle guidance step (DESIGN.md §4–5): from the vehicle's own
// state, its route and what it knows of the world at the control instant —
// move on along the route, form the law's obstacles (the World's set for this
// r_a, each at ξ_k = p_k + v_k/l, then the other vehicles at ξ_j), call the
// law (avoidance::ComputeCommand, eq. 20) and choose the mode. The offline
// simulator, the Monte Carlo encounters and the vehicle agents all fly this.
// Pure: no DDS, clocks or logging.

#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "wellclear/avoidance/law.hpp"
#include "wellclear/avoidance/vehicle_model.hpp"
#include "wellclear/core/messages.hpp"
#include "wellclear/guidance/world.hpp"

namespace wellclear::guidance {

/// Where the vehicle is going: along a route, or holding a point.
struct Goal {
  Goal() = default;
  Goal(std::span<const Vec2> route_in, std::uint32_t index, double tolerance_m)
      : route(route_in), waypoint_index(index), arrival_tolerance_m(tolerance_m) {}

  std::span<const Vec2> route;       ///< waypoints; may be empty only while holding
  std::uint32_t waypoint_index = 0;  ///< the waypoint flown to before this step
  double arrival_tolerance_m = 1.0;  ///< a waypoint is reached within this (ξ), arrival by p
  /// Holding (IDLE, FAILSAFE): fly to this point instead, in `hold_mode`.
  std::optional<Vec2> hold_point;
  VehicleMode hold_mode = VehicleMode::kIdle;
};

/// One vehicle at one instant.
struct VehicleInput {
  VehicleInput(const avoidance::Kinematics& own_in, const avoidance::VehicleParams& vehicle_in,
               const avoidance::LawParams& law_in, Goal goal_in, int self = -1,
               bool avoid_obstacles = true)
      : own(own_in),
        vehicle(vehicle_in),
        law(law_in),
        goal(goal_in),
        self_index(self),
        avoid(avoid_obstacles) {}

  avoidance::Kinematics own;  ///< p, v of the vehicle
  const avoidance::VehicleParams& vehicle;
  const avoidance::LawParams& law;
  Goal goal;
  /// This vehicle among the World's vehicles (left out of its own law), −1 if not there.
  int self_index = -1;
  /// Tests and demos only: false flies the route ignoring every obstacle.
  bool avoid = true;
  /// z_i and h_a,i: the vehicle's altitude and its avoidance volume's half
  /// height; the law takes the obstacles whose volumes meet it (world.hpp).
  VerticalExtent band = VerticalExtent::Everywhere();
};

struct StepResult {
  Vec2 filtered_position = Vec2::Zero();  ///< ξ = p + v/l
  Vec2 target = Vec2::Zero();             ///< the waypoint or hold point flown to
  Vec2 command = Vec2::Zero();            ///< v_c
  VehicleMode mode = VehicleMode::kEnRoute;
  std::uint32_t waypoint_index = 0;  ///< after this step
  bool waypoint_passed = false;      ///< moved on to the next waypoint in this step
  bool arrived = false;              ///< at the last waypoint, ‖p − p_wp‖ ≤ tolerance
  /// The law's diagnostics; terms follow `law_obstacles` (valid until the next Step).
  const avoidance::CommandResult* law = nullptr;
  std::span<const avoidance::FilteredObstacle> law_obstacles;
  /// The obstacle set the law used (its combined groups), null when not avoiding.
  const ObstacleSet* obstacle_set = nullptr;
};

/// The nearest thing a vehicle knows, by filtered clearance ‖ξ − ξ_o‖ − r_o
/// over the World's obstacles (uncombined, ξ_k with the reader's l) and then
/// its vehicles (the reader itself left out), among those whose volumes meet
/// `band` vertically.
struct Nearest {
  bool is_vehicle = false;
  int index = -1;  ///< into obstacles() or vehicles(); −1 when there is nothing
  double clearance_m = 0.0;
};
Nearest FindNearest(const World& world, const Vec2& filtered_position, double gain_l,
                    int self_index = -1, const VerticalExtent& band = VerticalExtent::Everywhere());

/// The buffers of a step: one per thread; the World is only read, so many
/// Guidance objects may step vehicles of one World in parallel.
class Guidance {
 public:
  /// Preconditions (std::invalid_argument): avoidance::Validate(law, vehicle)
  /// ok, and a route to fly unless holding.
  const StepResult& Step(const World& world, const VehicleInput& input);

 private:
  void FillLawObstacles(const World& world, const VehicleInput& input, const Vec2& xi,
                        const ObstacleSet& set);

  StepResult result_;
  avoidance::CommandResult command_;
  // The law's obstacles: written in place (a step writes at most every
  // obstacle and vehicle of its World), law_count_ of them in use.
  std::vector<avoidance::FilteredObstacle> law_obstacles_;
  std::vector<Vec2> law_velocities_;  ///< their v_k, filled when the law's extensions need them
  std::size_t law_count_ = 0;
  std::vector<std::uint32_t> candidates_;
};

}  // namespace wellclear::guidance
