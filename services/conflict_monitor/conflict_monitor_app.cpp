#include "conflict_monitor_app.hpp"

#include <pthread.h>
#include <spdlog/spdlog.h>

#include <cmath>
#include <csignal>
#include <deque>
#include <map>
#include <optional>
#include <utility>

#include "alert_history.hpp"
#include "dashboard_server.hpp"
#include "dashboard_state.hpp"
#include "metrics.hpp"
#include "replay_session.hpp"
#include "snapshot.hpp"
#include "verdict.hpp"

#include "wellclear/core/format.hpp"
#include "wellclear/monitor/monitor.hpp"
#include "wellclear/monitor/shard.hpp"
#include "wellclear/service/runtime.hpp"
#include "wellclear/service/service_main.hpp"
#include "wellclear/web/http_server.hpp"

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
      log.info(
          "alert begin {} {} distance {:.1f} m, filtered {:.1f} m, cpa {:.1f} m in {:.1f} s, "
          "vertical {:.1f} m, profile {}",
          PairName(e.alert), LevelName(e.alert.level), e.alert.distance_m,
          e.alert.filtered_distance_m, e.alert.distance_at_cpa_m, e.alert.time_to_cpa_s,
          e.alert.vertical_distance_m,
          kWellClearProfileNames[static_cast<std::size_t>(e.alert.profile)]);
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

PairKey KeyOf(const ConflictAlert& a) { return {a.first_id, a.second_id}; }

std::optional<monitor::MonitorShard> ShardOf(const MonitorOptions& o) {
  if (!o.shard || !o.sectors) return std::nullopt;
  return monitor::MonitorShard(o.sectors->grid(), *o.shard);
}

// Where the monitor reads the airspace's tracks and vehicle states: a
// shard its block and ring, else the whole airspace (every cell when the
// airspace has sectors).
template <typename T>
bus::QosProfile AirspaceQos(const MonitorOptions& o,
                            const std::optional<monitor::MonitorShard>& shard) {
  if (shard) return bus::InSectors(bus::TopicTraits<T>::ReaderQos(), shard->ReadCells());
  return bus::WholeAirspaceQos<T>(o.sectors.has_value());
}

// The monitor's handlers: data in, one evaluation per tick, alerts and the
// dashboard out. The runtime owns the loop.
class MonitorLoop {
 public:
  MonitorLoop(const MonitorOptions& options, service::Runtime& runtime, DashboardState& dashboard,
              AlertHistory* history)
      : options_(options),
        runtime_(runtime),
        log_(runtime.log()),
        dashboard_(dashboard),
        history_(history),
        monitor_(options.monitor),
        shard_(ShardOf(options)),
        vehicles_(runtime.Subscribe<VehicleState>(
            [this](const VehicleState& v) { monitor_.OnVehicleState(v); }, service::Wake::kAtTick,
            {}, AirspaceQos<VehicleState>(options, shard_))),
        missions_(runtime.Subscribe<Mission>(
            [this](Mission&& m) { missions_by_vehicle_[m.vehicle_id] = std::move(m); })),
        tracks_(runtime.Subscribe<Track>([this](const Track& t) { monitor_.OnTrack(t); },
                                         service::Wake::kAtTick, {},
                                         AirspaceQos<Track>(options, shard_))),
        truths_(
            runtime.Subscribe<TruthState>([this](const TruthState& t) { monitor_.OnTruth(t); })),
        statuses_(runtime.Subscribe<ServiceStatus>(
            [this](ServiceStatus&& s) { OnStatus(std::move(s)); })),
        alert_writer_(runtime.Publish<ConflictAlert>()),
        refresh_ns_(SecondsToNs(options.alert_refresh_s)) {
    // The dashboard serves a whole (empty) snapshot from the start, never
    // a document without its fields.
    now_ = WallClockNowNs();
    dashboard_.Publish(now_, SnapshotJson(Inputs(monitor::CycleReport{})).dump(), {}, metrics_);
    PublishVerdict();
  }

  void Tick(const service::Cycle& cycle) {
    now_ = cycle.now;
    started_ = cycle.mono_ns;
    const monitor::CycleReport report = monitor_.Evaluate(now_);
    std::vector<StoredEvent> stored;
    if (shard_) {
      const monitor::ShardCycle sorted = shard_->Sort(monitor_, report);
      for (const ConflictAlert& alert : sorted.handed_over) HandOver(alert);
      for (const monitor::Encounter& e : sorted.taken_over) TakeOver(e);
      for (const monitor::AlertEvent& event : sorted.events) stored.push_back(OnEvent(event));
    } else {
      for (const monitor::AlertEvent& event : report.events) stored.push_back(OnEvent(event));
    }
    DisposeEnded();
    RefreshActive();
    std::map<PairKey, monitor::Encounter> active;
    for (const monitor::Encounter& e : monitor_.ActiveEncounters()) active[KeyOf(e.alert)] = e;
    dashboard_.SetActive(std::move(active));
    acks_ = dashboard_.Acknowledgements();
    std::string snapshot = SnapshotJson(Inputs(report)).dump();
    UpdateMetrics(report);
    metrics_.cycle_seconds.Observe(NsToSeconds(MonotonicNowNs() - started_));
    dashboard_.Publish(now_, std::move(snapshot), std::move(stored), metrics_);
    PublishVerdict();
  }

  /// The dashboard's server, stopped with the loop, and its port.
  void AttachHttp(web::HttpServer& http, int port) {
    http_ = &http;
    http_port_ = port;
  }

  void FillStatus(bus::StatusPublisher& status) const {
    status.SetState(ServiceState::kRunning);
    status.SetCounter("cycles", static_cast<std::int64_t>(metrics_.cycles));
    status.SetCounter("alerts_active", alerts_active_);
    status.SetCounter("pairs_checked", static_cast<std::int64_t>(metrics_.pairs_checked));
    status.SetCounter("vehicles_alive", metrics_.vehicles_alive);
    status.SetCounter("tracks", metrics_.tracks);
    status.SetCounter("http_port", http_port_);
    if (shard_) {
      status.SetCounter("alerts_taken_over", taken_over_);
      status.SetCounter("alerts_handed_over", handed_over_);
    }
    if (history_ != nullptr) {
      const HistoryHealth h = history_->health();
      status.SetCounter("history.written", static_cast<std::int64_t>(h.written));
      status.SetCounter("history.pending", static_cast<std::int64_t>(h.pending));
      status.SetCounter("history.dropped", static_cast<std::int64_t>(h.dropped));
      status.SetCounter("history.deleted", static_cast<std::int64_t>(h.deleted));
      // Alerts go on; only the history is missing.
      if (!h.ok) status.SetState(ServiceState::kDegraded, h.error);
    }
  }

  // Ends every active alert with CLEAR and disposes it and the pending ones.
  void Stop() {
    const std::vector<monitor::Encounter> active = Owned(monitor_.ActiveEncounters());
    log_.info("shutting down: end and dispose {} alert(s)", active.size());
    for (monitor::Encounter e : active) {
      e.alert.level = AlertLevel::kClear;
      e.alert.stamp_ns = WallClockNowNs();
      e.end_ns = e.alert.stamp_ns;
      WriteAlert(e.alert);
      DisposeAlert(e.alert);
      if (history_ != nullptr) history_->Append(ToHistoryEvent({monitor::AlertEventKind::kEnd, e}));
    }
    for (const auto& [key, pending] : ended_) DisposeAlert(pending.first);
    if (http_ != nullptr) http_->Stop();
  }

 private:
  void OnStatus(ServiceStatus&& s) {
    if (s.service_id == options_.service_id) return;
    PeerEntry& p = peers_[s.service_id];
    p.peer.service_id = s.service_id;
    p.peer.kind = s.kind;
    p.peer.state = s.state;
    p.heard_mono_ns = runtime_.cycle().mono_ns;
  }

  void WriteAlert(const ConflictAlert& alert) {
    if (auto w = alert_writer_.Write(alert); !w) log_.warn("{}", w.error().message);
    ++metrics_.alerts_published;
    verdict_.CountSample(alert.level);
  }

  // Every vehicle with a mission or heard, and what the run has counted.
  void PublishVerdict() {
    VehicleModes modes;
    for (const auto& [id, mission] : missions_by_vehicle_) modes[id] = std::nullopt;
    for (const auto& [id, v] : monitor_.vehicles()) modes[id] = v.state.mode;
    dashboard_.PublishVerdict(
        VerdictJson(modes, verdict_, NsToSeconds(MonotonicNowNs() - start_mono_ns_)).dump());
  }
  void DisposeAlert(const ConflictAlert& alert) {
    if (auto d = alert_writer_.Dispose(alert); !d) log_.warn("{}", d.error().message);
  }

  StoredEvent OnEvent(const monitor::AlertEvent& event) {
    const monitor::Encounter& e = event.encounter;
    const PairKey key = KeyOf(e.alert);
    LogEvent(log_, event);
    WriteAlert(e.alert);
    if (history_ != nullptr) history_->Append(ToHistoryEvent(event));
    const auto level = static_cast<std::size_t>(e.alert.level);
    unsigned& seen = levels_seen_[key];
    if ((seen & (1U << level)) == 0 && e.alert.level != AlertLevel::kClear) {
      seen |= 1U << level;
      ++metrics_.reached_by_level[level];
    }
    if (event.kind == monitor::AlertEventKind::kBegin) ++verdict_.encounters_began;
    if (event.kind == monitor::AlertEventKind::kEnd) {
      verdict_.CountEnd(e.worst_level);
      ended_[key] = {e.alert, started_ + refresh_ns_};
      published_mono_.erase(key);
      levels_seen_.erase(key);
      recent_.push_front(e);
      if (recent_.size() > options_.recent_encounters) recent_.pop_back();
    } else {
      published_mono_[key] = started_;
      ended_.erase(key);  // the pair is back: new data, no dispose
    }
    return {e.alert.stamp_ns, EventJson(event).dump()};
  }

  void DisposeEnded() {
    for (auto it = ended_.begin(); it != ended_.end();) {
      if (started_ < it->second.second) {
        ++it;
        continue;
      }
      DisposeAlert(it->second.first);
      it = ended_.erase(it);
    }
  }

  // The encounters this monitor publishes: all, or a shard's own.
  [[nodiscard]] std::vector<monitor::Encounter> Owned(std::vector<monitor::Encounter> all) const {
    if (shard_) {
      std::erase_if(all, [&](const monitor::Encounter& e) { return !shard_->Owns(e.alert); });
    }
    return all;
  }

  // A shard: the pair's first member left the block; the shard that owns
  // it now goes on with the alert (no END, no dispose).
  void HandOver(const ConflictAlert& alert) {
    log_.info("alert handed over {} {}", PairName(alert), LevelName(alert.level));
    if (auto u = alert_writer_.Unregister(alert); !u) log_.warn("{}", u.error().message);
    published_mono_.erase(KeyOf(alert));
    levels_seen_.erase(KeyOf(alert));
    ++handed_over_;
  }

  // A shard: the pair's first member entered the block mid-encounter; its
  // lifecycle goes on here (same begin and since).
  void TakeOver(const monitor::Encounter& e) {
    log_.info("alert taken over {} {} since {:.1f} s", PairName(e.alert), LevelName(e.alert.level),
              NsToSeconds(now_ - e.alert.since_ns));
    WriteAlert(e.alert);
    published_mono_[KeyOf(e.alert)] = started_;
    levels_seen_[KeyOf(e.alert)] |= 1U << static_cast<std::size_t>(e.alert.level);
    ++taken_over_;
  }

  void RefreshActive() {
    const std::vector<monitor::Encounter> active = Owned(monitor_.ActiveEncounters());
    alerts_active_ = static_cast<std::int64_t>(active.size());
    metrics_.active_by_level.fill(0);
    for (const monitor::Encounter& e : active) {
      ++metrics_.active_by_level[static_cast<std::size_t>(e.alert.level)];
      std::int64_t& last = published_mono_[KeyOf(e.alert)];
      if (started_ - last >= refresh_ns_) {
        WriteAlert(e.alert);
        last = started_;
      }
    }
  }

  SnapshotInputs Inputs(const monitor::CycleReport& report) {
    SnapshotInputs in;
    in.stamp_ns = now_;
    in.monitor = &monitor_;
    in.missions = &missions_by_vehicle_;
    recent_list_.assign(recent_.begin(), recent_.end());
    in.recent = &recent_list_;
    in.min_distance_m = report.min_distance_m;
    in.min_clearance_m = report.min_clearance_m;
    in.acks = &acks_;
    const std::int64_t peer_timeout_ns = SecondsToNs(options_.peer_timeout_s);
    metrics_.peers_alive = 0;
    for (auto& [id, p] : peers_) {
      p.peer.alive =
          p.peer.state != ServiceState::kStopping && started_ - p.heard_mono_ns <= peer_timeout_ns;
      metrics_.peers_alive += p.peer.alive ? 1 : 0;
      in.peers.push_back(p.peer);
    }
    return in;
  }

  void UpdateMetrics(const monitor::CycleReport& report) {
    ++metrics_.cycles;
    metrics_.pairs_checked += report.pairs_checked;
    metrics_.samples = {Samples(vehicles_), Samples(missions_), Samples(tracks_), Samples(truths_),
                        Samples(statuses_)};
    metrics_.vehicles_alive = 0;
    for (const auto& [id, v] : monitor_.vehicles()) metrics_.vehicles_alive += v.alive ? 1 : 0;
    metrics_.tracks = static_cast<std::int64_t>(monitor_.Tracks().size());
    metrics_.truth_objects = static_cast<std::int64_t>(monitor_.truths().size());
    metrics_.true_min_clearance_m = monitor_.truth_summary().min_clearance_m;
    metrics_.true_losses_of_separation = monitor_.truth_summary().losses_of_separation;
    if (history_ != nullptr) {
      const HistoryHealth h = history_->health();
      metrics_.history = MonitorMetrics::History{h.ok, h.written, h.pending, h.dropped};
    }
  }

  const MonitorOptions& options_;
  const service::Runtime& runtime_;
  spdlog::logger& log_;
  DashboardState& dashboard_;
  AlertHistory* history_;  // null: none
  std::map<PairKey, Acknowledgement> acks_;
  monitor::Monitor monitor_;
  std::optional<monitor::MonitorShard> shard_;  // set for a shard (--sectors)
  std::int64_t taken_over_ = 0;
  std::int64_t handed_over_ = 0;
  std::map<std::string, Mission> missions_by_vehicle_;
  std::map<std::string, PeerEntry> peers_;
  std::deque<monitor::Encounter> recent_;  // newest first
  std::vector<monitor::Encounter> recent_list_;
  std::map<PairKey, std::int64_t> published_mono_;  // active alerts
  // Ended alerts and when to dispose them: one refresh period after their
  // CLEAR. Disposed at once, the dispose replaced the CLEAR in the writer's
  // history (keep last 1 per pair) before a lossy network had repaired it,
  // and readers never saw the END (tests/faults, 20 % loss).
  std::map<PairKey, std::pair<ConflictAlert, std::int64_t>> ended_;
  // Levels each active encounter has been at, one bit per level.
  std::map<PairKey, unsigned> levels_seen_;
  MonitorMetrics metrics_;
  VerdictCounts verdict_;
  std::int64_t start_mono_ns_ = MonotonicNowNs();
  bus::Reader<VehicleState>& vehicles_;
  bus::Reader<Mission>& missions_;
  bus::Reader<Track>& tracks_;
  bus::Reader<TruthState>& truths_;
  bus::Reader<ServiceStatus>& statuses_;
  bus::Writer<ConflictAlert>& alert_writer_;
  std::int64_t refresh_ns_;
  StampNs now_ = 0;
  std::int64_t started_ = 0;
  std::int64_t alerts_active_ = 0;
  web::HttpServer* http_ = nullptr;
  int http_port_ = 0;
};

}  // namespace

void MonitorFlags::Add(CLI::App& app) {
  app.add_option("--http-port", http_port,
                 "dashboard TCP port, 0 = any free one (overrides the file)")
      ->check(CLI::Range(0, 65535));
  app.add_option("--history", history, "alert history database, \"\" = none (overrides the file)");
  service::AddShardFlag(app, shard, "publishes the pairs whose first member is in the block");
  app.add_option("--replay", replay,
                 "serve this recording (.wcr) through the dashboard with a timeline, no DDS")
      ->check(CLI::ExistingFile);
}

void MonitorFlags::Apply(MonitorOptions& o) const {
  o.http_port = http_port.value_or(o.http_port);
  o.history.path = history.value_or(o.history.path);
  if (shard) o.shard = shard;
  o.replay_path = replay;
}

ConflictMonitorApp::ConflictMonitorApp(MonitorOptions options,
                                       std::shared_ptr<spdlog::logger> logger)
    : options_(std::move(options)), log_(std::move(logger)) {}

int ConflictMonitorApp::RunReplay() {
  // SIGINT/SIGTERM are taken by the loop below (sigtimedwait), in no other
  // thread: blocked before the HTTP server starts its threads.
  sigset_t stop_signals;
  sigemptyset(&stop_signals);
  sigaddset(&stop_signals, SIGINT);
  sigaddset(&stop_signals, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &stop_signals, nullptr);

  Result<std::unique_ptr<ReplaySession>> opened =
      ReplaySession::Open(options_, options_.replay_path, *log_);
  if (!opened) {
    log_->error("{}", opened.error().message);
    return 1;
  }
  ReplaySession& replay = *opened.value();
  DashboardState dashboard(options_.event_history);
  web::HttpServer http(log_);
  ServeDashboard(http, dashboard, options_, nullptr, &replay);
  const Result<int> port = http.Bind(options_.http_host, static_cast<int>(options_.http_port));
  if (!port) {
    log_->error("{}", port.error().message);
    return 1;
  }
  http.Start();
  log_->info("replay: {} at {} Hz of recording time", options_.replay_path, options_.cycle_rate_hz);
  log_->info("dashboard: http://{}:{}/", options_.http_host, port.value());

  const std::int64_t period_ns = service::PeriodNs(options_.cycle_rate_hz);
  std::int64_t last = MonotonicNowNs();
  for (;;) {
    const timespec wait{0, static_cast<long>(std::min<std::int64_t>(period_ns, 999'999'999))};
    const int signal = sigtimedwait(&stop_signals, nullptr, &wait);
    if (signal == SIGINT || signal == SIGTERM) break;
    const std::int64_t now = MonotonicNowNs();
    if (Result<void> r = replay.Tick(now - last, dashboard); !r) {
      log_->error("replay: {} (paused)", r.error().message);
    }
    last = now;
  }
  log_->info("replay: stopped at {:.1f} s of {:.1f} s",
             NsToSeconds(replay.state().position_ns - replay.state().start_ns),
             NsToSeconds(replay.state().end_ns - replay.state().start_ns));
  http.Stop();
  return 0;
}

int ConflictMonitorApp::Run() {
  if (!options_.replay_path.empty()) return RunReplay();
  service::Runtime runtime(options_.domain_id, options_.service_id, service_kind::kMonitor, log_);
  DashboardState dashboard(options_.event_history);
  std::optional<AlertHistory> history;
  if (!options_.history.path.empty()) history.emplace(options_.history, log_);
  AlertHistory* history_or_null = history ? &*history : nullptr;
  MonitorLoop loop(options_, runtime, dashboard, history_or_null);
  web::HttpServer http(log_);
  ServeDashboard(http, dashboard, options_, history_or_null, nullptr);
  const Result<int> port = http.Bind(options_.http_host, static_cast<int>(options_.http_port));
  if (!port) {
    log_->error("{}", port.error().message);
    return 1;
  }
  http.Start();

  const monitor::MonitorConfig& c = options_.monitor;
  log_->info(
      "monitor {}: {} Hz, vehicle radius {} m, look-ahead {} s, hysteresis {} m for {} s, "
      "staleness {} s, stream {} Hz, well clear against manned traffic: {}",
      options_.service_id, options_.cycle_rate_hz, c.vehicle_radius_m, c.look_ahead_s,
      c.hysteresis_margin_m, c.hysteresis_hold_s, c.staleness_s, options_.stream_rate_hz,
      kWellClearProfileNames[static_cast<std::size_t>(c.manned_profile)]);
  if (options_.shard) {
    const SectorBlock& b = *options_.shard;
    log_->info("shard: owns cells {}..{} x {}..{} of {} m, reads {} cells", b.low.i, b.high.i,
               b.low.j, b.high.j, options_.sectors->side_m, b.WithRing().Cells().size());
  }
  log_->info("dashboard: http://{}:{}/", options_.http_host, port.value());

  loop.AttachHttp(http, port.value());
  runtime.Run(service::HandlersOf(loop, service::PeriodNs(options_.cycle_rate_hz)));
  return 0;
}

}  // namespace wellclear::conflict_monitor
