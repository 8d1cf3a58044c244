#include "wellclear/tracking/cooperative.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <unordered_map>

#include "wellclear/tracking/assignment.hpp"
#include "wellclear/tracking/kalman.hpp"

namespace wellclear::tracking {
namespace {

bool Matchable(const Track& track) {
  return track.status == TrackStatus::kConfirmed || track.status == TrackStatus::kCoasting;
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
    if (Matchable(t)) reference_ns = std::max(reference_ns, t.stamp_ns);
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
    if (Matchable(t)) Predict(s, NsToSeconds(reference_ns - t.stamp_ns), gate.process_noise_q);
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
    if (!Matchable(track)) continue;
    const auto owned = owner.find(vehicle.vehicle_id);
    if (owned != owner.end() ? owned->second != candidate.track : !track.external_id.empty()) {
      continue;
    }
    const CvState& a = track_states[static_cast<std::size_t>(candidate.track)];
    const CvState& b = vehicle_states[static_cast<std::size_t>(candidate.plot)];
    const Vec4 y = b.x - a.x;
    const Eigen::LDLT<Mat4> S(a.P + b.P);
    if (S.info() != Eigen::Success || !(S.vectorD().array() > 0.0).all()) continue;
    const double d2 = y.dot(S.solve(y));
    if (d2 <= gate.gate) pairs.push_back({candidate.track, candidate.plot, d2});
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
