#pragma once

// Random uncorrelated encounters for the Monte Carlo safety assessment
// (wellclear-sim batch): one vehicle flying to one waypoint, one to four
// obstacles at constant velocity (crossing encounters) or one slower
// obstacle ahead on the route (overtaking encounters), and a runner that
// flies an encounter with the paper's law (eq. 20, libs/avoidance law.hpp),
// the paper's law with the extensions of docs/safety.md, the traditional
// barrier (traditional.hpp) or a velocity obstacle (velocity_obstacle.hpp),
// on what a delayed, noisy sensor or the project's tracker on radar plots
// shows of the obstacles.

#include <array>
#include <cstdint>
#include <string_view>
#include <vector>

#include "wellclear/avoidance/combine.hpp"
#include "wellclear/avoidance/law.hpp"
#include "wellclear/avoidance/vehicle_model.hpp"
#include "wellclear/avoidance/velocity_obstacle.hpp"
#include "wellclear/core/vec2.hpp"
#include "wellclear/sim/tracked_sensor.hpp"

namespace wellclear::sim {

/// One encounter: the vehicle starts at the origin at cruise speed v_m
/// towards its waypoint on the +x axis; obstacles move at constant velocity
/// from their t = 0 state.
enum class EncounterKind {
  kCrossing,    ///< GenerateEncounter: 1–4 obstacles crossing the route
  kOvertaking,  ///< GenerateOvertaking: one slower obstacle ahead on the route
};

struct Encounter {
  std::uint64_t index = 0;
  EncounterKind kind = EncounterKind::kCrossing;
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

/// The overtaking encounter `index` of a batch seeded `seed`: the vehicle as
/// in GenerateEncounter (same draws), one obstacle ahead on the route,
/// moving the same way at v_m × [0.3, 0.7] on a heading within ±20° of the
/// vehicle's, its centre 2–6 r_a ahead (plus r_k) and within ±r_a/4 of the
/// route, r_k in [1, 20] m; redrawn until it starts more than 5 m outside
/// the avoidance area. Time limit 2 T + 20 s.
Encounter GenerateOvertaking(std::uint64_t seed, std::uint64_t index);

/// The encounter of `kind`.
Encounter Generate(EncounterKind kind, std::uint64_t seed, std::uint64_t index);

/// Which command the vehicle flies.
enum class LawKind {
  kPaper,             ///< eq. (20) as the agents fly it (combined obstacles)
  kExtended,          ///< the paper's law with EncounterSettings::extensions
  kTraditional,       ///< traditional.hpp
  kVelocityObstacle,  ///< velocity_obstacle.hpp
};
inline constexpr std::array<LawKind, 4> kLawKinds{
    LawKind::kPaper, LawKind::kExtended, LawKind::kTraditional, LawKind::kVelocityObstacle};
/// "paper", "extended", "traditional", "vo".
std::string_view LawName(LawKind law);

/// What the vehicle's sensor shows: each control step, obstacle k at
/// p_k(t − L) + w, w ~ N(0, σ² I) drawn afresh, with its true velocity v_k;
/// with latency compensation the track is propagated to the control instant,
/// p_k(t − L) + v_k L + w (DESIGN.md §4), which for constant-velocity
/// obstacles removes the latency exactly and leaves the noise.
struct Perception {
  double latency_s = 0.0;      ///< L ≥ 0
  double noise_sigma_m = 0.0;  ///< σ ≥ 0, per coordinate
  bool compensate_latency = false;
  /// Instead of the above: the project's tracker on radar plots
  /// (tracked_sensor.hpp), its tracks propagated to the control instant by
  /// their stamps as the agents do.
  bool tracked = false;
  TrackedSensorSettings radar;
};

/// The extended law's settings beyond the gains (docs/safety.md): each
/// 0 = off. The paper's law ignores them.
struct Extensions {
  /// r_k += κ sqrt(λmax(P_pos)): the track's covariance, or σ² I for the
  /// raw sensor.
  double uncertainty_kappa = 0.0;
  /// r_k += ‖v_k‖ × this: the worst case of a latency not compensated.
  double latency_margin_s = 0.0;
  double closing_speed_tau_s = 0.0;    ///< LawParams::closing_speed_tau_s
  double look_ahead_s = 0.0;           ///< LawParams::look_ahead_s
  double vo_filter_horizon_s = 0.0;    ///< LawParams::vo_filter_horizon_s
  double vo_filter_speed_ratio = 0.0;  ///< LawParams::vo_filter_speed_ratio
  double overtaking_gain = 0.0;        ///< LawParams::overtaking_gain
};

struct EncounterSettings {
  Perception perception;
  avoidance::LawParams law;  ///< every law's gains; DESIGN.md §4 defaults
  Extensions extensions;     ///< the extended law's
  avoidance::VelocityObstacleParams velocity_obstacle;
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
  double straight_time_s = 0.0;  ///< straight_distance_m / v_m: the shortest time
  double simulated_s = 0.0;      ///< the run stops early once nothing can change any more
};

/// Flies `encounter` with `law`. The run ends at the time limit, or earlier
/// once the vehicle has arrived and every obstacle is moving away from the
/// waypoint beyond r_a + r_k (+ a margin for latency and noise), from where
/// it can never come back. Preconditions (std::invalid_argument):
/// avoidance::Validate(settings.law, encounter.vehicle).ok(), period > 0.
EncounterOutcome RunEncounter(const Encounter& encounter, LawKind law,
                              const EncounterSettings& settings);

}  // namespace wellclear::sim
