#include "replay_session.hpp"

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <limits>
#include <utility>

namespace wellclear::conflict_monitor {
namespace {

using Json = nlohmann::ordered_json;

Result<double> ParseDouble(const std::string& name, const std::string& value) {
  double v = 0.0;
  const char* end = value.data() + value.size();
  const auto [ptr, ec] = std::from_chars(value.data(), end, v);
  if (value.empty() || ec != std::errc() || ptr != end) {
    return Error{name + ": expected a number, got \"" + value + "\""};
  }
  return v;
}

}  // namespace

Json ReplayStateJson(const ReplayState& s) {
  Json j;
  j["path"] = s.path;
  j["start_ns"] = s.start_ns;
  j["end_ns"] = s.end_ns;
  j["position_ns"] = s.position_ns;
  j["speed"] = s.speed;
  j["playing"] = s.playing;
  j["alerts"] = s.recomputed ? "recomputed" : "recorded";
  j["entries"] = s.entries;
  j["last_seek_s"] = s.last_seek_s;
  return j;
}

Result<ReplayControl> ParseReplayControl(const web::QueryParams& params) {
  ReplayControl c;
  const Result<void> r = web::ForEachParam(
      params, {"play", "speed", "seek", "alerts"},
      [&](const std::string& name, const std::string& value) -> Result<void> {
        if (name == "play") {
          if (value != "0" && value != "1") {
            return Error{"play: expected 0 or 1, got \"" + value + "\""};
          }
          c.play = value == "1";
        } else if (name == "speed") {
          const Result<double> v = ParseDouble(name, value);
          if (!v) return v.error();
          if (!(v.value() >= kReplayMinSpeed && v.value() <= kReplayMaxSpeed)) {
            return Error{"speed: must be 0.25 to 20, got " + value};
          }
          c.speed = v.value();
        } else if (name == "seek") {
          const Result<StampNs> v = web::ParseNanoseconds(name, value);
          if (!v) return v.error();
          c.seek_ns = v.value();
        } else {  // alerts
          if (value != "recorded" && value != "recomputed") {
            return Error{"alerts: expected recorded or recomputed, got \"" + value + "\""};
          }
          c.recomputed = value == "recomputed";
        }
        return {};
      });
  if (!r) return r.error();
  return c;
}

ReplaySession::ReplaySession(const MonitorOptions& options, record::LogReader reader,
                             spdlog::logger& log)
    : options_(options),
      log_(log),
      reader_(std::move(reader)),
      cycle_ns_(SecondsToNs(1.0 / options.cycle_rate_hz)) {}

Result<std::unique_ptr<ReplaySession>> ReplaySession::Open(const MonitorOptions& options,
                                                           const std::string& path,
                                                           spdlog::logger& log) {
  Result<record::LogReader> reader = record::LogReader::Open(path);
  if (!reader) return reader.error();
  std::unique_ptr<ReplaySession> s(new ReplaySession(options, std::move(reader).value(), log));
  // One pass: the span, the count and every Mission (transient-local on the
  // bus, published once: a seek past them still needs them).
  ReplayState& st = s->state_;
  st.path = path;
  st.start_ns = std::numeric_limits<StampNs>::max();
  const auto t0 = std::chrono::steady_clock::now();
  for (;;) {
    Result<std::optional<record::RecordedEntry>> e = s->reader_.Next();
    if (!e) return e.error();
    if (!e.value()) break;
    const record::RecordedEntry& entry = *e.value();
    ++st.entries;
    st.start_ns = std::min(st.start_ns, entry.receive_time_ns);
    st.end_ns = std::max(st.end_ns, entry.receive_time_ns);
    if (const auto* m = std::get_if<Mission>(&entry.sample)) {
      s->mission_index_.emplace_back(entry.receive_time_ns, *m);
    }
    if (st.entries % 1'000'000 == 0) log.info("replay: indexing {}: {} entries", path, st.entries);
  }
  if (st.entries == 0) return Error{path + ": no entries to replay"};
  log.info("replay: {}: {} entries, {:.1f} s of traffic, {} mission(s) ({}; indexed in {:.2f} s)",
           path, st.entries, NsToSeconds(st.end_ns - st.start_ns), s->mission_index_.size(),
           s->reader_.Summary(),
           std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  const std::lock_guard lock(s->mutex_);
  if (Result<void> r = s->SeekLocked(st.start_ns); !r) return r.error();
  return s;
}

ReplayState ReplaySession::state() const {
  const std::lock_guard lock(mutex_);
  return state_;
}

Result<ReplayState> ReplaySession::Apply(const ReplayControl& c) {
  const std::lock_guard lock(mutex_);
  if (c.speed) state_.speed = *c.speed;
  if (c.recomputed) state_.recomputed = *c.recomputed;
  if (c.seek_ns) {
    if (Result<void> r = SeekLocked(std::clamp(*c.seek_ns, state_.start_ns, state_.end_ns)); !r) {
      return r.error();
    }
  }
  if (c.play) {
    state_.playing = *c.play;
    // Play at the end: from the start again.
    if (state_.playing && state_.position_ns >= state_.end_ns) {
      if (Result<void> r = SeekLocked(state_.start_ns); !r) return r.error();
    }
  }
  return state_;
}

Result<void> ReplaySession::SeekLocked(StampNs t) {
  const auto t0 = std::chrono::steady_clock::now();
  const monitor::MonitorConfig& c = options_.monitor;
  const StampNs warm_up = SecondsToNs(c.staleness_s + c.hysteresis_hold_s + 1.0);
  const StampNs from = std::max(state_.start_ns, t - warm_up);
  if (Result<void> r = reader_.Seek(from); !r) return r;
  pending_.reset();
  at_end_ = false;
  monitor_.emplace(c);
  report_ = {};
  recorded_.clear();
  recorded_recent_.clear();
  recomputed_recent_.clear();
  peers_.clear();
  missions_.clear();
  for (const auto& [at, mission] : mission_index_) {
    if (at <= t) missions_[mission.vehicle_id] = mission;
  }
  evaluated_ns_ = from;
  state_.position_ns = from;
  if (Result<void> r = AdvanceTo(t); !r) return r;
  state_.position_ns = t;
  state_.last_seek_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return {};
}

void ReplaySession::OnRecordedAlert(const ConflictAlert& alert) {
  const PairKey key = PairOf(alert.first_id, alert.second_id);
  if (alert.level == AlertLevel::kClear) {
    const auto it = recorded_.find(key);
    if (it == recorded_.end()) return;
    monitor::Encounter ended = it->second;
    ended.alert = alert;
    ended.end_ns = alert.stamp_ns;
    recorded_recent_.push_front(ended);
    if (recorded_recent_.size() > options_.recent_encounters) recorded_recent_.pop_back();
    recorded_.erase(it);
    return;
  }
  auto [it, inserted] = recorded_.try_emplace(key);
  monitor::Encounter& e = it->second;
  if (inserted) {
    e.begin_ns = alert.since_ns;
    e.min_distance_m = alert.distance_m;
    e.min_distance_ns = alert.stamp_ns;
  }
  e.alert = alert;
  e.worst_level = std::max(e.worst_level, alert.level);
  if (alert.distance_m < e.min_distance_m) {
    e.min_distance_m = alert.distance_m;
    e.min_distance_ns = alert.stamp_ns;
  }
}

void ReplaySession::ApplyEntry(record::RecordedEntry& entry) {
  monitor::Monitor& m = *monitor_;
  std::visit(
      [&](auto& sample) {
        using T = std::decay_t<decltype(sample)>;
        if constexpr (std::is_same_v<T, VehicleState>) {
          m.OnVehicleState(sample);
        } else if constexpr (std::is_same_v<T, Track>) {
          m.OnTrack(sample);
        } else if constexpr (std::is_same_v<T, TruthState>) {
          m.OnTruth(sample);
        } else if constexpr (std::is_same_v<T, Mission>) {
          missions_[sample.vehicle_id] = sample;
        } else if constexpr (std::is_same_v<T, ConflictAlert>) {
          OnRecordedAlert(sample);
        } else if constexpr (std::is_same_v<T, ServiceStatus>) {
          Peer p;
          p.service_id = sample.service_id;
          p.kind = sample.kind;
          p.state = sample.state;
          peers_[sample.service_id] = {p, entry.receive_time_ns};
        }
      },
      entry.sample);
}

Result<void> ReplaySession::AdvanceTo(StampNs t) {
  for (;;) {
    if (!pending_ && !at_end_) {
      Result<std::optional<record::RecordedEntry>> e = reader_.Next();
      if (!e) return e.error();
      if (e.value()) {
        pending_ = std::move(e).value();
      } else {
        at_end_ = true;
      }
    }
    const StampNs due = pending_ ? pending_->receive_time_ns : std::numeric_limits<StampNs>::max();
    // Evaluate every cycle of recording time before the next entry.
    while (evaluated_ns_ + cycle_ns_ <= std::min(due, t)) {
      evaluated_ns_ += cycle_ns_;
      report_ = monitor_->Evaluate(evaluated_ns_);
      for (const monitor::AlertEvent& event : report_.events) {
        if (event.kind != monitor::AlertEventKind::kEnd) continue;
        recomputed_recent_.push_front(event.encounter);
        if (recomputed_recent_.size() > options_.recent_encounters) recomputed_recent_.pop_back();
      }
    }
    if (!pending_ || due > t) return {};
    ApplyEntry(*pending_);
    pending_.reset();
  }
}

Result<void> ReplaySession::Tick(std::int64_t elapsed_ns, DashboardState& dashboard) {
  std::string snapshot;
  StampNs stamp_ns = 0;
  {
    const std::lock_guard lock(mutex_);
    if (state_.playing) {
      const auto step =
          static_cast<StampNs>(std::llround(static_cast<double>(elapsed_ns) * state_.speed));
      const StampNs next = std::min(state_.end_ns, state_.position_ns + step);
      if (Result<void> r = AdvanceTo(next); !r) {
        state_.playing = false;
        return r;
      }
      state_.position_ns = next;
      if (next >= state_.end_ns) state_.playing = false;
    }
    snapshot = SnapshotText();
    stamp_ns = state_.position_ns;
  }
  dashboard.Publish(stamp_ns, std::move(snapshot), {}, MonitorMetrics{});
  return {};
}

std::string ReplaySession::SnapshotText() {
  SnapshotInputs in;
  in.stamp_ns = state_.position_ns;
  in.monitor = &*monitor_;
  in.missions = &missions_;
  const auto& recent = state_.recomputed ? recomputed_recent_ : recorded_recent_;
  const std::vector<monitor::Encounter> recent_list(recent.begin(), recent.end());
  in.recent = &recent_list;
  in.min_distance_m = report_.min_distance_m;
  in.min_clearance_m = report_.min_clearance_m;
  const StampNs peer_timeout_ns = SecondsToNs(options_.peer_timeout_s);
  for (const auto& [id, entry] : peers_) {
    Peer p = entry.first;
    p.alive =
        p.state != ServiceState::kStopping && state_.position_ns - entry.second <= peer_timeout_ns;
    in.peers.push_back(p);
  }
  Json j = SnapshotJson(in);
  if (!state_.recomputed) {
    Json alerts = Json::array();
    for (const auto& [key, e] : recorded_) alerts.push_back(EncounterJson(e));
    j["alerts"] = std::move(alerts);
  }
  j["replay"] = ReplayStateJson(state_);
  return j.dump();
}

}  // namespace wellclear::conflict_monitor
