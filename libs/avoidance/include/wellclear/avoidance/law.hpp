#pragma once

// The velocity command of the paper (eq. 20 extended to several obstacles,
// §IV-E) and its barrier function (eq. 17). DESIGN.md §4 is the contract.

#include <limits>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "wellclear/avoidance/combine.hpp"
#include "wellclear/core/checks.hpp"
#include "wellclear/core/field_path.hpp"
#include "wellclear/core/vec2.hpp"

namespace wellclear::avoidance {

/// Gains of the law. Defaults are DESIGN.md §4.
struct LawParams {
  double k1 = 1.0;          ///< attraction gain k1 > 0 (eq. 16)
  double k2 = 1.0;          ///< barrier gain k2 > 0 (eq. 17)
  double epsilon = 1e-4;    ///< ε > 0 of eq. 17; small, so the safety area repels hard
  double epsilon_s = 0.01;  ///< ε_s of the smooth saturation (eq. 14)
  double gamma = 1.2;       ///< γ > 1: the barrier starts at γ r_s + r_k

  // Beyond the paper (docs/safety.md). Each is 0 = off; with both off the
  // command is the paper's, bit for bit.
  /// τ_c ≥ 0, s: fast intruders. The avoidance area of an obstacle closing
  /// at speed c = −d(‖ξ − ξ_k‖)/dt > 0 grows to r_a + τ_c c, so the vehicle
  /// turns τ_c seconds of closure earlier (DO-365's τmod: a distance
  /// threshold plus a time to closest approach). Needs the velocities.
  double closing_speed_tau_s = 0.0;
  /// τ_p ≥ 0, s: look-ahead. Each approaching obstacle also repels from where
  /// it will be relative to the vehicle at their closest approach within
  /// τ_p (both at constant velocity): the law's a(d*) (ξ − ξ_k)* at the
  /// predicted miss vector (ξ − ξ_k)* = (ξ − ξ_k) + w t*, w = v − v_k,
  /// t* = min(−(ξ − ξ_k)·w/‖w‖², τ_p), weighted by 1 − t*/τ_p. It pushes
  /// across the relative motion, out of the obstacle's way, before the
  /// obstacle is near (the predicted-conflict resolution of TCAS and
  /// DAIDALUS, on the paper's barrier). Needs the velocities.
  double look_ahead_s = 0.0;
  /// τ_f ≥ 0, s: the velocity-obstacle filter. When an obstacle (of those
  /// at least vo_filter_speed_ratio × v_m fast) would come within r_s + r_k
  /// of the vehicle within τ_f if the vehicle flew the law's command (both
  /// at constant velocity, on actual positions p = ξ − v/l, p_k = ξ_k −
  /// v_k/l), the command is replaced by the velocity closest to it that
  /// does not (velocity_obstacle.hpp ClosestVelocityOutside): the law's
  /// command is kept whenever it is safe over τ_f, as a control-barrier
  /// safety filter keeps a nominal command (Ames et al., "Control Barrier
  /// Functions: Theory and Applications", ECC 2019), with the truncated
  /// velocity obstacle of Fiorini and Shiller (1998) as the safe set. It
  /// turns the vehicle out of a fast intruder's way before the geometry is
  /// lost (the paper's law is reactive: Remark 6), and out of the gaps that
  /// close between several obstacles. Needs the velocities.
  double vo_filter_horizon_s = 0.0;
  /// ≥ 0: the filter takes the obstacles with ‖v_k‖ ≥ this × v_m (0: every
  /// obstacle; 1: those the paper's guarantee does not cover, Remark 6).
  double vo_filter_speed_ratio = 0.0;
  /// β ∈ [0, 1]: overtaking. For the nearest slower obstacle ahead on the way
  /// to the waypoint, a tangential component of at most β v_m, perpendicular
  /// to ξ − ξ_k, that takes the vehicle round it on the side it is already
  /// on, on its right when it is straight behind (14 CFR 91.113(f): an
  /// overtaking aircraft alters course to the right); zero inside the
  /// safety area and when nothing is ahead. Needs the velocities.
  double overtaking_gain = 0.0;

  /// Whether an extension is on (then ComputeCommand needs a Motion).
  [[nodiscard]] bool extended() const {
    return closing_speed_tau_s > 0.0 || look_ahead_s > 0.0 || vo_filter_horizon_s > 0.0 ||
           overtaking_gain > 0.0;
  }
};

/// What the law needs to know about the vehicle it commands.
struct VehicleParams {
  double max_speed_mps = 0.0;       ///< v_m > 0, the command bound (eq. 2)
  double gain_l = 0.0;              ///< l > 0 of the model p' = v, v' = −l (v − v_c) (eq. 1)
  double safety_radius_m = 0.0;     ///< r_s > 0 (eq. 8)
  double avoidance_radius_m = 0.0;  ///< r_a > γ r_s (eq. 9)
};

/// Outcome of checking parameters: every violated constraint of DESIGN.md §4
/// is one error naming the parameter and its value; warnings do not stop.
struct Validation {
  /// field: a LawParams or VehicleParams member; message starts with
  /// "field = value: " (wellclear/core/checks.hpp).
  using Issue = wellclear::Issue;
  std::vector<Issue> errors;
  std::vector<Issue> warnings;
  [[nodiscard]] bool ok() const { return errors.empty(); }
};

/// Whether `name` is a LawParams field (k1, k2, epsilon, epsilon_s, gamma and
/// the extensions' fields) rather than a VehicleParams one.
bool IsLawParameter(std::string_view name);

/// Where a Validate() issue lives under `owner` (the message holding both the
/// vehicle fields and its `law` block): owner.law.<field> for a law gain,
/// owner.<field> otherwise.
FieldPath IssueFieldPath(const Validation::Issue& issue, FieldPath owner);

/// Checks 1 < γ, γ r_s < r_a, ε > 0, 0 < ε_s ≤ tan67.5°/(tan67.5° sin45° − 1),
/// v_m > 0, l > 0, k1 > 0, k2 > 0, r_s > 0, τ_c, τ_p, τ_f and the filter's speed ratio ≥ 0, 0 ≤ β ≤
/// 1, every value finite (the checks of wellclear/core/checks.hpp); and warns when k2/(ε R²) < 10
/// v_m with R = γ r_s + r_k for the largest expected obstacle radius r_k (then the push inside the
/// safety area may not dominate v_m).
Validation Validate(const LawParams& law, const VehicleParams& vehicle,
                    double largest_obstacle_radius_m = 0.0);

/// Where the barrier of one obstacle acts, on d = ‖ξ − ξ_k‖.
struct BarrierRange {
  double inner_m;  ///< R = γ r_s + r_k: σ = 1 below, the singular part of V
  double outer_m;  ///< r_a + r_k: V = 0 from here (the avoidance area edge)
};

inline BarrierRange BarrierRangeFor(const VehicleParams& vehicle, const LawParams& law,
                                    double obstacle_radius_m) {
  return {law.gamma * vehicle.safety_radius_m + obstacle_radius_m,
          vehicle.avoidance_radius_m + obstacle_radius_m};
}

/// The barrier of paper eq. (17), with the bump's upper end at r_a + r_k
/// (DESIGN.md §4): V(d) = k2 σ(d, R, r_a + r_k) / ((1 + ε) d − R s(d/R, ε_s)).
/// For d ≤ 0 it returns +∞.
double Barrier(double distance_m, const BarrierRange& range, const LawParams& law);

/// ∂V/∂d, analytic. ≤ 0 everywhere (Property (i)).
double BarrierDerivative(double distance_m, const BarrierRange& range, const LawParams& law);

/// The repulsion gain a = −(∂V/∂d)/d of paper eq. (21): ≥ 0, zero for
/// d ≥ r_a + r_k, ≈ k2/(ε d³) deep inside (Remark 5). Distances below
/// kMinDistance_m are evaluated at kMinDistance_m so the gain stays finite.
double RepulsionGain(double distance_m, const BarrierRange& range, const LawParams& law);

/// Distance floor of RepulsionGain (1 µm): a finite gain however close.
inline constexpr double kMinDistance_m = 1e-6;

/// One obstacle as the law sees it: filtered position ξ_k (paper §II-A-3;
/// for another vehicle j, ξ_j = p_j + v_j/l_j) and radius r_k (for a vehicle,
/// its safety radius r_s,j).
struct FilteredObstacle {
  Vec2 filtered_position;
  double radius_m = 0.0;
};

/// Per-obstacle diagnostics of one command.
struct ObstacleTerm {
  double distance_m = 0.0;   ///< d = ‖ξ − ξ_k‖
  double clearance_m = 0.0;  ///< d − r_k: the paper keeps it above r_s
  double gain = 0.0;         ///< a_k (eq. 21); 0 when inactive
  bool active = false;       ///< inside the avoidance area: d < r_a + r_k + growth
  double growth_m = 0.0;     ///< τ_c × closing speed (0 unless closing_speed_tau_s)
};

/// What the extensions need beyond positions: ξ's velocity (the vehicle's
/// v, which ξ' = v_c follows) and each obstacle's v_k, in the obstacles' order.
struct Motion {
  Vec2 own_velocity = Vec2::Zero();
  std::span<const Vec2> obstacle_velocities;
};

/// The command and what a user wants to see of how it was formed.
struct CommandResult {
  Vec2 command = Vec2::Zero();     ///< v_c, ‖v_c‖ ≤ v_m (eq. 20)
  Vec2 attraction = Vec2::Zero();  ///< sat(k1 (ξ − p_wp), v_m): the waypoint term
  Vec2 repulsion = Vec2::Zero();   ///< Σ a_k (ξ − ξ_k) over active obstacles
  Vec2 tangential = Vec2::Zero();  ///< the overtaking term (0 unless overtaking_gain)
  Vec2 look_ahead = Vec2::Zero();  ///< the predicted repulsions (0 unless look_ahead_s)
  /// What the velocity-obstacle filter changed: v_c − the law's command (0
  /// unless vo_filter_horizon_s and an obstacle's VO held the command).
  Vec2 vo_filter = Vec2::Zero();
  /// Scratch of the filter: its obstacles on actual positions.
  std::vector<MovingObstacle> filter_obstacles;
  int overtaking_index = -1;        ///< the obstacle it goes round, −1 if none
  std::vector<ObstacleTerm> terms;  ///< one per obstacle, in input order
  int active_count = 0;             ///< obstacles inside the avoidance area
  int nearest_index = -1;           ///< obstacle with the smallest clearance, −1 if none
  double nearest_clearance_m = std::numeric_limits<double>::infinity();
};

/// The velocity command of paper eq. (20) summed over obstacles (§IV-E):
/// v_c = −sat( sat(k1 (ξ − p_wp), v_m) − Σ_k a_k (ξ − ξ_k) − T, v_m ),
/// T = 0 unless overtaking_gain (law.hpp LawParams, docs/safety.md), each
/// a_k with its area grown by closing_speed_tau_s.
/// `out` is reused across calls so a control loop does not allocate.
/// Preconditions (throw std::invalid_argument): Validate(law, vehicle).ok();
/// when law.extended(), a `motion` with one velocity per obstacle.
void ComputeCommand(const Vec2& filtered_position, const Vec2& waypoint,
                    std::span<const FilteredObstacle> obstacles, const VehicleParams& vehicle,
                    const LawParams& law, CommandResult& out, const Motion* motion = nullptr);

/// Convenience form of ComputeCommand that returns a fresh result.
CommandResult ComputeCommand(const Vec2& filtered_position, const Vec2& waypoint,
                             std::span<const FilteredObstacle> obstacles,
                             const VehicleParams& vehicle, const LawParams& law,
                             const Motion* motion = nullptr);

/// The overtaking term's weight on d = ‖ξ − ξ_k‖: 0 inside the safety area
/// (d ≤ r_s + r_k), rising smoothly to 1 at R = γ r_s + r_k, 1 beyond
/// (1 − σ(d, r_s + r_k, R)).
double OvertakingWeight(double distance_m, double safety_radius_m, double obstacle_radius_m,
                        const LawParams& law);

}  // namespace wellclear::avoidance
