#include "wellclear/tracking/cooperative.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <optional>
#include <tuple>
#include <unordered_map>
#include <utility>

#include "wellclear/tracking/assignment.hpp"
#include "wellclear/tracking/kalman.hpp"

namespace wellclear::tracking {
namespace {

bool Matchable(TrackStatus status) {
  return status == TrackStatus::kConfirmed || status == TrackStatus::kCoasting;
}

// d² = yᵀ S⁻¹ y of the two states (at one time), or none when S is singular.
std::optional<double> Distance2(const CvState& a, const CvState& b) {
  const Vec4 y = b.x - a.x;
  const Eigen::LDLT<Mat4> S(a.P + b.P);
  if (S.info() != Eigen::Success || !(S.vectorD().array() > 0.0).all()) return std::nullopt;
  return y.dot(S.solve(y));
}

}  // namespace

std::vector<VehicleMatch> MatchVehiclesToTracks(std::span<const Track> tracks,
                                                std::span<const VehicleReport> vehicles,
                                                const CooperativeGate& gate) {
  std::vector<VehicleMatch> matches;
  if (tracks.empty() || vehicles.empty()) return matches;

  StampNs reference_ns = vehicles.front().stamp_ns;
  for (const VehicleReport& v : vehicles) reference_ns = std::max(reference_ns, v.stamp_ns);
  for (const Track& t : tracks) {
    if (Matchable(t.status)) reference_ns = std::max(reference_ns, t.stamp_ns);
  }

  // Which live track already carries each id: that track is the vehicle's.
  std::unordered_map<std::string, int> owner;
  for (std::size_t i = 0; i < tracks.size(); ++i) {
    if (tracks[i].status != TrackStatus::kDeleted && !tracks[i].external_id.empty()) {
      owner.emplace(tracks[i].external_id, static_cast<int>(i));
    }
  }

  std::vector<CvState> track_states(tracks.size());
  std::vector<GaussianPoint> track_points(tracks.size());
  for (std::size_t i = 0; i < tracks.size(); ++i) {
    const Track& t = tracks[i];
    CvState& s = track_states[i];
    s.x << t.position, t.velocity;
    s.P = t.state_covariance;
    if (Matchable(t.status))
      Predict(s, NsToSeconds(reference_ns - t.stamp_ns), gate.process_noise_q);
    track_points[i] = {s.position(), s.position_covariance()};
  }
  std::vector<CvState> vehicle_states(vehicles.size());
  std::vector<GaussianPoint> vehicle_points(vehicles.size());
  for (std::size_t j = 0; j < vehicles.size(); ++j) {
    vehicle_states[j] = ReportStateAt(vehicles[j], reference_ns, gate);
    vehicle_points[j] = {vehicle_states[j].position(), vehicle_states[j].position_covariance()};
  }

  std::vector<GatedPair> pairs;
  for (const GatedPair& candidate : FindGatedPairs(track_points, vehicle_points, gate.gate)) {
    const Track& track = tracks[static_cast<std::size_t>(candidate.track)];
    const VehicleReport& vehicle = vehicles[static_cast<std::size_t>(candidate.plot)];
    if (!Matchable(track.status)) continue;
    const auto owned = owner.find(vehicle.vehicle_id);
    if (owned != owner.end() ? owned->second != candidate.track : !track.external_id.empty()) {
      continue;
    }
    const std::optional<double> d2 =
        Distance2(track_states[static_cast<std::size_t>(candidate.track)],
                  vehicle_states[static_cast<std::size_t>(candidate.plot)]);
    if (d2 && *d2 <= gate.gate) pairs.push_back({candidate.track, candidate.plot, *d2});
  }
  const Association association = AssociateGlobalNearestNeighbour(
      static_cast<int>(tracks.size()), static_cast<int>(vehicles.size()), pairs, gate.gate);
  for (std::size_t j = 0; j < vehicles.size(); ++j) {
    const int t = association.track_of_plot[j];
    if (t < 0) continue;
    double d2 = 0.0;
    for (const GatedPair& p : pairs) {
      if (p.track == t && p.plot == static_cast<int>(j)) d2 = p.distance2;
    }
    matches.push_back({static_cast<int>(j), t, d2});
  }
  return matches;
}

std::string_view TrackerOf(std::string_view track_id) {
  const std::size_t slash = track_id.rfind('/');
  return slash == std::string_view::npos ? std::string_view() : track_id.substr(0, slash);
}

std::optional<double> OwnReturnDistance2(const VehicleReport& report, const wellclear::Track& track,
                                         const CooperativeGate& gate) {
  if (!track.external_id.empty() || !Matchable(track.status)) return std::nullopt;
  const StampNs reference_ns = std::max(report.stamp_ns, track.stamp_ns);
  CvState t;
  t.x << track.position, track.velocity;
  t.P.topLeftCorner<2, 2>() = track.position_covariance;
  t.P.topRightCorner<2, 2>() = track.position_velocity_covariance;
  t.P.bottomLeftCorner<2, 2>() = track.position_velocity_covariance.transpose();
  t.P.bottomRightCorner<2, 2>() = track.velocity_covariance;
  Predict(t, NsToSeconds(reference_ns - track.stamp_ns), gate.process_noise_q);
  const std::optional<double> d2 = Distance2(t, ReportStateAt(report, reference_ns, gate));
  if (!d2 || *d2 > gate.gate) return std::nullopt;
  return d2;
}

std::vector<int> ChooseOwnReturns(std::vector<OwnReturnCandidate> candidates) {
  std::sort(candidates.begin(), candidates.end(),
            [](const OwnReturnCandidate& a, const OwnReturnCandidate& b) {
              return std::tie(a.distance2, a.tracker, a.vehicle, a.track) <
                     std::tie(b.distance2, b.tracker, b.vehicle, b.track);
            });
  std::vector<int> tracks;
  std::vector<std::pair<std::string_view, int>> vehicles_taken;  // (tracker, vehicle)
  for (const OwnReturnCandidate& c : candidates) {
    const std::pair<std::string_view, int> key(c.tracker, c.vehicle);
    if (std::find(tracks.begin(), tracks.end(), c.track) != tracks.end() ||
        std::find(vehicles_taken.begin(), vehicles_taken.end(), key) != vehicles_taken.end()) {
      continue;
    }
    tracks.push_back(c.track);
    vehicles_taken.push_back(key);
  }
  return tracks;
}

CvState ReportStateAt(const VehicleReport& report, StampNs stamp_ns, const CooperativeGate& gate) {
  const double var_p = gate.position_sigma_m * gate.position_sigma_m;
  const double var_v = gate.velocity_sigma_mps * gate.velocity_sigma_mps;
  const double dt = NsToSeconds(stamp_ns - report.stamp_ns);
  const Mat4 F = TransitionMatrix(dt);
  CvState s;
  s.x << report.position, report.velocity;
  s.x = F * s.x;
  s.P = F * Vec4(var_p, var_p, var_v, var_v).asDiagonal() * F.transpose() +
        ProcessNoise(std::abs(dt), gate.process_noise_q);
  return s;
}

void MarkFused(Track& track, const std::string& vehicle_id) {
  track.external_id = vehicle_id;
  track.source = TrackSource::kFused;
}

}  // namespace wellclear::tracking
