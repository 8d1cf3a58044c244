#include "conflict_monitor_app.hpp"

#include <spdlog/spdlog.h>

#include <chrono>
#include <cmath>
#include <deque>
#include <map>
#include <utility>

#include "dashboard_state.hpp"
#include "http_server.hpp"
#include "metrics.hpp"
#include "snapshot.hpp"

#include "wellclear/bus/participant.hpp"
#include "wellclear/bus/reader.hpp"
#include "wellclear/bus/status.hpp"
#include "wellclear/bus/waitset.hpp"
#include "wellclear/bus/writer.hpp"
#include "wellclear/core/format.hpp"
#include "wellclear/monitor/monitor.hpp"

namespace wellclear::conflict_monitor {
namespace {

template <typename T>
TopicSamples Samples(const bus::Reader<T>& reader) {
  return {std::string(bus::TopicTraits<T>::kShortName), reader.received(),
          reader.rejections().total()};
}

std::string PairName(const ConflictAlert& a) { return a.first_id + "/" + a.second_id; }

// The grep-able log line of a lifecycle event.
void LogEvent(spdlog::logger& log, const monitor::AlertEvent& event) {
  const monitor::Encounter& e = event.encounter;
  switch (event.kind) {
    case monitor::AlertEventKind::kBegin:
      log.info("alert begin {} {} distance {:.1f} m, filtered {:.1f} m, cpa {:.1f} m in {:.1f} s",
               PairName(e.alert), LevelName(e.alert.level), e.alert.distance_m,
               e.alert.filtered_distance_m, e.alert.distance_at_cpa_m, e.alert.time_to_cpa_s);
      break;
    case monitor::AlertEventKind::kUpdate:
      log.debug("alert update {} {} distance {:.1f} m", PairName(e.alert), LevelName(e.alert.level),
                e.alert.distance_m);
      break;
    case monitor::AlertEventKind::kEnd:
      log.info("alert end {} worst {} after {:.1f} s, min distance {:.1f} m", PairName(e.alert),
               LevelName(e.worst_level), NsToSeconds(e.end_ns - e.begin_ns), e.min_distance_m);
      break;
  }
}

struct PeerEntry {
  Peer peer;
  std::int64_t heard_mono_ns = 0;
};

}  // namespace

ConflictMonitorApp::ConflictMonitorApp(MonitorOptions options,
                                       std::shared_ptr<spdlog::logger> logger)
    : options_(std::move(options)), log_(std::move(logger)) {}

int ConflictMonitorApp::Run() {
  bus::Participant participant(static_cast<dds_domainid_t>(options_.domain_id));
  const bus::ReaderOptions reader_options{log_};
  bus::Reader<VehicleState> vehicles(participant, bus::TopicTraits<VehicleState>::ReaderQos(),
                                     reader_options);
  bus::Reader<Mission> missions(participant, bus::TopicTraits<Mission>::ReaderQos(),
                                reader_options);
  bus::Reader<Track> tracks(participant, bus::TopicTraits<Track>::ReaderQos(), reader_options);
  bus::Reader<TruthState> truths(participant, bus::TopicTraits<TruthState>::ReaderQos(),
                                 reader_options);
  bus::Reader<ServiceStatus> statuses(participant, bus::TopicTraits<ServiceStatus>::ReaderQos(),
                                      reader_options);
  bus::Writer<ConflictAlert> alert_writer(participant);
  bus::StatusPublisher status(participant, options_.service_id, kMonitorKind);
  status.Watch(vehicles);
  status.Watch(missions);
  status.Watch(tracks);
  status.Watch(truths);
  status.Watch(statuses);
  status.Watch(alert_writer);
  bus::WaitSet waitset(participant);
  bus::ShutdownSignals signals(waitset);

  DashboardState dashboard(options_.event_history);
  HttpServer http(dashboard, options_.stream_rate_hz, log_);
  const Result<int> port = http.Bind(options_.http_host, static_cast<int>(options_.http_port));
  if (!port) {
    log_->error("{}", port.error().message);
    return 1;
  }
  http.Start();

  const monitor::MonitorConfig& c = options_.monitor;
  log_->info(
      "monitor {}: {} Hz, vehicle radius {} m, look-ahead {} s, hysteresis {} m for {} s, "
      "staleness {} s, stream {} Hz",
      options_.service_id, options_.cycle_rate_hz, c.vehicle_radius_m, c.look_ahead_s,
      c.hysteresis_margin_m, c.hysteresis_hold_s, c.staleness_s, options_.stream_rate_hz);
  log_->info("dashboard: http://{}:{}/", options_.http_host, port.value());

  monitor::Monitor monitor(options_.monitor);
  std::map<std::string, Mission> latest_missions;
  std::map<std::string, PeerEntry> peers;
  std::deque<monitor::Encounter> recent;                                       // newest first
  std::map<std::pair<std::string, std::string>, std::int64_t> published_mono;  // active alerts
  // Ended alerts and when to dispose them: one refresh period after their
  // CLEAR. Disposed at once, the dispose replaced the CLEAR in the writer's
  // history (keep last 1 per pair) before a lossy network had repaired it,
  // and readers never saw the END (tests/faults, 20 % loss).
  std::map<std::pair<std::string, std::string>, std::pair<ConflictAlert, std::int64_t>> ended;
  // Levels each active encounter has been at, one bit per level.
  std::map<std::pair<std::string, std::string>, unsigned> levels_seen;
  MonitorMetrics metrics;

  auto write_alert = [&](const ConflictAlert& alert) {
    if (auto w = alert_writer.Write(alert); !w) log_->warn("{}", w.error().message);
    ++metrics.alerts_published;
  };
  auto dispose_alert = [&](const ConflictAlert& alert) {
    if (auto d = alert_writer.Dispose(alert); !d) log_->warn("{}", d.error().message);
  };

  const auto period = static_cast<std::int64_t>(std::llround(1e9 / options_.cycle_rate_hz));
  const auto refresh_ns = SecondsToNs(options_.alert_refresh_s);
  const auto peer_timeout_ns = SecondsToNs(options_.peer_timeout_s);
  const std::int64_t status_period = 250'000'000;  // 4 Hz
  std::int64_t next_cycle = MonotonicNowNs();
  std::int64_t next_status = next_cycle;

  while (!bus::ShutdownSignals::requested()) {
    const std::int64_t wait_ns = next_cycle - MonotonicNowNs();
    if (wait_ns > 0) {
      const Result<int> woke = waitset.Wait(std::chrono::nanoseconds(wait_ns));
      if (!woke) log_->warn("{}", woke.error().message);
      if (waitset.triggered()) break;
    }
    const StampNs now = WallClockNowNs();
    const std::int64_t started = MonotonicNowNs();
    bus::TakeAllOrWarn(vehicles, *log_, [&](VehicleState&& v) { monitor.OnVehicleState(v); });
    bus::TakeAllOrWarn(tracks, *log_, [&](Track&& t) { monitor.OnTrack(t); });
    bus::TakeAllOrWarn(truths, *log_, [&](TruthState&& t) { monitor.OnTruth(t); });
    bus::TakeAllOrWarn(missions, *log_,
                       [&](Mission&& m) { latest_missions[m.vehicle_id] = std::move(m); });
    bus::TakeAllOrWarn(statuses, *log_, [&](ServiceStatus&& s) {
      if (s.service_id == options_.service_id) return;
      PeerEntry& p = peers[s.service_id];
      p.peer.service_id = s.service_id;
      p.peer.kind = s.kind;
      p.peer.state = s.state;
      p.heard_mono_ns = started;
    });

    const monitor::CycleReport report = monitor.Evaluate(now);
    std::vector<StoredEvent> stored;
    for (const monitor::AlertEvent& event : report.events) {
      const monitor::Encounter& e = event.encounter;
      const auto key = std::make_pair(e.alert.first_id, e.alert.second_id);
      LogEvent(*log_, event);
      write_alert(e.alert);
      stored.push_back({e.alert.stamp_ns, EventJson(event).dump()});
      const auto level = static_cast<std::size_t>(e.alert.level);
      unsigned& seen = levels_seen[key];
      if ((seen & (1U << level)) == 0 && e.alert.level != AlertLevel::kClear) {
        seen |= 1U << level;
        ++metrics.reached_by_level[level];
      }
      if (event.kind == monitor::AlertEventKind::kEnd) {
        ended[key] = {e.alert, started + refresh_ns};
        published_mono.erase(key);
        levels_seen.erase(key);
        recent.push_front(e);
        if (recent.size() > options_.recent_encounters) recent.pop_back();
      } else {
        published_mono[key] = started;
        ended.erase(key);  // the pair is back: new data, no dispose
      }
    }
    for (auto it = ended.begin(); it != ended.end();) {
      if (started < it->second.second) {
        ++it;
        continue;
      }
      dispose_alert(it->second.first);
      it = ended.erase(it);
    }
    const std::vector<monitor::Encounter> active = monitor.ActiveEncounters();
    metrics.active_by_level.fill(0);
    for (const monitor::Encounter& e : active) {
      ++metrics.active_by_level[static_cast<std::size_t>(e.alert.level)];
      std::int64_t& last = published_mono[{e.alert.first_id, e.alert.second_id}];
      if (started - last >= refresh_ns) {
        write_alert(e.alert);
        last = started;
      }
    }

    SnapshotInputs in;
    in.stamp_ns = now;
    in.monitor = &monitor;
    in.missions = &latest_missions;
    const std::vector<monitor::Encounter> recent_list(recent.begin(), recent.end());
    in.recent = &recent_list;
    in.min_distance_m = report.min_distance_m;
    in.min_clearance_m = report.min_clearance_m;
    metrics.peers_alive = 0;
    for (auto& [id, p] : peers) {
      p.peer.alive =
          p.peer.state != ServiceState::kStopping && started - p.heard_mono_ns <= peer_timeout_ns;
      metrics.peers_alive += p.peer.alive ? 1 : 0;
      in.peers.push_back(p.peer);
    }
    std::string snapshot = SnapshotJson(in).dump();

    ++metrics.cycles;
    metrics.pairs_checked += report.pairs_checked;
    metrics.samples = {Samples(vehicles), Samples(missions), Samples(tracks), Samples(truths),
                       Samples(statuses)};
    metrics.vehicles_alive = 0;
    for (const auto& [id, v] : monitor.vehicles()) metrics.vehicles_alive += v.alive ? 1 : 0;
    metrics.tracks = static_cast<std::int64_t>(monitor.Tracks().size());
    metrics.truth_objects = static_cast<std::int64_t>(monitor.truths().size());
    metrics.true_min_clearance_m = monitor.truth_summary().min_clearance_m;
    metrics.true_losses_of_separation = monitor.truth_summary().losses_of_separation;
    const std::int64_t mono = MonotonicNowNs();
    metrics.cycle_seconds.Observe(NsToSeconds(mono - started));
    dashboard.Publish(now, std::move(snapshot), std::move(stored), metrics);

    if (mono >= next_status) {
      status.SetState(ServiceState::kRunning);
      status.SetCounter("cycles", static_cast<std::int64_t>(metrics.cycles));
      status.SetCounter("alerts_active", static_cast<std::int64_t>(active.size()));
      status.SetCounter("pairs_checked", static_cast<std::int64_t>(metrics.pairs_checked));
      status.SetCounter("vehicles_alive", metrics.vehicles_alive);
      status.SetCounter("tracks", metrics.tracks);
      status.SetCounter("http_port", port.value());
      if (auto w = status.Publish(now); !w) log_->warn("{}", w.error().message);
      next_status = mono + status_period;
    }
    next_cycle += period;
    if (next_cycle < mono - period) next_cycle = mono;  // overran: do not burst
  }

  const std::vector<monitor::Encounter> active = monitor.ActiveEncounters();
  log_->info("shutting down: end and dispose {} alert(s)", active.size());
  for (monitor::Encounter e : active) {
    e.alert.level = AlertLevel::kClear;
    e.alert.stamp_ns = WallClockNowNs();
    write_alert(e.alert);
    dispose_alert(e.alert);
  }
  for (const auto& [key, pending] : ended) dispose_alert(pending.first);
  http.Stop();
  status.SetState(ServiceState::kStopping);
  (void)status.Publish();
  return 0;
}

}  // namespace wellclear::conflict_monitor
