#pragma once

// The "traditional" barrier the paper argues against in its Introduction,
// V = k2 / (‖p_i − p_j‖ − R), as a velocity command of the same shape as
// eq. (20), for side-by-side comparisons with the paper's law (wellclear-sim
// batch). It differs from the paper's law in exactly what the Introduction
// names:
// - it acts on the actual positions p and p_k, not on the filtered ξ and ξ_k
//   (the vehicle's inertia, v' = −l (v − v_c), is ignored);
// - its denominator d − R has a singularity at d = R (no ε, no smooth
//   saturation s): inside the separation distance the push k2/(d − R)² falls
//   off, so deep inside the attraction wins again.
// Everything else is the paper's: the same saturations, gains k1 and k2, the
// barrier range R = γ r_s + r_k and the avoidance-area cut-off by the bump σ
// at r_a + r_k (so V = 0 outside the avoidance area, as for eq. 17).

#include <span>

#include "wellclear/avoidance/combine.hpp"
#include "wellclear/avoidance/law.hpp"

namespace wellclear::avoidance {

/// The traditional barrier on the true distance d = ‖p − p_k‖:
/// V(d) = k2 σ(d, R, r_a + r_k) / (d − R); +∞ at d = R; k2/(d − R) < 0 inside.
double TraditionalBarrier(double distance_m, const BarrierRange& range, const LawParams& law);

/// Its repulsion gain a = −(∂V/∂d)/d = k2 (σ − σ' (d − R)) / ((d − R)² d): ≥ 0,
/// zero for d ≥ r_a + r_k, unbounded at d = R (evaluated kMinDistance_m from
/// R there, so it stays finite), ≈ k2/(R² d) deep inside.
double TraditionalRepulsionGain(double distance_m, const BarrierRange& range, const LawParams& law);

/// The command v_c = −sat( sat(k1 (p − p_wp), v_m) − Σ_k a_k (p − p_k), v_m )
/// with the traditional gains on the obstacles' true circles (centre p_k,
/// radius r_k). `out` is filled as ComputeCommand fills it, with distances
/// and clearances on actual positions. Preconditions (std::invalid_argument):
/// Validate(law, vehicle).ok().
void ComputeTraditionalCommand(const Vec2& position, const Vec2& waypoint,
                               std::span<const Circle> obstacles, const VehicleParams& vehicle,
                               const LawParams& law, CommandResult& out);

}  // namespace wellclear::avoidance
