#pragma once

// Tracks of another surveillance processor (an SDPS's ASTERIX CAT062
// system tracks) next to ours: associated track to track and fused, never
// filtered again as plots — a system track is itself a filter's output, its
// errors correlated from one update to the next, and feeding it to our
// Kalman filter as measurements would make our covariance overconfident.
//
// Each cycle (Fuse), every system track heard within max_age_s is
// predicted to `now` with the constant-velocity model, then
//   1. associated by identity: the aircraft address of the system track
//      (its external_id) equals one of our tracks' external_id;
//   2. else by gating: the nearest of our tracks (not yet taken) with
//      d² = Δpᵀ (P_ours + P_system)⁻¹ Δp ≤ gate;
//   3. else it is published as a track of its own (source SYSTEM, id
//      "S" + key), and disposed (DELETED once) when it ends (TSE), ages out
//      or is later associated.
// An associated pair is fused by covariance intersection (Julier and
// Uhlmann 1997) of the 4-dimensional states: P⁻¹ = ω P₁⁻¹ + (1 − ω) P₂⁻¹,
// x = P (ω P₁⁻¹ x₁ + (1 − ω) P₂⁻¹ x₂), ω ∈ [0, 1] minimising trace P (on a
// grid of 1/200; ½ when the estimates are equally good) — consistent
// whatever the unknown correlation of the two estimates. Our track is published with the fused
// state, source FUSED, and takes the system track's address and callsign when it has none, its
// altitude (with its datum) when it has none and its category when its own is unknown. A system
// track published on its own carries its altitude, datum and category. Pure: no clock.

#include <cstdint>
#include <map>
#include <optional>
#include <set>
#include <span>
#include <string>
#include <vector>

#include "wellclear/core/time.hpp"
#include "wellclear/core/vec2.hpp"
#include "wellclear/tracking/gating.hpp"
#include "wellclear/tracking/kalman.hpp"
#include "wellclear/tracking/types.hpp"

namespace wellclear::tracking {

/// One system track in our local frame.
struct SystemTrack {
  std::string key;        ///< unique per source track, e.g. "0-9-1234" (SAC-SIC-track number)
  std::string sensor_id;  ///< the source's name
  StampNs stamp_ns = 0;   ///< the time of the estimate
  Vec2 position = Vec2::Zero();
  Vec2 velocity = Vec2::Zero();
  Mat2 position_covariance = Mat2::Identity();  ///< m²
  Mat2 velocity_covariance = Mat2::Identity();  ///< (m/s)²
  std::string external_id;                      ///< ICAO hex of its aircraft address; empty = none
  std::string callsign;
  std::optional<double> altitude_m;  ///< m above the origin's height, in altitude_source's datum
  AltitudeSource altitude_source = AltitudeSource::kUnknown;  ///< kUnknown without altitude_m
  ObjectCategory category = ObjectCategory::kUnknown;         ///< what the source says it is
  bool ended = false;  ///< the source said this is the track's last message
};

struct SystemTrackConfig {
  double gate = kGate99Percent2Dof;  ///< χ² gate on d², 2 dof
  double max_age_s = 5.0;            ///< a system track not updated for longer is dropped
  double process_noise_q = 0.5;      ///< q of the prediction to `now`, m²/s³
  double radius_m = 30.0;            ///< r_k of a system track published on its own
};

struct SystemTrackCounters {
  std::int64_t updates = 0;            ///< Update calls
  std::int64_t fused_by_identity = 0;  ///< pairs per cycle, by address
  std::int64_t fused_by_gate = 0;      ///< pairs per cycle, by gating
  std::int64_t published_alone = 0;    ///< system tracks published as their own, per cycle
  std::int64_t ended = 0;              ///< tracks the source ended
  std::int64_t expired = 0;            ///< tracks dropped for age
  std::int64_t rejected = 0;           ///< not finite, or older than the stored one
};

class SystemTrackFusion {
 public:
  explicit SystemTrackFusion(SystemTrackConfig config = {});

  /// The newest estimate of a system track (an older one than stored is
  /// refused; `ended` removes it).
  void Update(const SystemTrack& track);

  /// Our tracks at `now` with the system tracks fused in, then the system
  /// tracks of no track of ours, and DELETED ones for those that stopped
  /// being published on their own.
  [[nodiscard]] std::vector<Track> Fuse(std::span<const Track> ours, StampNs now);

  [[nodiscard]] std::size_t size() const { return tracks_.size(); }
  [[nodiscard]] const SystemTrackCounters& counters() const { return counters_; }

 private:
  SystemTrackConfig config_;
  std::map<std::string, SystemTrack> tracks_;  // by key
  std::set<std::string> alone_;                // track ids published on their own last cycle
  SystemTrackCounters counters_;
};

/// Covariance intersection of two estimates (x₁, P₁), (x₂, P₂) of one
/// state, ω chosen to minimise the trace of the result.
CvState CovarianceIntersection(const CvState& a, const CvState& b);

}  // namespace wellclear::tracking
