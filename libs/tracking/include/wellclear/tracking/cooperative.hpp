#pragma once

// Cooperative vehicles: a vehicle that reports its own position and velocity
// (wellclear/vehicle_state) is also seen by the radars. The track that is
// that vehicle is found by a χ² test on position AND velocity, so a track
// that merely passes near the vehicle with another velocity is not taken for
// it. The matched track carries external_id = vehicle_id and source FUSED,
// so agents neither avoid themselves nor count a cooperative peer twice.
//
// Model: the vehicle report is a state (p, v) with covariance
// diag(σ_p² I, σ_v² I). Track and report are both predicted to the latest
// stamp among them with the constant-velocity model (kalman.hpp), and
//
//   y = x_vehicle − x_track,  S = P_vehicle + P_track,  d² = yᵀ S⁻¹ y ≤ g
//
// with g a χ² quantile for 4 degrees of freedom (kGate99Percent4Dof). The
// position part of d² alone is never larger than d², so the spatial grid of
// gating.hpp, run on positions with the same g, finds every candidate. Pairs
// are then assigned optimally (GNN, assignment.hpp).
//
// Once matched, the track follows the vehicle's own state: each report
// updates it as a measurement of the whole state (kalman.hpp
// UpdateFullState), so the track's prediction keeps up with manoeuvres that
// a constant-velocity model with a small q cannot follow, and the radar's
// returns of the vehicle keep associating with it instead of starting a
// second track — an obstacle right on top of the vehicle for agents and the
// monitor.
//
// Identity is sticky: a live track that carries a vehicle's id is the only
// track that vehicle can match, and it can match no other vehicle; a track
// with any other external_id (an ADS-B identity, another vehicle) is never
// a candidate. Only CONFIRMED and COASTING tracks are matched.

#include <span>
#include <string>
#include <vector>

#include "wellclear/tracking/gating.hpp"
#include "wellclear/tracking/kalman.hpp"
#include "wellclear/tracking/types.hpp"

namespace wellclear::tracking {

struct CooperativeGate {
  double position_sigma_m = 2.0;    ///< σ_p of a vehicle's self-reported position
  double velocity_sigma_mps = 1.0;  ///< σ_v of its self-reported velocity
  double gate = kGate99Percent4Dof;
  double process_noise_q = 1.0;  ///< q (m²/s³) to predict tracks and reports to one time
};

struct VehicleMatch {
  int vehicle = 0;  ///< index into the reports
  int track = 0;    ///< index into the tracks
  double distance2 = 0.0;
};

/// The optimal one-to-one matching of vehicles to tracks under the rules
/// above, sorted by vehicle.
std::vector<VehicleMatch> MatchVehiclesToTracks(std::span<const Track> tracks,
                                                std::span<const VehicleReport> vehicles,
                                                const CooperativeGate& gate);

/// A report as a state at `stamp_ns` (before or after its own stamp) under
/// the constant-velocity model: mean F(Δt) x, covariance
/// F diag(σ_p² I, σ_v² I) Fᵀ + Q(|Δt|, q).
CvState ReportStateAt(const VehicleReport& report, StampNs stamp_ns, const CooperativeGate& gate);

/// Marks a track as the vehicle's own: external_id = vehicle_id, source FUSED.
void MarkFused(Track& track, const std::string& vehicle_id);

}  // namespace wellclear::tracking
