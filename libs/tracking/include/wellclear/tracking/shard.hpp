#pragma once

// The border rule of tracker shards (issue 23, `wellclear-tracker --sectors
// i0:i1,j0:j1`): trackers per radar coverage, each owning a block of
// airspace cells, publish one track per object where their coverages
// overlap, and never leave an object they both see without a track.
//
// A shard tracks every plot of its sensors, wherever it is, and publishes
// its track T of an object
// - always while T is in its block;
// - while T is in the ring of cells around its block, unless another
//   shard's track U of the same object is on the bus and outside this
//   block (so in another shard's, which publishes U: a track in its own
//   block is always published) — then it yields: T is deleted on the bus;
// - never beyond the ring.
// "The same object": the same external id (ICAO address, vehicle id) when
// both tracks carry one, else within the χ² gate of each other,
// d² = Δᵀ (P_T + P_U)⁻¹ Δ ≤ gate with U propagated to T's time.
//
// So an object crossing a border is published by the shard it leaves until
// the shard it enters has a track of it, and then by that shard alone. An
// object riding a border can have a track from each side (each estimate in
// its own shard's block): a duplicate within the estimates' noise, never a
// gap. Two shards yield to each other only when both estimates lie outside
// both blocks, in a third shard's block — which publishes its own track, if
// its sensors see the object.

#include <map>
#include <string>

#include "wellclear/core/messages.hpp"
#include "wellclear/core/sectors.hpp"
#include "wellclear/tracking/gating.hpp"
#include "wellclear/tracking/types.hpp"

namespace wellclear::tracking {

class TrackShard {
 public:
  /// `own_prefix`: the ids of this shard's tracks ("<service_id>/"); peer
  /// tracks older than `peer_max_age_s` are forgotten.
  TrackShard(SectorGrid grid, SectorBlock block, std::string own_prefix,
             double gate = kGate99Percent2Dof, double peer_max_age_s = 1.0);

  /// A track from the bus; this shard's own are ignored, a DELETED one is
  /// forgotten.
  void OnBusTrack(const wellclear::Track& track);

  /// Whether this shard publishes its track `t` at `now`.
  [[nodiscard]] bool Publishes(const tracking::Track& t, StampNs now) const;

  /// Forgets peer tracks older than the maximum age at `now`.
  void Expire(StampNs now);

  [[nodiscard]] std::size_t peers() const { return peers_.size(); }
  [[nodiscard]] const SectorBlock& block() const { return block_; }

 private:
  [[nodiscard]] bool SameObject(const tracking::Track& t, const wellclear::Track& u) const;

  SectorGrid grid_;
  SectorBlock block_;
  SectorBlock ring_;
  std::string own_prefix_;
  double gate_;
  std::int64_t peer_max_age_ns_;
  std::map<std::string, wellclear::Track> peers_;  // by track_id
};

}  // namespace wellclear::tracking
