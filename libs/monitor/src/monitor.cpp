#include "wellclear/monitor/monitor.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <tuple>
#include <unordered_map>
#include <utility>

#include "wellclear/core/checks.hpp"

namespace wellclear::monitor {
namespace {

constexpr std::array<AlertLevel, 4> kAlertingLevels = {
    AlertLevel::kAdvisory, AlertLevel::kWarning, AlertLevel::kConflict, AlertLevel::kCollision};

std::size_t Index(AlertLevel level) { return static_cast<std::size_t>(level); }

Vec2 Propagate(const Vec2& position, const Vec2& velocity, StampNs stamp_ns, StampNs now) {
  return position + velocity * NsToSeconds(now - stamp_ns);
}

double PropagateAltitude(double altitude_m, double vertical_speed_mps, StampNs stamp_ns,
                         StampNs now) {
  return altitude_m + vertical_speed_mps * NsToSeconds(now - stamp_ns);
}

// A VehicleState that says nothing of its altitude: the four fields issue 22
// appended all read 0 (a writer older than them, whose sample lacks them, or
// an agent configured without altitude_m or half heights). Its altitude is
// unknown — at every altitude (the issue's contract, the safe side) — rather
// than the origin's height: a manned profile's vertical terms, which replace
// the (unbounded) half heights, must not clear it against traffic above 0 m.
bool SaysNoAltitude(const VehicleState& s) {
  return s.altitude_m == 0.0 && s.vertical_speed_mps == 0.0 && s.safety_half_height_m == 0.0 &&
         s.avoidance_half_height_m == 0.0;
}

}  // namespace

std::vector<ConfigIssue> CheckMonitorConfig(const MonitorConfig& c) {
  std::vector<ConfigIssue> issues;
  auto need = [&](std::optional<ConfigIssue> issue) {
    if (issue) issues.push_back(std::move(*issue));
  };
  need(CheckNonNegative("vehicle_radius_m", c.vehicle_radius_m, "must be ≥ 0"));
  need(CheckPositive("look_ahead_s", c.look_ahead_s));
  need(CheckNonNegative("hysteresis_margin_m", c.hysteresis_margin_m, "must be ≥ 0"));
  need(CheckNonNegative("hysteresis_hold_s", c.hysteresis_hold_s, "must be ≥ 0"));
  need(CheckNonNegative("hysteresis_time_s", c.hysteresis_time_s, "must be ≥ 0"));
  need(CheckPositive("staleness_s", c.staleness_s));
  return issues;
}

Monitor::Monitor(MonitorConfig config) : config_(config) {
  const std::vector<ConfigIssue> issues = CheckMonitorConfig(config_);
  if (!issues.empty()) throw std::invalid_argument(issues.front().message);
}

void Monitor::OnVehicleState(const VehicleState& state) {
  auto [it, inserted] = vehicles_.try_emplace(state.vehicle_id);
  if (!inserted && state.stamp_ns < it->second.state.stamp_ns) return;
  it->second.state = state;
  it->second.alive = true;
}

void Monitor::OnTrack(const Track& track) {
  if (track.status == TrackStatus::kDeleted) {
    tracks_.erase(track.track_id);
    return;
  }
  auto [it, inserted] = tracks_.try_emplace(track.track_id, track);
  if (!inserted && track.stamp_ns >= it->second.stamp_ns) it->second = track;
}

void Monitor::OnTruth(const TruthState& truth) {
  auto [it, inserted] = truths_.try_emplace(truth.object_id, truth);
  if (!inserted && truth.stamp_ns >= it->second.stamp_ns) it->second = truth;
}

bool Monitor::IsCooperative(const Track& track) const {
  if (track.external_id.empty()) return false;
  const auto it = vehicles_.find(track.external_id);
  return it != vehicles_.end() && it->second.alive;
}

std::vector<Track> Monitor::Tracks() const {
  std::vector<Track> out;
  for (const auto& [id, t] : tracks_) {
    if (!IsCooperative(t)) out.push_back(t);
  }
  return out;
}

std::optional<Vec2> Monitor::PositionAt(const std::string& id, StampNs now) const {
  if (const auto v = vehicles_.find(id); v != vehicles_.end() && v->second.alive) {
    const VehicleState& s = v->second.state;
    return Propagate(s.position, s.velocity, s.stamp_ns, now);
  }
  if (const auto t = tracks_.find(id); t != tracks_.end()) {
    return Propagate(t->second.position, t->second.velocity, t->second.stamp_ns, now);
  }
  return std::nullopt;
}

void Monitor::ExpireStale(StampNs now) {
  const auto stale = [&](StampNs stamp) { return NsToSeconds(now - stamp) > config_.staleness_s; };
  for (auto& [id, v] : vehicles_) {
    if (stale(v.state.stamp_ns)) v.alive = false;
  }
  std::erase_if(tracks_, [&](const auto& kv) { return stale(kv.second.stamp_ns); });
  std::erase_if(truths_, [&](const auto& kv) { return stale(kv.second.stamp_ns); });
}

std::vector<Object> Monitor::PropagatedObjects(StampNs now,
                                               std::vector<const std::string*>& ids) const {
  std::vector<Object> objects;
  objects.reserve(vehicles_.size() + tracks_.size());
  ids.clear();
  ids.reserve(vehicles_.size() + tracks_.size());
  for (const auto& [id, v] : vehicles_) {
    if (!v.alive) continue;
    const VehicleState& s = v.state;
    Object o;
    o.vehicle = true;
    o.position = Propagate(s.position, s.velocity, s.stamp_ns, now);
    o.velocity = s.velocity;
    o.gain_l = s.gain_l;
    o.avoidance_radius_m = s.avoidance_radius_m;
    o.radius_m = s.safety_radius_m;
    o.body_radius_m = config_.vehicle_radius_m;
    o.vertical = {PropagateAltitude(s.altitude_m, s.vertical_speed_mps, s.stamp_ns, now),
                  HalfHeightFromBus(s.safety_half_height_m)};
    o.avoidance_half_height_m = HalfHeightFromBus(s.avoidance_half_height_m);
    o.vertical_speed_mps = s.vertical_speed_mps;
    o.altitude_known = !SaysNoAltitude(s);
    objects.push_back(o);
    ids.push_back(&id);
  }
  for (const auto& [id, t] : tracks_) {
    if (IsCooperative(t)) continue;
    Object o;
    o.position = Propagate(t.position, t.velocity, t.stamp_ns, now);
    o.velocity = t.velocity;
    o.radius_m = t.radius_m;
    o.body_radius_m = t.radius_m;
    if (t.has_altitude) {
      // A track's altitude is a point: h_k = 0.
      o.vertical = {PropagateAltitude(t.altitude_m, t.vertical_speed_mps, t.stamp_ns, now), 0.0};
      o.vertical_speed_mps = t.vertical_speed_mps;
      o.altitude_known = true;
    }
    o.manned = IsManned(t.category);
    objects.push_back(o);
    ids.push_back(&id);
  }
  return objects;
}

bool Monitor::Advance(const PairKey& key, PairState& state, const PairAssessment& a, StampNs now,
                      std::vector<AlertEvent>& events) const {
  const double hold_s = config_.hysteresis_hold_s;
  for (AlertLevel level : kAlertingLevels) {
    std::optional<StampNs>& out = state.out_since[Index(level)];
    if (LevelHolds(a, level, config_.hysteresis_margin_m, config_.look_ahead_s,
                   config_.hysteresis_time_s)) {
      out.reset();
    } else if (!out) {
      out = now;
    }
  }
  // The highest level at or below the current one that is still held (its
  // condition with margin holds, or has failed for less than the hold).
  AlertLevel held = AlertLevel::kClear;
  for (auto i = static_cast<int>(Index(state.level)); i > 0; --i) {
    const std::optional<StampNs>& out = state.out_since[static_cast<std::size_t>(i)];
    if (!out || NsToSeconds(now - *out) < hold_s) {
      held = static_cast<AlertLevel>(i);
      break;
    }
  }
  const AlertLevel next = std::max(a.level, held);

  Encounter& e = state.encounter;
  const AlertLevel before = state.level;
  if (before == AlertLevel::kClear) {
    e.alert.first_id = key.first;
    e.alert.second_id = key.second;
    e.begin_ns = now;
    e.min_distance_m = a.distance_m;
    e.min_distance_ns = now;
  }
  e.alert.level = next;
  e.alert.distance_m = a.distance_m;
  e.alert.filtered_distance_m = a.filtered_distance_m;
  e.alert.time_to_cpa_s = a.cpa.time_s;
  e.alert.distance_at_cpa_m = a.cpa.distance_m;
  e.alert.vertical_distance_m = a.relative.vertical_m ? std::abs(*a.relative.vertical_m) : -1.0;
  e.alert.time_to_loss_of_well_clear_s = a.time_to_loss_s.value_or(-1.0);
  e.alert.profile = a.profile;
  e.alert.stamp_ns = now;
  if (next != before) e.alert.since_ns = now;
  e.worst_level = std::max(e.worst_level, next);
  if (a.distance_m < e.min_distance_m) {
    e.min_distance_m = a.distance_m;
    e.min_distance_ns = now;
  }
  state.level = next;

  if (next == before) return true;
  if (before == AlertLevel::kClear) {
    events.push_back({AlertEventKind::kBegin, e});
  } else if (next == AlertLevel::kClear) {
    e.end_ns = now;
    events.push_back({AlertEventKind::kEnd, e});
    return false;
  } else {
    events.push_back({AlertEventKind::kUpdate, e});
  }
  return true;
}

CycleReport Monitor::Evaluate(StampNs now) {
  ExpireStale(now);
  std::vector<const std::string*> ids;
  const std::vector<Object> objects = PropagatedObjects(now, ids);
  const PairSearchResult found =
      FindPairs(objects, config_.look_ahead_s, config_.search, config_.manned_profile);

  CycleReport report;
  report.stamp_ns = now;
  report.pairs_checked = found.pairs_checked;
  report.reach_m = found.reach_m;
  report.min_distance_m = found.min_distance_m;
  report.min_clearance_m = found.min_clearance_m;

  // The search's pairs in key order (first_id < second_id), merged with the
  // encounters (pairs_, in the same order) in one walk: no key is copied or
  // looked up per pair, which matters when thousands of pairs alert.
  struct Assessed {
    const std::string* first;
    const std::string* second;
    std::size_t index;  // into found.alerting
  };
  std::vector<Assessed> assessed;
  assessed.reserve(found.alerting.size());
  for (std::size_t k = 0; k < found.alerting.size(); ++k) {
    const std::string* x = ids[found.alerting[k].first];
    const std::string* y = ids[found.alerting[k].second];
    if (*y < *x) std::swap(x, y);
    assessed.push_back({x, y, k});
  }
  const auto compare = [](const std::string& a1, const std::string& a2, const std::string& b1,
                          const std::string& b2) {
    const int c = a1.compare(b1);
    return c != 0 ? c : a2.compare(b2);
  };
  std::sort(assessed.begin(), assessed.end(), [&](const Assessed& a, const Assessed& b) {
    return compare(*a.first, *a.second, *b.first, *b.second) < 0;
  });

  // A pair in an encounter that the search did not return (CLEAR now, maybe
  // out of reach) is assessed directly: its hysteresis needs the numbers.
  std::unordered_map<std::string_view, std::size_t> index;
  const auto assess_directly = [&](const PairKey& key) -> std::optional<PairAssessment> {
    if (index.empty()) {
      for (std::size_t i = 0; i < objects.size(); ++i) index.emplace(*ids[i], i);
    }
    const auto a = index.find(key.first);
    const auto b = index.find(key.second);
    if (a == index.end() || b == index.end()) return std::nullopt;  // gone
    const bool a_is_vehicle = objects[a->second].vehicle;
    const std::size_t v = a_is_vehicle ? a->second : b->second;
    const std::size_t o = a_is_vehicle ? b->second : a->second;
    return AssessPair(objects[v], objects[o], v, o, config_.look_ahead_s, config_.manned_profile);
  };

  auto it = pairs_.begin();
  std::size_t k = 0;
  while (it != pairs_.end() || k < assessed.size()) {
    const int order = it == pairs_.end()     ? 1
                      : k == assessed.size() ? -1
                                             : compare(it->first.first, it->first.second,
                                                       *assessed[k].first, *assessed[k].second);
    if (order < 0) {
      const std::optional<PairAssessment> a = assess_directly(it->first);
      if (!a) {
        // One of the objects is gone or stale: the encounter ends now.
        Encounter e = it->second.encounter;
        e.alert.level = AlertLevel::kClear;
        e.alert.since_ns = now;
        e.alert.stamp_ns = now;
        e.end_ns = now;
        report.events.push_back({AlertEventKind::kEnd, e});
        it = pairs_.erase(it);
      } else if (!Advance(it->first, it->second, *a, now, report.events)) {
        it = pairs_.erase(it);
      } else {
        ++it;
      }
      continue;
    }
    const PairAssessment& a = found.alerting[assessed[k].index];
    if (order > 0) {
      // A new pair (the search returns only pairs above CLEAR), before `it`.
      const auto added =
          pairs_.emplace_hint(it, PairKey{*assessed[k].first, *assessed[k].second}, PairState{});
      if (!Advance(added->first, added->second, a, now, report.events)) pairs_.erase(added);
    } else if (!Advance(it->first, it->second, a, now, report.events)) {
      it = pairs_.erase(it);
    } else {
      ++it;
    }
    ++k;
  }
  EvaluateTruth(objects, ids, now);
  return report;
}

void Monitor::EvaluateTruth(const std::vector<Object>& objects,
                            const std::vector<const std::string*>& ids, StampNs now) {
  truth_summary_.min_clearance_m.reset();
  for (auto& [id, v] : vehicles_) v.true_clearance_m.reset();
  if (truths_.empty()) {
    truth_losses_.clear();
    return;
  }
  std::set<PairKey> losses;
  for (std::size_t i = 0; i < objects.size(); ++i) {
    const Object& v = objects[i];
    if (!v.vehicle) continue;
    const std::string& vehicle_id = *ids[i];
    VehicleEntry& entry = vehicles_.at(vehicle_id);
    for (const auto& [id, t] : truths_) {
      if (id == vehicle_id) continue;
      const double distance =
          (Propagate(t.position, t.velocity, t.stamp_ns, now) - v.position).norm();
      const double clearance = distance - v.body_radius_m - t.radius_m;
      if (!entry.true_clearance_m || clearance < *entry.true_clearance_m)
        entry.true_clearance_m = clearance;
      if (distance < v.radius_m + t.radius_m) {
        PairKey key{vehicle_id, id};
        if (truth_losses_.count(key) == 0) ++truth_summary_.losses_of_separation;
        losses.insert(std::move(key));
      }
    }
    if (!entry.true_clearance_m) continue;
    if (!entry.min_true_clearance_m || *entry.true_clearance_m < *entry.min_true_clearance_m)
      entry.min_true_clearance_m = entry.true_clearance_m;
    if (!truth_summary_.min_clearance_m ||
        *entry.true_clearance_m < *truth_summary_.min_clearance_m)
      truth_summary_.min_clearance_m = entry.true_clearance_m;
  }
  truth_losses_ = std::move(losses);
  if (truth_summary_.min_clearance_m &&
      (!truth_summary_.min_clearance_run_m ||
       *truth_summary_.min_clearance_m < *truth_summary_.min_clearance_run_m)) {
    truth_summary_.min_clearance_run_m = truth_summary_.min_clearance_m;
  }
}

std::vector<Encounter> Monitor::ActiveEncounters() const {
  std::vector<Encounter> out;
  out.reserve(pairs_.size());
  for (const auto& [key, state] : pairs_) out.push_back(state.encounter);
  std::stable_sort(out.begin(), out.end(), [](const Encounter& a, const Encounter& b) {
    return std::make_tuple(b.alert.level, a.begin_ns) < std::make_tuple(a.alert.level, b.begin_ns);
  });
  return out;
}

}  // namespace wellclear::monitor
