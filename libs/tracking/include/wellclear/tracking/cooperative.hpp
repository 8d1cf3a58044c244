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

#include <optional>
#include <span>
#include <string>
#include <string_view>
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

// Own returns. A tracker fuses only the vehicles whose states it has; one
// that has not heard from a vehicle (a tracker shard whose host's link has
// just come back, before discovery brought the states) publishes the
// vehicle's own radar returns as a RADAR track on top of it. The consumers
// that do have the state — the monitor, the vehicle's agent — apply the
// rules above to the tracks they get: a CONFIRMED or COASTING track without
// external_id within a vehicle's gate is that vehicle's own return, unless
// the same tracker (TrackerOf) has a live track carrying the vehicle's id
// (identity is sticky: that tracker has made its choice); per tracker, one
// track per vehicle and one vehicle per track, the smallest d² first.

/// The tracker a bus track comes from: its track_id up to the last '/'
/// (wellclear-tracker's ids are "<service_id>/<n>"); empty when it has none.
std::string_view TrackerOf(std::string_view track_id);

/// The d² of the test above between the report and a bus track
/// (wellclear/track) without identity, when it passes; none otherwise. A track
/// without velocity_covariance (all 0: a writer older than it) is tested with
/// the report's σ alone.
std::optional<double> OwnReturnDistance2(const VehicleReport& report, const wellclear::Track& track,
                                         const CooperativeGate& gate);

struct OwnReturnCandidate {
  int vehicle = 0;           ///< the caller's index
  int track = 0;             ///< the caller's index
  std::string_view tracker;  ///< TrackerOf(the track's id)
  double distance2 = 0.0;    ///< OwnReturnDistance2
};

/// Of candidates whose vehicle has no live track of their tracker carrying
/// its id (the caller leaves the others out), the tracks that are own
/// returns: per tracker, one per vehicle and one vehicle per track, the
/// smallest d² first. The tracks' indices, in that order.
std::vector<int> ChooseOwnReturns(std::vector<OwnReturnCandidate> candidates);

/// A report as a state at `stamp_ns` (before or after its own stamp) under
/// the constant-velocity model: mean F(Δt) x, covariance
/// F diag(σ_p² I, σ_v² I) Fᵀ + Q(|Δt|, q).
CvState ReportStateAt(const VehicleReport& report, StampNs stamp_ns, const CooperativeGate& gate);

/// Marks a track as the vehicle's own: external_id = vehicle_id, source FUSED.
void MarkFused(Track& track, const std::string& vehicle_id);

}  // namespace wellclear::tracking
