#include "wellclear/tracking/shard.hpp"

#include <Eigen/LU>
#include <iterator>
#include <utility>

namespace wellclear::tracking {

TrackShard::TrackShard(SectorGrid grid, SectorBlock block, std::string own_prefix, double gate,
                       double peer_max_age_s)
    : grid_(grid),
      block_(block),
      ring_(block.WithRing()),
      own_prefix_(std::move(own_prefix)),
      gate_(gate),
      peer_max_age_ns_(SecondsToNs(peer_max_age_s)) {}

void TrackShard::OnBusTrack(const wellclear::Track& track) {
  if (track.track_id.starts_with(own_prefix_)) return;
  if (track.status == TrackStatus::kDeleted) {
    peers_.erase(track.track_id);
    return;
  }
  auto [it, inserted] = peers_.try_emplace(track.track_id, track);
  if (!inserted && track.stamp_ns >= it->second.stamp_ns) it->second = track;
}

void TrackShard::Expire(StampNs now) {
  std::erase_if(peers_,
                [&](const auto& kv) { return now - kv.second.stamp_ns > peer_max_age_ns_; });
}

bool TrackShard::SameObject(const tracking::Track& t, const wellclear::Track& u) const {
  if (!t.external_id.empty() && !u.external_id.empty()) return t.external_id == u.external_id;
  const Vec2 u_at = u.position + u.velocity * NsToSeconds(t.stamp_ns - u.stamp_ns);
  const Vec2 d = t.position - u_at;
  const Mat2 s = t.position_covariance + u.position_covariance;
  if (s.determinant() <= 0.0) return false;
  return d.dot(s.inverse() * d) <= gate_;
}

bool TrackShard::Publishes(const tracking::Track& t, StampNs now) const {
  const SectorCell cell = grid_.CellOf(t.position);
  if (block_.Contains(cell)) return true;
  if (!ring_.Contains(cell)) return false;
  for (const auto& [id, u] : peers_) {
    if (now - u.stamp_ns > peer_max_age_ns_) continue;
    if (!block_.Contains(grid_.CellOf(u.position)) && SameObject(t, u)) return false;
  }
  return true;
}

}  // namespace wellclear::tracking
