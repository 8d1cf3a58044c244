#include "wellclear/tracking/tracker.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <utility>

#include "wellclear/core/checks.hpp"
#include "wellclear/core/format.hpp"
#include "wellclear/tracking/assignment.hpp"

namespace wellclear::tracking {
namespace {

// A plot with a reported velocity: one update of the whole state, z = (p, v),
// R = diag(R_p, R_v). False (state unchanged) when S is not positive definite.
bool UpdatePositionAndVelocity(CvState& filter, const Plot& plot) {
  Vec4 z;
  z << plot.position, *plot.velocity;
  Mat4 R = Mat4::Zero();
  R.topLeftCorner<2, 2>() = plot.covariance;
  R.bottomRightCorner<2, 2>() = plot.velocity_covariance;
  return std::isfinite(UpdateFullState(filter, z, R));
}

// The sources whose positions a transponder-equipped aircraft gives: its
// own ADS-B, or a multilateration of its replies.
bool IsTransponderSource(TrackSource s) {
  return s == TrackSource::kAdsb || s == TrackSource::kMlat;
}

void Require(std::vector<ConfigIssue>& issues, std::optional<ConfigIssue> issue) {
  if (issue) issues.push_back(std::move(*issue));
}
// The integer counts, which the number checks do not cover.
void Require(std::vector<ConfigIssue>& issues, bool ok, const std::string& field, double value,
             const char* why) {
  if (!ok) issues.push_back(MakeIssue(field, value, why));
}

// Why a 2×2 noise covariance (named `what`) cannot be used, or empty.
std::string CovarianceProblem(const Mat2& R, const char* what) {
  if (!R.allFinite()) return std::string(what) + " is not finite";
  const double scale = std::max(std::abs(R(0, 1)), std::abs(R(1, 0)));
  if (std::abs(R(0, 1) - R(1, 0)) > 1e-9 * std::max(scale, 1.0)) {
    return std::string(what) + " is not symmetric (" + FormatNumber(R(0, 1)) + " vs " +
           FormatNumber(R(1, 0)) + ")";
  }
  if (!(R(0, 0) > 0.0) || !(R(0, 0) * R(1, 1) - R(0, 1) * R(1, 0) > 0.0)) {
    return std::string(what) + " [" + FormatNumber(R(0, 0)) + " " + FormatNumber(R(0, 1)) + "; " +
           FormatNumber(R(1, 0)) + " " + FormatNumber(R(1, 1)) + "] is not positive definite";
  }
  return {};
}

// Why a plot cannot be used, or empty.
std::string PlotProblem(const Plot& plot) {
  if (!plot.position.allFinite()) return "position is not finite";
  if (std::string p = CovarianceProblem(plot.covariance, "covariance"); !p.empty()) return p;
  if (plot.velocity) {
    if (!plot.velocity->allFinite()) return "velocity is not finite";
    if (std::string p = CovarianceProblem(plot.velocity_covariance, "velocity_covariance");
        !p.empty())
      return p;
  }
  if (plot.radius_m && !(std::isfinite(*plot.radius_m) && *plot.radius_m >= 0.0)) {
    return "radius_m = " + FormatNumber(*plot.radius_m) + " is not a finite value >= 0";
  }
  return {};
}

}  // namespace

double DefaultRadii::For(TrackSource source) const {
  switch (source) {
    case TrackSource::kRadar:
      return radar_m;
    case TrackSource::kAdsb:
      return adsb_m;
    case TrackSource::kRemoteId:
      return remote_id_m;
    case TrackSource::kFused:
      return fused_m;
    case TrackSource::kSimulated:
      return simulated_m;
    case TrackSource::kMlat:    // transponder-equipped aircraft, like ADS-B ones
    case TrackSource::kSystem:  // another processor's tracks: of transponder aircraft mostly
      return adsb_m;
  }
  return radar_m;
}

std::vector<ConfigIssue> CheckTrackerConfig(const TrackerConfig& c) {
  std::vector<ConfigIssue> issues;
  Require(issues, CheckNonNegative("process_noise_q", c.process_noise_q,
                                   "must be a finite value >= 0 (m²/s³)"));
  Require(issues, CheckNonNegative("vertical_process_noise_q", c.vertical_process_noise_q,
                                   "must be a finite value >= 0 (m²/s³)"));
  Require(issues, CheckPositive("gate", c.gate, "must be a finite chi-square value > 0"));
  Require(issues, CheckNonNegative("ambiguity_margin", c.ambiguity_margin,
                                   "must be a finite value >= 0 (0 = off)"));
  Require(issues, CheckNonNegative("initiation_exclusion_gate", c.initiation_exclusion_gate,
                                   "must be a finite value >= 0 (0 = off)"));
  Require(issues, CheckPositive("initial_velocity_sigma_mps", c.initial_velocity_sigma_mps));
  Require(issues, c.confirm_window >= 1 && c.confirm_window <= 32, "confirm_window",
          c.confirm_window, "must be in 1..32");
  Require(issues, c.confirm_hits >= 1 && c.confirm_hits <= c.confirm_window, "confirm_hits",
          c.confirm_hits, "must be in 1..confirm_window");
  Require(issues, c.coast_after_misses >= 1, "coast_after_misses", c.coast_after_misses,
          "must be >= 1");
  Require(issues, CheckPositive("identified_coast_after_s", c.identified_coast_after_s));
  Require(issues, CheckPositive("coast_time_s", c.coast_time_s, "must be a finite value > 0"));
  const std::pair<const char*, double> radii[] = {
      {"default_radius.radar_m", c.default_radius.radar_m},
      {"default_radius.adsb_m", c.default_radius.adsb_m},
      {"default_radius.remote_id_m", c.default_radius.remote_id_m},
      {"default_radius.fused_m", c.default_radius.fused_m},
      {"default_radius.simulated_m", c.default_radius.simulated_m}};
  for (const auto& [field, value] : radii) Require(issues, CheckNonNegative(field, value));
  Require(issues, CheckNonNegative("grid_cell_m", c.grid_cell_m, "must be >= 0 (0 = automatic)"));
  Require(issues, CheckPositive("cooperative.position_sigma_m", c.cooperative.position_sigma_m));
  Require(issues,
          CheckPositive("cooperative.velocity_sigma_mps", c.cooperative.velocity_sigma_mps));
  Require(issues, CheckPositive("cooperative.gate", c.cooperative.gate,
                                "must be a finite chi-square value > 0"));
  return issues;
}

Tracker::Tracker(TrackerConfig config) : config_(std::move(config)) {
  const std::vector<ConfigIssue> issues = CheckTrackerConfig(config_);
  if (!issues.empty()) {
    std::string message = "Tracker: invalid configuration:";
    for (const ConfigIssue& issue : issues) message += " " + issue.message + ";";
    throw std::invalid_argument(message);
  }
  config_.cooperative.process_noise_q = config_.process_noise_q;
}

std::vector<Error> Tracker::Update(std::span<const Plot> plots, StampNs now_ns) {
  std::vector<Error> errors = Ingest(plots);
  EndScan(now_ns);
  return errors;
}

void Tracker::EndScan(StampNs now_ns) {
  EraseDeleted();
  ++counters_.scans;
  Manage(now_ns);
  for (Entry& e : tracks_) e.hit = false;
  RebuildView();
}

std::vector<Error> Tracker::Ingest(std::span<const Plot> plots) {
  EraseDeleted();
  counters_.plots_in += static_cast<std::int64_t>(plots.size());
  for (Entry& e : tracks_) e.touched = false;

  std::vector<Error> errors;
  std::vector<int> valid;
  valid.reserve(plots.size());
  for (std::size_t i = 0; i < plots.size(); ++i) {
    const Plot& plot = plots[i];
    std::string problem = PlotProblem(plot);
    if (problem.empty() && any_stamp_ && plot.stamp_ns < latest_stamp_ns_) {
      problem = "stamp_ns = " + std::to_string(plot.stamp_ns) +
                " is older than plots already processed (" + std::to_string(latest_stamp_ns_) +
                "); plots must come in time order";
    }
    if (!problem.empty()) {
      errors.push_back(
          {"plot " + std::to_string(i) + " from sensor '" + plot.sensor_id + "': " + problem});
      continue;
    }
    valid.push_back(static_cast<int>(i));
  }
  counters_.plots_rejected += static_cast<std::int64_t>(errors.size());

  std::stable_sort(valid.begin(), valid.end(), [&](int a, int b) {
    return plots[static_cast<std::size_t>(a)].stamp_ns <
           plots[static_cast<std::size_t>(b)].stamp_ns;
  });
  for (std::size_t begin = 0; begin < valid.size();) {
    const StampNs stamp = plots[static_cast<std::size_t>(valid[begin])].stamp_ns;
    std::size_t end = begin;
    while (end < valid.size() && plots[static_cast<std::size_t>(valid[end])].stamp_ns == stamp)
      ++end;
    ProcessGroup(plots, std::span<const int>(valid).subspan(begin, end - begin), stamp);
    latest_stamp_ns_ = stamp;
    any_stamp_ = true;
    begin = end;
  }
  updated_.clear();
  for (const Entry& e : tracks_) {
    if (e.touched) updated_.push_back(ViewOf(e));
  }
  return errors;
}

void Tracker::ProcessGroup(std::span<const Plot> plots, std::span<const int> group,
                           StampNs stamp_ns) {
  std::vector<std::size_t> established;
  std::vector<std::size_t> tentative;
  established.reserve(tracks_.size());
  for (std::size_t i = 0; i < tracks_.size(); ++i) {
    Entry& e = tracks_[i];
    if (e.track.status == TrackStatus::kDeleted) continue;
    if (e.track.stamp_ns < stamp_ns) {
      Predict(e.filter, NsToSeconds(stamp_ns - e.track.stamp_ns), config_.process_noise_q);
      e.track.stamp_ns = stamp_ns;
    }
    (e.track.status == TrackStatus::kTentative ? tentative : established).push_back(i);
  }

  // Identified reports of a known identity: straight to their track.
  std::vector<int> open;
  open.reserve(group.size());
  for (const int index : group) {
    const Plot& plot = plots[static_cast<std::size_t>(index)];
    if (!plot.external_id.empty()) {
      auto it = by_external_id_.find(plot.external_id);
      if (it == by_external_id_.end() && !plot.previous_external_id.empty()) {
        // The object's identity became known (a Remote ID Basic ID after
        // the MAC): its track takes the new one.
        if (const auto old = by_external_id_.find(plot.previous_external_id);
            old != by_external_id_.end()) {
          const std::size_t i = old->second;
          by_external_id_.erase(old);
          tracks_[i].track.external_id = plot.external_id;
          it = by_external_id_.emplace(plot.external_id, i).first;
        }
      }
      if (it != by_external_id_.end()) {
        ApplyPlot(tracks_[it->second], plot);
        ++counters_.plots_used;
        continue;
      }
    }
    open.push_back(index);
  }

  // Established tracks choose first; tentative ones get what is left. A
  // tentative track's gate is wide (its velocity is barely known), so in one
  // competition it would win the plots of a confirmed track next to it — the
  // duplicate a true plot just outside the 99 % gate starts — and the two
  // would then share the target's plots for good.
  std::vector<int> left_over;
  Associate(plots, open, established, left_over);
  std::vector<int> for_tentative;
  for_tentative.swap(left_over);
  Associate(plots, for_tentative, tentative, left_over);

  // New identities first; then the leftovers that are their primary returns.
  const std::size_t first_new = tracks_.size();
  std::vector<int> unidentified;
  for (const int index : left_over) {
    const Plot& plot = plots[static_cast<std::size_t>(index)];
    if (plot.external_id.empty()) {
      unidentified.push_back(index);
      continue;
    }
    const auto it = by_external_id_.find(plot.external_id);
    if (it != by_external_id_.end()) {  // the same identity twice in one group
      ApplyPlot(tracks_[it->second], plot);
      ++counters_.plots_used;
    } else {
      StartTrack(plot);
    }
  }
  std::vector<std::size_t> new_identified;
  for (std::size_t i = first_new; i < tracks_.size(); ++i) new_identified.push_back(i);
  left_over.clear();
  Associate(plots, unidentified, new_identified, left_over);
  ExcludeStrays(plots, established, left_over);
  for (const int index : left_over) StartTrack(plots[static_cast<std::size_t>(index)]);
}

void Tracker::GatePairs(std::span<const Plot> plots, std::span<const int> candidates,
                        std::span<const std::size_t> track_indices, double gate) {
  gate_tracks_.clear();
  for (const std::size_t i : track_indices) {
    const CvState& s = tracks_[i].filter;
    gate_tracks_.push_back({s.position(), s.position_covariance()});
  }
  gate_plots_.clear();
  for (const int index : candidates) {
    const Plot& plot = plots[static_cast<std::size_t>(index)];
    gate_plots_.push_back({plot.position, plot.covariance});
  }
  pairs_ = FindGatedPairs(gate_tracks_, gate_plots_, gate, {config_.grid_cell_m});
}

void Tracker::ExcludeStrays(std::span<const Plot> plots, std::span<const std::size_t> established,
                            std::vector<int>& left_over) {
  if (config_.initiation_exclusion_gate <= 0.0 || established.empty() || left_over.empty()) return;
  GatePairs(plots, left_over, established, config_.initiation_exclusion_gate);
  std::vector<char> stray(left_over.size(), 0);
  for (const GatedPair& p : pairs_) stray[static_cast<std::size_t>(p.plot)] = 1;
  std::size_t kept = 0;
  for (std::size_t k = 0; k < left_over.size(); ++k) {
    if (stray[k]) {
      ++counters_.plots_excluded;
    } else {
      left_over[kept++] = left_over[k];
    }
  }
  left_over.resize(kept);
}

void Tracker::Associate(std::span<const Plot> plots, std::span<const int> candidates,
                        std::span<const std::size_t> track_indices, std::vector<int>& left_over) {
  if (track_indices.empty() || candidates.empty()) {
    left_over.insert(left_over.end(), candidates.begin(), candidates.end());
    return;
  }
  GatePairs(plots, candidates, track_indices, config_.gate);
  // An identified plot may not join a track that has an identity: it would
  // be another one (its own would have taken it directly).
  std::erase_if(pairs_, [&](const GatedPair& p) {
    const Plot& plot =
        plots[static_cast<std::size_t>(candidates[static_cast<std::size_t>(p.plot)])];
    const Entry& e = tracks_[track_indices[static_cast<std::size_t>(p.track)]];
    return !plot.external_id.empty() && !e.track.external_id.empty();
  });
  const Association association = AssociateGlobalNearestNeighbour(
      static_cast<int>(track_indices.size()), static_cast<int>(candidates.size()), pairs_,
      config_.gate, config_.ambiguity_margin);
  for (std::size_t k = 0; k < candidates.size(); ++k) {
    const Plot& plot = plots[static_cast<std::size_t>(candidates[k])];
    const int track = association.track_of_plot[k];
    if (track < 0) {
      left_over.push_back(candidates[k]);
      continue;
    }
    if (association.ambiguous_plot[k]) {
      ++counters_.plots_ambiguous;
      continue;
    }
    ApplyPlot(tracks_[track_indices[static_cast<std::size_t>(track)]], plot);
    ++counters_.plots_used;
  }
}

void Tracker::ApplyPlot(Entry& entry, const Plot& plot) {
  if (entry.track.stamp_ns < plot.stamp_ns) {
    Predict(entry.filter, NsToSeconds(plot.stamp_ns - entry.track.stamp_ns),
            config_.process_noise_q);
    entry.track.stamp_ns = plot.stamp_ns;
  }
  if (!plot.velocity || !UpdatePositionAndVelocity(entry.filter, plot)) {
    tracking::Update(entry.filter, plot.position, plot.covariance);
  }
  entry.last_update_ns = plot.stamp_ns;
  entry.hit = true;
  entry.touched = true;
  // A hit ends coasting at once (Manage would say the same at the scan's end).
  if (entry.track.status == TrackStatus::kCoasting) entry.track.status = TrackStatus::kConfirmed;
  Track& t = entry.track;
  t.source_stamp_ns = plot.stamp_ns;
  if (!plot.external_id.empty()) {
    if (t.external_id.empty() && !by_external_id_.contains(plot.external_id)) {
      t.external_id = plot.external_id;
      t.source = plot.source;
      const auto index = static_cast<std::size_t>(&entry - tracks_.data());
      by_external_id_.emplace(t.external_id, index);
      if (t.status == TrackStatus::kTentative && config_.confirm_identified) {
        t.status = TrackStatus::kConfirmed;
        ++counters_.tracks_confirmed;
      }
    }
    if (t.external_id == plot.external_id) {
      entry.identified = true;
      // A transponder aircraft's positions come from its own ADS-B or from
      // multilateration, one report to the next: the track says which its
      // newest came from.
      if (IsTransponderSource(t.source) && IsTransponderSource(plot.source)) t.source = plot.source;
    }
  }
  if (!plot.callsign.empty()) t.callsign = plot.callsign;
  ApplyAltitude(entry, plot);
  if (plot.radius_m) t.radius_m = *plot.radius_m;
  if (plot.operator_position) t.operator_position = plot.operator_position;
}

// The plot's altitude into the track's vertical filter (a plot out of
// order for it is left out), its datum and what it says the object is.
void Tracker::ApplyAltitude(Entry& entry, const Plot& plot) const {
  Track& t = entry.track;
  if (plot.category != ObjectCategory::kUnknown) t.category = plot.category;
  if (!plot.altitude_m) return;
  if (!entry.vertical.initialised())
    entry.vertical = VerticalFilter(config_.vertical_process_noise_q);
  VerticalMeasurement m;
  m.stamp_ns = plot.stamp_ns;
  m.altitude_m = *plot.altitude_m;
  m.altitude_sigma_m = plot.altitude_sigma_m;
  m.vertical_speed_mps = plot.vertical_speed_mps;
  if (entry.vertical.Update(m)) {
    t.altitude_source = plot.altitude_source;
    t.altitude_m = entry.vertical.altitude_m();
  }
}

void Tracker::StartTrack(const Plot& plot) {
  Entry e;
  e.filter = InitialState(plot.position, plot.covariance, config_.initial_velocity_sigma_mps);
  if (plot.velocity) {
    // A reported velocity: the track knows it from its first plot.
    e.filter.x.tail<2>() = *plot.velocity;
    e.filter.P.bottomRightCorner<2, 2>() = plot.velocity_covariance;
  }
  e.last_update_ns = plot.stamp_ns;
  e.hit = true;
  e.touched = true;
  Track& t = e.track;
  t.track_id = config_.track_id_prefix + std::to_string(next_serial_++);
  t.stamp_ns = plot.stamp_ns;
  t.source_stamp_ns = plot.stamp_ns;
  t.source = plot.source;
  t.callsign = plot.callsign;
  ApplyAltitude(e, plot);
  t.operator_position = plot.operator_position;
  t.radius_m = plot.radius_m ? *plot.radius_m : config_.default_radius.For(plot.source);
  t.status = TrackStatus::kTentative;
  if (!plot.external_id.empty()) {
    t.external_id = plot.external_id;
    e.identified = true;
    by_external_id_.emplace(t.external_id, tracks_.size());
    if (config_.confirm_identified) {
      t.status = TrackStatus::kConfirmed;
      ++counters_.tracks_confirmed;
    }
  }
  tracks_.push_back(std::move(e));
  ++counters_.tracks_initiated;
  ++counters_.plots_initiated;
}

void Tracker::Manage(StampNs now_ns) {
  const int n = config_.confirm_window;
  const std::uint32_t window_mask =
      n >= 32 ? ~std::uint32_t{0} : (std::uint32_t{1} << static_cast<unsigned>(n)) - 1U;
  const StampNs coast_ns = SecondsToNs(config_.coast_time_s);
  const StampNs identified_coast_ns = SecondsToNs(config_.identified_coast_after_s);
  for (Entry& e : tracks_) {
    if (e.track.status == TrackStatus::kDeleted) continue;
    e.history = ((e.history << 1U) | (e.hit ? 1U : 0U)) & window_mask;
    ++e.scans;
    e.misses_in_a_row = e.hit ? 0 : e.misses_in_a_row + 1;
    const int hits = std::popcount(e.history);
    e.track.quality = static_cast<double>(hits) / static_cast<double>(n);
    const StampNs silent_ns = now_ns - e.last_update_ns;
    if (silent_ns > coast_ns) {
      Delete(e);
      continue;
    }
    switch (e.track.status) {
      case TrackStatus::kTentative:
        if (hits >= config_.confirm_hits) {
          e.track.status = TrackStatus::kConfirmed;
          ++counters_.tracks_confirmed;
        } else if (hits + std::max(0, n - e.scans) < config_.confirm_hits) {
          Delete(e);
        }
        break;
      case TrackStatus::kConfirmed:
      case TrackStatus::kCoasting: {
        const bool coasting = e.identified ? silent_ns > identified_coast_ns
                                           : e.misses_in_a_row >= config_.coast_after_misses;
        e.track.status = coasting ? TrackStatus::kCoasting : TrackStatus::kConfirmed;
        break;
      }
      case TrackStatus::kDeleted:
        break;
    }
  }
}

void Tracker::Delete(Entry& entry) {
  entry.track.status = TrackStatus::kDeleted;
  if (!entry.track.external_id.empty()) {
    const auto it = by_external_id_.find(entry.track.external_id);
    if (it != by_external_id_.end() && &tracks_[it->second] == &entry) by_external_id_.erase(it);
  }
  ++counters_.tracks_deleted;
}

void Tracker::EraseDeleted() {
  const auto removed = std::erase_if(
      tracks_, [](const Entry& e) { return e.track.status == TrackStatus::kDeleted; });
  if (removed == 0) return;
  by_external_id_.clear();
  for (std::size_t i = 0; i < tracks_.size(); ++i) {
    if (!tracks_[i].track.external_id.empty())
      by_external_id_.emplace(tracks_[i].track.external_id, i);
  }
}

Track Tracker::ViewOf(const Entry& e) {
  Track t = e.track;
  t.position = e.filter.position();
  t.velocity = e.filter.velocity();
  t.position_covariance = e.filter.position_covariance();
  t.state_covariance = e.filter.P;
  if (e.vertical.initialised()) {
    t.altitude_m = e.vertical.AltitudeAt(std::max(t.stamp_ns, e.vertical.stamp_ns()));
    t.vertical_speed_mps = e.vertical.vertical_speed_mps();
  }
  return t;
}

void Tracker::RebuildView() {
  view_.resize(tracks_.size());
  for (std::size_t i = 0; i < tracks_.size(); ++i) view_[i] = ViewOf(tracks_[i]);
}

void Tracker::FollowVehicle(Entry& entry, const VehicleReport& report) {
  const CvState measured = ReportStateAt(report, entry.track.stamp_ns, config_.cooperative);
  UpdateFullState(entry.filter, measured.x, measured.P);
  entry.last_update_ns = std::max(entry.last_update_ns, report.stamp_ns);
  entry.identified = true;
  if (entry.track.status == TrackStatus::kCoasting) entry.track.status = TrackStatus::kConfirmed;
}

int Tracker::FuseCooperative(std::span<const VehicleReport> vehicles) {
  // A vehicle whose track already carries its id updates that track with no
  // gate: the identity was established once, and a hard manoeuvre would
  // fail the 4-dof test against the track's own prediction.
  std::vector<VehicleReport> unowned;
  for (const VehicleReport& report : vehicles) {
    const auto it = by_external_id_.find(report.vehicle_id);
    Entry* owner = it == by_external_id_.end() ? nullptr : &tracks_[it->second];
    if (owner != nullptr && owner->track.source == TrackSource::kFused &&
        owner->track.status != TrackStatus::kDeleted) {
      FollowVehicle(*owner, report);
    } else {
      unowned.push_back(report);
    }
  }
  int newly = 0;
  for (const VehicleMatch& m : MatchVehiclesToTracks(view_, unowned, config_.cooperative)) {
    const VehicleReport& report = unowned[static_cast<std::size_t>(m.vehicle)];
    const auto index = static_cast<std::size_t>(m.track);
    FollowVehicle(tracks_[index], report);
    MarkFused(tracks_[index].track, report.vehicle_id);
    by_external_id_.insert_or_assign(report.vehicle_id, index);
    ++newly;
  }
  counters_.vehicles_fused += newly;
  RebuildView();
  return newly;
}

}  // namespace wellclear::tracking
