#pragma once

// The velocity command of the paper (eq. 20 extended to several obstacles,
// §IV-E) and its barrier function (eq. 17). DESIGN.md §4 is the contract.

#include <limits>
#include <span>
#include <string>
#include <string_view>
#include <vector>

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

/// Whether `name` is a LawParams field (k1, k2, epsilon, epsilon_s, gamma)
/// rather than a VehicleParams one.
bool IsLawParameter(std::string_view name);

/// Where a Validate() issue lives under `owner` (the message holding both the
/// vehicle fields and its `law` block): owner.law.<field> for a law gain,
/// owner.<field> otherwise.
FieldPath IssueFieldPath(const Validation::Issue& issue, FieldPath owner);

/// Checks 1 < γ, γ r_s < r_a, ε > 0, 0 < ε_s ≤ tan67.5°/(tan67.5° sin45° − 1),
/// v_m > 0, l > 0, k1 > 0, k2 > 0, r_s > 0, every value finite (the checks of
/// wellclear/core/checks.hpp); and warns when
/// k2/(ε R²) < 10 v_m with R = γ r_s + r_k for the largest expected obstacle
/// radius r_k (then the push inside the safety area may not dominate v_m).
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
  bool active = false;       ///< inside the avoidance area: d < r_a + r_k
};

/// The command and what a user wants to see of how it was formed.
struct CommandResult {
  Vec2 command = Vec2::Zero();      ///< v_c, ‖v_c‖ ≤ v_m (eq. 20)
  Vec2 attraction = Vec2::Zero();   ///< sat(k1 (ξ − p_wp), v_m): the waypoint term
  Vec2 repulsion = Vec2::Zero();    ///< Σ a_k (ξ − ξ_k) over active obstacles
  std::vector<ObstacleTerm> terms;  ///< one per obstacle, in input order
  int active_count = 0;             ///< obstacles inside the avoidance area
  int nearest_index = -1;           ///< obstacle with the smallest clearance, −1 if none
  double nearest_clearance_m = std::numeric_limits<double>::infinity();
};

/// The velocity command of paper eq. (20) summed over obstacles (§IV-E):
/// v_c = −sat( sat(k1 (ξ − p_wp), v_m) − Σ_k a_k (ξ − ξ_k), v_m ).
/// `out` is reused across calls so a control loop does not allocate.
/// Preconditions (throw std::invalid_argument): Validate(law, vehicle).ok().
void ComputeCommand(const Vec2& filtered_position, const Vec2& waypoint,
                    std::span<const FilteredObstacle> obstacles, const VehicleParams& vehicle,
                    const LawParams& law, CommandResult& out);

/// Convenience form of ComputeCommand that returns a fresh result.
CommandResult ComputeCommand(const Vec2& filtered_position, const Vec2& waypoint,
                             std::span<const FilteredObstacle> obstacles,
                             const VehicleParams& vehicle, const LawParams& law);

}  // namespace wellclear::avoidance
