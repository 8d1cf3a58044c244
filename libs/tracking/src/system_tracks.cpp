#include "wellclear/tracking/system_tracks.hpp"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

namespace wellclear::tracking {
namespace {

constexpr int kOmegaSteps = 100;  // ω in steps of 1/200

bool Finite(const SystemTrack& t) {
  return t.position.allFinite() && t.velocity.allFinite() && t.position_covariance.allFinite() &&
         t.velocity_covariance.allFinite();
}

CvState StateOf(const SystemTrack& t) {
  CvState s;
  s.x << t.position, t.velocity;
  s.P = Mat4::Zero();
  s.P.topLeftCorner<2, 2>() = t.position_covariance;
  s.P.bottomRightCorner<2, 2>() = t.velocity_covariance;
  return s;
}

CvState StateOf(const Track& t) {
  CvState s;
  s.x << t.position, t.velocity;
  s.P = t.state_covariance;
  if (s.P.isZero()) {  // a track without its full covariance: its position's, velocity unknown
    s.P.topLeftCorner<2, 2>() = t.position_covariance;
    s.P.bottomRightCorner<2, 2>() = Mat2::Identity() * 100.0;
  }
  return s;
}

double Trace(const Mat4& a_inv, const Mat4& b_inv, double w) {
  return (w * a_inv + (1.0 - w) * b_inv).inverse().trace();
}

}  // namespace

CvState CovarianceIntersection(const CvState& a, const CvState& b) {
  const Mat4 a_inv = a.P.inverse();
  const Mat4 b_inv = b.P.inverse();
  // ω on a grid of 1/200 from ½ outwards, a later one taken only when
  // strictly better: equal estimates (any ω is as good) give the mean.
  double w = 0.5;
  double best = Trace(a_inv, b_inv, w);
  for (int k = 1; k <= kOmegaSteps; ++k) {
    for (const double candidate : {0.5 - 0.5 * k / kOmegaSteps, 0.5 + 0.5 * k / kOmegaSteps}) {
      const double trace = Trace(a_inv, b_inv, candidate);
      if (trace < best * (1.0 - 1e-12)) {
        best = trace;
        w = candidate;
      }
    }
  }
  CvState out;
  out.P = (w * a_inv + (1.0 - w) * b_inv).inverse();
  out.x = out.P * (w * a_inv * a.x + (1.0 - w) * b_inv * b.x);
  return out;
}

SystemTrackFusion::SystemTrackFusion(SystemTrackConfig config) : config_(config) {}

void SystemTrackFusion::Update(const SystemTrack& track) {
  ++counters_.updates;
  if (!Finite(track) || track.key.empty()) {
    ++counters_.rejected;
    return;
  }
  const auto it = tracks_.find(track.key);
  if (it != tracks_.end() && track.stamp_ns < it->second.stamp_ns) {
    ++counters_.rejected;
    return;
  }
  if (track.ended) {
    ++counters_.ended;
    if (it != tracks_.end()) tracks_.erase(it);
    return;
  }
  tracks_.insert_or_assign(track.key, track);
}

std::vector<Track> SystemTrackFusion::Fuse(std::span<const Track> ours, StampNs now) {
  std::erase_if(tracks_, [&](const auto& kv) {
    const bool old = NsToSeconds(now - kv.second.stamp_ns) > config_.max_age_s;
    counters_.expired += old ? 1 : 0;
    return old;
  });
  std::vector<Track> out(ours.begin(), ours.end());
  std::vector<char> taken(out.size(), 0);
  std::set<std::string> alone;
  std::vector<Track> alone_tracks;
  for (const auto& [key, system] : tracks_) {
    CvState s = StateOf(system);
    if (now > system.stamp_ns)
      Predict(s, NsToSeconds(now - system.stamp_ns), config_.process_noise_q);
    // 1. identity, 2. the nearest in the gate.
    std::optional<std::size_t> match;
    bool by_identity = false;
    for (std::size_t i = 0; i < out.size() && !system.external_id.empty(); ++i) {
      if (!taken[i] && out[i].status != TrackStatus::kDeleted &&
          out[i].external_id == system.external_id) {
        match = i;
        by_identity = true;
        break;
      }
    }
    if (!match) {
      double best = config_.gate;
      for (std::size_t i = 0; i < out.size(); ++i) {
        if (taken[i] || out[i].status == TrackStatus::kDeleted) continue;
        // An identified track of another identity is another aircraft.
        if (!system.external_id.empty() && !out[i].external_id.empty()) continue;
        const double d2 = MahalanobisSquared(s.position() - out[i].position,
                                             s.position_covariance() + out[i].position_covariance);
        if (d2 <= best) {
          best = d2;
          match = i;
        }
      }
    }
    if (match) {
      Track& t = out[*match];
      taken[*match] = 1;
      const CvState fused = CovarianceIntersection(StateOf(t), s);
      t.position = fused.position();
      t.velocity = fused.velocity();
      t.position_covariance = fused.position_covariance();
      t.state_covariance = fused.P;
      t.source = TrackSource::kFused;
      if (t.external_id.empty()) t.external_id = system.external_id;
      if (t.callsign.empty()) t.callsign = system.callsign;
      if (!t.altitude_m && system.altitude_m) {
        t.altitude_m = system.altitude_m;
        t.altitude_source = system.altitude_source;
      }
      if (t.category == ObjectCategory::kUnknown) t.category = system.category;
      ++(by_identity ? counters_.fused_by_identity : counters_.fused_by_gate);
      continue;
    }
    Track t;
    t.track_id = "S" + key;
    t.stamp_ns = now;
    t.source = TrackSource::kSystem;
    t.external_id = system.external_id;
    t.callsign = system.callsign;
    t.position = s.position();
    t.velocity = s.velocity();
    t.position_covariance = s.position_covariance();
    t.state_covariance = s.P;
    t.radius_m = config_.radius_m;
    t.altitude_m = system.altitude_m;
    if (system.altitude_m) t.altitude_source = system.altitude_source;
    t.category = system.category;
    t.status = TrackStatus::kConfirmed;
    t.quality = 1.0;
    t.source_stamp_ns = system.stamp_ns;
    alone.insert(t.track_id);
    alone_tracks.push_back(std::move(t));
    ++counters_.published_alone;
  }
  for (Track& t : alone_tracks) out.push_back(std::move(t));
  for (const std::string& id : alone_) {
    if (alone.contains(id)) continue;
    Track gone;
    gone.track_id = id;
    gone.stamp_ns = now;
    gone.source = TrackSource::kSystem;
    gone.status = TrackStatus::kDeleted;
    out.push_back(std::move(gone));
  }
  alone_ = std::move(alone);
  return out;
}

}  // namespace wellclear::tracking
