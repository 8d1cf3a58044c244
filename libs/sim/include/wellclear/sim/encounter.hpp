#pragma once

// Random uncorrelated encounters for the Monte Carlo safety assessment
// (wellclear-sim batch): one vehicle flying to one waypoint, one to four
// obstacles at constant velocity, and a runner that flies an encounter with
// the paper's law (eq. 20, libs/avoidance law.hpp) or the traditional barrier
// (traditional.hpp) on what a delayed, noisy sensor shows of the obstacles.

#include <cstdint>
#include <vector>

#include "wellclear/avoidance/combine.hpp"
#include "wellclear/avoidance/law.hpp"
#include "wellclear/avoidance/vehicle_model.hpp"
#include "wellclear/core/vec2.hpp"

namespace wellclear::sim {

/// One encounter: the vehicle starts at the origin at cruise speed v_m
/// towards its waypoint on the +x axis; obstacles move at constant velocity
/// from their t = 0 state.
struct Encounter {
  std::uint64_t index = 0;
  avoidance::Kinematics start;  ///< p(0) = 0, v(0) = (v_m, 0)
  Vec2 waypoint = Vec2::Zero();
  avoidance::VehicleParams vehicle;
  std::vector<avoidance::MovingObstacle> obstacles;  ///< at t = 0
  bool obstacles_faster = false;  ///< every ‖v_k‖ ≥ v_m (else every ‖v_k‖ < v_m)
  double time_limit_s = 0.0;      ///< arrival counts up to here; the run ends here
  std::uint64_t noise_seed = 0;   ///< the sensor noise stream, the same for both laws
};

/// The encounter `index` of a batch seeded `seed`; depends on nothing else.
/// Every draw is uniform:
/// - vehicle: v_m in [2, 10] m/s, l in [1, 5] 1/s, r_s in [3, 15] m,
///   r_a = r_s × [1.5, 3] (so γ r_s < r_a for the default γ = 1.2); the
///   waypoint at D = v_m T, T in [20, 40] s; time limit 2 T + 20 s;
/// - half of the encounters have every obstacle slower than the vehicle
///   (‖v_k‖ = v_m × [0.2, 0.95]), the other half every obstacle at least as
///   fast (v_m × [1, 2]) — the paper's guarantee needs v_m > v_o (Remark 6);
/// - one to four obstacles, each independent of the others: r_k in [1, 20] m,
///   crossing angle θ in [0, 360°) between its track and the vehicle's
///   (180° head on), crossing the vehicle's straight path at a fraction
///   [0.2, 0.8] of D when the vehicle would be there at cruise speed, with a
///   miss distance (perpendicular to the relative velocity) in ±(r_a + r_k);
///   redrawn until it starts more than 5 m outside the avoidance area,
///   ‖ξ(0) − ξ_k(0)‖ > r_a + r_k + 5 (Assumption 2 with a margin).
Encounter GenerateEncounter(std::uint64_t seed, std::uint64_t index);

/// Which command the vehicle flies.
enum class LawKind { kPaper, kTraditional };

/// What the vehicle's sensor shows: each control step, obstacle k at
/// p_k(t − L) + w, w ~ N(0, σ² I) drawn afresh, with its true velocity v_k;
/// with latency compensation the track is propagated to the control instant,
/// p_k(t − L) + v_k L + w (DESIGN.md §4), which for constant-velocity
/// obstacles removes the latency exactly and leaves the noise.
struct Perception {
  double latency_s = 0.0;      ///< L ≥ 0
  double noise_sigma_m = 0.0;  ///< σ ≥ 0, per coordinate
  bool compensate_latency = false;
};

struct EncounterSettings {
  Perception perception;
  avoidance::LawParams law;        ///< both laws' gains; DESIGN.md §4 defaults
  double control_period_s = 0.01;  ///< the command is held over each period (exact discretisation)
  double arrival_tolerance_m = 1.0;        ///< arrived when ‖p − p_wp‖ ≤ this
  bool combine_parallel_obstacles = true;  ///< the paper's law only, as the agents run it
};

/// What one flight of one encounter gave. Clearances are measured on the
/// true states every control step, for every obstacle.
struct EncounterOutcome {
  double min_filtered_clearance_m = 0.0;  ///< min ‖ξ − ξ_k‖ − r_k (ξ_k with the vehicle's l)
  double min_true_clearance_m = 0.0;      ///< min ‖p − p_k‖ − r_k
  /// The monitor's CONFLICT: ‖ξ − ξ_k‖ ≤ r_s + r_k at some instant.
  bool loss_of_separation = false;
  bool collision = false;       ///< ‖p − p_k‖ < r_k at some instant (true clearance < 0)
  bool arrived = false;         ///< ‖p − p_wp‖ ≤ tolerance at some instant within the limit
  double arrival_time_s = 0.0;  ///< when it first did (0 if not arrived)
  double path_length_m = 0.0;   ///< flown up to arrival (to the end if not arrived)
  double straight_distance_m = 0.0;  ///< ‖p_wp − p(0)‖ − tolerance: the shortest path to arrival
  double simulated_s = 0.0;          ///< the run stops early once nothing can change any more
};

/// Flies `encounter` with `law`. The run ends at the time limit, or earlier
/// once the vehicle has arrived and every obstacle is moving away from the
/// waypoint beyond r_a + r_k (+ a margin for latency and noise), from where
/// it can never come back. Preconditions (std::invalid_argument):
/// avoidance::Validate(settings.law, encounter.vehicle).ok(), period > 0.
EncounterOutcome RunEncounter(const Encounter& encounter, LawKind law,
                              const EncounterSettings& settings);

}  // namespace wellclear::sim
