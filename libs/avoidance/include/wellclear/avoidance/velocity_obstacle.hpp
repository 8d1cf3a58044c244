#pragma once

// A velocity-obstacle (VO) law: a second reference law, beside the
// traditional barrier (traditional.hpp), for comparisons with the paper's law
// (issue 24). It is the standard sampling VO with full responsibility (the
// obstacles are not assumed to cooperate):
// - the VO of obstacle k is the set of velocities v of the vehicle that bring
//   it within r_s + r_k of the obstacle's centre if both keep their
//   velocities: the collision cone of P. Fiorini and Z. Shiller, "Motion
//   planning in dynamic environments using velocity obstacles", IJRR 17(7),
//   1998, translated by v_k; truncated at a time horizon τ (their
//   "time horizon"), so that collisions later than τ are ignored;
// - the command is chosen among sampled velocities, the one closest to the
//   preferred velocity outside every VO, or, when no sample is outside, the
//   one with the least penalty w / t_c + ‖v − v_pref‖ (J. van den Berg,
//   M. Lin and D. Manocha, "Reciprocal velocity obstacles for real-time
//   multi-agent navigation", ICRA 2008), without the reciprocity (the apex
//   stays at v_k, not at (v + v_k)/2) and on a fixed polar grid instead of
//   their random samples, so that the command is deterministic.
//
// Like most users of VOs it treats the command as the vehicle's velocity:
// the multicopter's lag, v' = −l (v − v_c) (vehicle_model.hpp, paper eq. 1),
// is ignored, so after a change of command the true velocity, and with it
// the path, trails the one the VO chose for about 1/l seconds. The paper's
// law accounts for that lag through the filtered positions ξ; this law, like
// the traditional barrier, acts on the actual positions p and p_k and is what
// a user picking a VO would get. What that costs (velocity_obstacle_test, the
// paper's vehicle at 100 Hz): an obstacle met in time, from rest or τ v_m
// ahead, is passed at r_s (clearance ≥ 0.99 r_s; 5.01 m for r_s = 5 m); one
// met late, its disc 0.5 m ahead of the vehicle at v_m, costs 0.16 m of r_s,
// of at most about v_m / l.
//
// Like any VO that picks the admissible velocity nearest v_pref, it has no
// plan: in front of a wall of obstacles across the way it can stop (the zero
// velocity is admissible) instead of going round.
//
// The preferred velocity is the paper's attraction, v_pref = sat(k1 (p_wp − p),
// v_m) (eq. 16 on p instead of ξ), and the combined radius is r_s + r_k: the
// vehicle keeps its safety radius from the obstacle's edge (eq. 8).

#include <span>

#include "wellclear/avoidance/combine.hpp"
#include "wellclear/avoidance/law.hpp"

namespace wellclear::avoidance {

/// Parameters of the VO law (LawParams::k1 and VehicleParams give the rest).
struct VelocityObstacleParams {
  double time_horizon_s = 10.0;  ///< τ > 0: collisions later than this are ignored (truncated VO)
  int headings = 72;             ///< samples on each speed ring (every 5° by default), > 0
  int speed_rings = 8;           ///< rings at v_m i / speed_rings, i = 1..rings, plus 0; > 0
  /// w > 0 of the penalty w / t_c + ‖v − v_pref‖ (m, so w / t_c is in m/s)
  /// used when no sample is admissible: larger w prefers a later collision to
  /// a velocity near v_pref. 7.5 is the safety factor commonly used with van
  /// den Berg's RVO Library.
  double penalty_weight_m = 7.5;
};

/// Checks τ > 0, headings > 0, speed_rings > 0, w > 0, every value finite
/// (the checks of wellclear/core/checks.hpp): one error per violation,
/// naming the VelocityObstacleParams field and its value
/// ("time_horizon_s = 0: must be > 0"). No warnings.
Validation Validate(const VelocityObstacleParams& params);

/// Time to collision of the vehicle at relative position Δp = p − p_k moving
/// at relative velocity Δv = v − v_k with a disc of radius R = r_s + r_k
/// round the obstacle: the smallest t ≥ 0 with ‖Δp + Δv t‖ ≤ R, the smaller
/// root of ‖Δv‖² t² + 2 (Δp·Δv) t + ‖Δp‖² − R² = 0 (written as
/// c / (−b + √(b² − a c)), which needs no division by ‖Δv‖²); 0 when
/// ‖Δp‖ ≤ R, +∞ when the relative path misses the disc or leads away from it.
double TimeToCollision(const Vec2& relative_position, const Vec2& relative_velocity,
                       double combined_radius_m);

/// The VO command. The candidates are, in this order: v_pref; the zero
/// velocity; then for each heading j = 0..headings − 1 (2π j / headings
/// clockwise from v_pref's direction, from +x when v_pref = 0) the speeds
/// v_m i / speed_rings, i = 1..speed_rings. A candidate v is admissible when
/// TimeToCollision(p − p_k, v − v_k, r_s + r_k) > time_horizon_s for every
/// obstacle k (it lies outside every truncated VO). The command is the
/// admissible candidate closest to v_pref (v_pref itself when admissible);
/// if none is, the candidate minimising penalty_weight_m / t_c,min +
/// ‖v − v_pref‖ with t_c,min the smallest time to collision over the
/// obstacles. Ties (within 1e-9 v_m² of distance², 1e-9 v_m of penalty) go
/// to the earlier candidate: the command is a deterministic function of the
/// inputs, and between mirrored samples it is the right turn (a head-on
/// obstacle is passed on the vehicle's left, as 14 CFR 91.113(e) has head-on
/// aircraft turn right). If the vehicle is already inside an
/// obstacle's combined disc (‖p − p_k‖ ≤ r_s + r_k, so t_c = 0 for every
/// velocity), the command is v_m straight away from the centre of the
/// obstacle with the smallest clearance (which then is inside; at its centre
/// itself, along +x). ‖v_c‖ ≤ v_m (up to rounding of the ring samples).
///
/// `velocity` is the vehicle's current v; the VO law does not use it (it
/// treats the command as the velocity, see above) and takes it so that its
/// callers pass what the lag-aware laws need.
///
/// `out` is filled as ComputeCommand fills it, on actual positions:
/// - attraction = sat(k1 (p − p_wp), v_m) = −v_pref, the waypoint term with
///   law.hpp's sign;
/// - repulsion = v_c − v_pref = v_c + attraction, what the obstacles changed,
///   so that v_c = −sat(attraction − repulsion, v_m) holds as for the
///   barrier laws;
/// - per obstacle, in input order: distance ‖p − p_k‖, clearance ‖p − p_k‖ −
///   r_k, gain 0 (the VO has no gain), active = the obstacle's truncated VO
///   holds v_pref (v_pref would bring the vehicle within r_s + r_k of it
///   within time_horizon_s; always so inside its disc): the obstacles that
///   made the vehicle deviate;
/// - active_count, nearest_index and nearest_clearance_m as ComputeCommand;
///   every other field at its default.
/// Does not allocate once out.terms has the capacity for the obstacles. The
/// cost is one time to collision per obstacle when v_pref is admissible (it
/// is then the command and no sample is tried), else at most (2 + headings ×
/// speed_rings) × obstacles (578 per obstacle by default; once a candidate is
/// admissible, farther ones are skipped).
///
/// Preconditions (std::invalid_argument naming the first violated field):
/// v_m, r_s and k1 positive (the other LawParams and VehicleParams fields are
/// not used) and Validate(params).ok().
void ComputeVelocityObstacleCommand(const Vec2& position, const Vec2& velocity,
                                    const Vec2& waypoint, std::span<const MovingObstacle> obstacles,
                                    const VehicleParams& vehicle, const LawParams& law,
                                    const VelocityObstacleParams& params, CommandResult& out);

/// The choice above for a given preferred velocity: the candidate closest to
/// `preferred` outside every obstacle's truncated VO (`preferred` itself when
/// it is outside), else the least penalised; v_m straight away from the
/// nearest obstacle whose combined disc the vehicle is inside. The same
/// candidates, order and ties as ComputeVelocityObstacleCommand (which calls
/// it with v_pref). Used as the law's velocity-obstacle filter (law.hpp
/// LawParams::vo_filter_horizon_s). Preconditions (unchecked): r_s,
/// v_m > 0 and Validate(params).ok().
Vec2 ClosestVelocityOutside(const Vec2& position, const Vec2& preferred,
                            std::span<const MovingObstacle> obstacles, double safety_radius_m,
                            double max_speed_mps, const VelocityObstacleParams& params);

}  // namespace wellclear::avoidance
