#include "traffic_app.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <deque>
#include <map>
#include <optional>
#include <utility>

#include "sbs_emitter.hpp"
#include "surveillance_emitters.hpp"

#include "wellclear/bus/domain.hpp"
#include "wellclear/net/tcp.hpp"
#include "wellclear/net/udp.hpp"
#include "wellclear/service/runtime.hpp"
#include "wellclear/sim/traffic_world.hpp"

namespace wellclear::traffic {
namespace {

// Vehicles not heard from for this long are no longer seen by the radars.
constexpr double kVehicleTimeoutS = 2.0;

struct Radar {
  RadarOptions options;
  sim::RadarModel model;
  std::int64_t next_scan = 0;                          // index k of the next scan
  std::optional<AsterixOutputOptions::Radar> asterix;  // set: its scans go out as ASTERIX
};

// A scan waiting for its delivery time.
struct PendingScan {
  std::size_t radar = 0;
  sim::RadarScan scan;
};

using bus::ToBusPlot;

// The vehicles' states matter only to a radar that sees them and to
// obstacles that chase them; otherwise every state written would wake this
// process for nothing.
bool NeedsVehicles(const TrafficOptions& o) {
  return std::any_of(o.radars.begin(), o.radars.end(),
                     [](const auto& r) { return r.sees_vehicles; }) ||
         std::any_of(
             o.scenario.obstacles.begin(), o.scenario.obstacles.end(),
             [](const sim::ObstacleSpec& s) { return s.motion == sim::MotionKind::kChase; });
}

Vec2 VehicleAt(const VehicleState& v, StampNs t) {
  return v.position + v.velocity * NsToSeconds(t - v.stamp_ns);
}

// The traffic's handlers: live vehicles in; the world stepped, truths,
// radar plots and SBS-1 lines out, each on its own schedule. The runtime
// owns the loop; this class decides when it must wake.
class TrafficLoop {
 public:
  TrafficLoop(const TrafficOptions& options, service::Runtime& runtime)
      : options_(options),
        log_(runtime.log()),
        t0_(WallClockNowNs()),
        mono0_(MonotonicNowNs()),
        world_(options.scenario.obstacles, t0_, options.motion_step_s),
        truth_schedule_(SecondsToNs(1.0 / options.truth_rate_hz), t0_) {
    if (NeedsVehicles(options)) {
      runtime.KeepNewestStates(live_, options.sectors.has_value());
    }
    truth_writer_ = &runtime.Publish<TruthState>();
    plot_writer_ = &runtime.Publish<Plot>();
    for (std::size_t i = 0; i < options.radars.size(); ++i) {
      // One stream per radar, all from the one seed.
      const std::uint64_t seed = options.seed + 0x9E3779B97F4A7C15ULL * i;
      radars_.push_back(
          {options.radars[i], sim::RadarModel(options.radars[i].params, seed), 0, std::nullopt});
    }
    if (options.asterix) {
      for (const AsterixOutputOptions::Radar& r : options.asterix->radars)
        radars_[r.index].asterix = r;
      asterix_.emplace(options.origin);
      if (options.asterix->adsb)
        adsb_schedule_.emplace(service::PeriodNs(options.asterix->adsb_rate_hz), t0_);
    }
    if (options.remote_id) {
      remote_id_.emplace(options.origin, options.remote_id->position_sigma_m,
                         options.seed ^ 0x5EEDULL);
      remote_id_schedule_.emplace(service::PeriodNs(options.remote_id->rate_hz), t0_);
    }
  }

  /// Opens the ASTERIX and Remote ID sockets when configured; false when
  /// one cannot be opened.
  bool StartUdp() {
    const auto open = [&](const char* what, const UdpDestination& to,
                          std::optional<net::UdpSocket>& socket) {
      Result<net::UdpSocket> s = net::UdpSocket::Connect(to.host, to.port);
      if (!s) {
        log_.error("{}: cannot send to {}:{}: {}", what, to.host, to.port, s.error().message);
        return false;
      }
      socket.emplace(std::move(s).value());
      log_.info("{}: sending to udp {}:{}", what, to.host, to.port);
      return true;
    };
    if (options_.asterix && !open("ASTERIX", options_.asterix->send_to, asterix_socket_))
      return false;
    if (options_.remote_id && !open("Remote ID", options_.remote_id->send_to, remote_id_socket_))
      return false;
    return true;
  }

  /// Opens the SBS-1 server when configured; false when it cannot listen.
  bool StartSbs() {
    if (!options_.sbs_server) return true;
    Result<net::TcpLineServer> listening =
        net::TcpLineServer::Listen(options_.sbs_server->host, options_.sbs_server->port);
    if (!listening) {
      log_.error("SBS-1 server: cannot listen on {}", listening.error().message);
      return false;
    }
    sbs_server_.emplace(std::move(listening).value());
    sbs_.emplace(options_.origin, options_.seed);
    const auto equipped =
        std::count_if(world_.specs().begin(), world_.specs().end(),
                      [](const sim::ObstacleSpec& o) { return !o.transponder_id.empty(); });
    log_.info("SBS-1 server on {}:{}: {} transponder-equipped obstacle(s)",
              options_.sbs_server->host, sbs_server_->port(), equipped);
    return true;
  }

  [[nodiscard]] std::size_t radar_count() const { return radars_.size(); }

  /// The earliest instant something is due, on the monotonic clock.
  [[nodiscard]] std::int64_t NextDeadline() const {
    StampNs wake = truth_schedule_.next();
    for (const Radar& r : radars_) wake = std::min(wake, r.model.ScanStampNs(t0_, r.next_scan));
    if (!pending_.empty()) wake = std::min(wake, pending_.front().scan.delivery_stamp_ns);
    if (sbs_ && sbs_->NextDueNs() != 0) wake = std::min(wake, sbs_->NextDueNs());
    if (adsb_schedule_) wake = std::min(wake, adsb_schedule_->next());
    if (remote_id_schedule_) wake = std::min(wake, remote_id_schedule_->next());
    return wake - t0_ + mono0_;
  }

  void Tick(const service::Cycle& cycle) {
    // Wall-clock stamps that advance with the monotonic clock.
    const StampNs now = t0_ + (cycle.mono_ns - mono0_);
    std::erase_if(live_, [&](const auto& kv) {
      return NsToSeconds(now - kv.second.stamp_ns) > kVehicleTimeoutS;
    });
    world_.AdvanceTo(now, [this](const std::string& id, StampNs at) -> std::optional<Vec2> {
      const auto it = live_.find(id);
      if (it == live_.end()) return std::nullopt;  // no live target: hold position
      return VehicleAt(it->second, at);
    });
    if (truth_schedule_.Due(now)) {
      PublishTruths(now);
      truth_schedule_.Advance(now);
    }
    for (Radar& r : radars_) Scan(r, now);
    DeliverPlots(now);
    ServeSbs(now);
    SendAdsb(now);
    SendRemoteId(now);
  }

  void FillStatus(bus::StatusPublisher& status) const {
    status.SetState(ServiceState::kRunning);
    if (sbs_server_) {
      status.SetCounter("sbs.clients", static_cast<std::int64_t>(sbs_server_->clients()));
      status.SetCounter("sbs.bytes", sbs_bytes_);
    }
    if (asterix_socket_) status.SetCounter("asterix.datagrams", asterix_datagrams_);
    if (remote_id_socket_) status.SetCounter("remote_id.datagrams", remote_id_datagrams_);
    status.SetCounter("send_errors", send_errors_);
    status.SetCounter("obstacles", static_cast<std::int64_t>(world_.states().size()));
    status.SetCounter("vehicles_seen", static_cast<std::int64_t>(live_.size()));
    status.SetCounter("scans", scans_);
    status.SetCounter("plots", plots_published_);
    status.SetCounter("false_plots", false_plots_);
    status.SetCounter("truths", truths_published_);
  }

  // Disposes the truths.
  void Stop() {
    log_.info("shutting down: dispose the truths ({} plots, {} truths published)", plots_published_,
              truths_published_);
    for (const sim::ObstacleSpec& spec : world_.specs()) {
      TruthState t;
      t.object_id = spec.id;
      if (auto d = truth_writer_->Dispose(t); !d) log_.warn("{}", d.error().message);
    }
  }

 private:
  void PublishTruths(StampNs now) {
    for (std::size_t k = 0; k < world_.states().size(); ++k) {
      TruthState t;
      t.object_id = world_.specs()[k].id;
      t.stamp_ns = now;
      t.position = world_.PositionAt(k, now);
      t.velocity = world_.states()[k].velocity;
      t.radius_m = world_.states()[k].radius_m;
      if (auto w = truth_writer_->Write(t); !w) {
        log_.warn("{}", w.error().message);
      } else {
        ++truths_published_;
      }
    }
  }

  void Send(net::UdpSocket& socket, std::span<const std::uint8_t> datagram, std::int64_t& sent) {
    if (Result<void> r = socket.Send(datagram); !r) {
      if (++send_errors_ <= 10 || send_errors_ % 100 == 0) log_.warn("{}", r.error().message);
    } else {
      ++sent;
    }
  }

  // The transponder obstacles at `now`, as the ADS-B sources see them.
  std::vector<SbsTarget> TransponderTargets(StampNs now) const {
    std::vector<SbsTarget> targets;
    for (std::size_t k = 0; k < world_.states().size(); ++k) {
      const sim::ObstacleSpec& spec = world_.specs()[k];
      if (spec.transponder_id.empty()) continue;
      // A transponder of no known kind is manned traffic (sim/radar.hpp).
      const ObjectCategory category = sim::CategoryOfKind(spec.kind);
      targets.push_back(
          {spec.transponder_id, spec.callsign, world_.PositionAt(k, now),
           world_.states()[k].velocity, world_.AltitudeAt(k, now),
           category == ObjectCategory::kUnknown ? ObjectCategory::kMannedAircraft : category});
    }
    return targets;
  }

  void SendAdsb(StampNs now) {
    if (!adsb_schedule_ || !adsb_schedule_->Due(now)) return;
    adsb_schedule_->Advance(now);
    const std::vector<SbsTarget> targets = TransponderTargets(now);
    Result<std::vector<std::uint8_t>> datagram =
        asterix_->Adsb(options_.asterix->adsb_sac, options_.asterix->adsb_sic, now, targets);
    if (!datagram) {
      log_.warn("ASTERIX CAT021: {}", datagram.error().message);
    } else if (!datagram.value().empty()) {
      Send(*asterix_socket_, datagram.value(), asterix_datagrams_);
    }
  }

  void SendRemoteId(StampNs now) {
    if (!remote_id_schedule_ || !remote_id_schedule_->Due(now)) return;
    remote_id_schedule_->Advance(now);
    std::vector<RemoteIdTarget> drones;
    for (std::size_t k = 0; k < world_.states().size(); ++k) {
      const sim::ObstacleSpec& spec = world_.specs()[k];
      if (spec.kind != options_.remote_id->kind) continue;
      drones.push_back({spec.id, world_.PositionAt(k, now), world_.states()[k].velocity,
                        world_.AltitudeAt(k, now)});
    }
    for (const std::vector<std::uint8_t>& d : remote_id_->Due(now, drones))
      Send(*remote_id_socket_, d, remote_id_datagrams_);
  }

  void Scan(Radar& r, StampNs now) {
    if (r.model.ScanStampNs(t0_, r.next_scan) > now) return;
    // Scans missed by a long stall are skipped, not made up.
    while (r.model.ScanStampNs(t0_, r.next_scan + 1) <= now) ++r.next_scan;
    ++r.next_scan;
    // The scan is taken now, when this loop got to it (its schedule's
    // instant or a little after): the plots describe the world at the
    // instant they are stamped with, and the time a plot takes to reach the
    // tracker is the bus's, not this process's wake-up lag.
    std::vector<sim::RadarTarget> targets = world_.RadarTargets(now);
    if (r.options.sees_vehicles) {
      for (const auto& [id, v] : live_) targets.push_back({id, VehicleAt(v, now), {}, {}, {}});
    }
    sim::RadarScan scan = r.model.Scan(now, targets);
    ++scans_;
    for (const sim::RadarPlot& p : scan.plots) false_plots_ += p.object_id.empty() ? 1 : 0;
    const auto at = std::upper_bound(
        pending_.begin(), pending_.end(), scan.delivery_stamp_ns,
        [](StampNs t, const PendingScan& s) { return t < s.scan.delivery_stamp_ns; });
    pending_.insert(at, {static_cast<std::size_t>(&r - radars_.data()), std::move(scan)});
  }

  void DeliverPlots(StampNs now) {
    while (!pending_.empty() && pending_.front().scan.delivery_stamp_ns <= now) {
      const PendingScan& pending = pending_.front();
      const Radar& radar = radars_[pending.radar];
      if (radar.asterix) {
        Result<std::vector<std::uint8_t>> datagram = asterix_->Scan(
            radar.asterix->sac, radar.asterix->sic, radar.options.params, pending.scan);
        if (!datagram) {
          log_.warn("ASTERIX CAT048: {}", datagram.error().message);
        } else {
          Send(*asterix_socket_, datagram.value(), asterix_datagrams_);
          plots_published_ += static_cast<std::int64_t>(pending.scan.plots.size());
        }
        pending_.pop_front();
        continue;
      }
      for (const sim::RadarPlot& p : pending.scan.plots) {
        if (auto w = plot_writer_->Write(ToBusPlot(p)); !w) {
          log_.warn("{}", w.error().message);
        } else {
          ++plots_published_;
        }
      }
      pending_.pop_front();
    }
  }

  void ServeSbs(StampNs now) {
    if (!sbs_server_) return;
    if (const int joined = sbs_server_->Accept(); joined > 0)
      log_.info("SBS-1 server: {} client(s) connected", sbs_server_->clients());
    const std::vector<SbsTarget> targets = TransponderTargets(now);
    if (const std::string lines = sbs_->Due(now, targets); !lines.empty()) {
      sbs_server_->Broadcast(lines);
      sbs_bytes_ += static_cast<std::int64_t>(lines.size());
    }
  }

  const TrafficOptions& options_;
  spdlog::logger& log_;
  StampNs t0_;
  std::int64_t mono0_;
  sim::TrafficWorld world_;
  service::Schedule truth_schedule_;
  std::vector<Radar> radars_;
  bus::Writer<TruthState>* truth_writer_ = nullptr;
  bus::Writer<Plot>* plot_writer_ = nullptr;
  std::map<std::string, VehicleState> live_;  // latest state per vehicle
  std::deque<PendingScan> pending_;           // in delivery order; sorted on insertion
  std::optional<net::TcpLineServer> sbs_server_;
  std::optional<SbsEmitter> sbs_;
  std::int64_t sbs_bytes_ = 0;
  std::optional<AsterixEmitter> asterix_;
  std::optional<service::Schedule> adsb_schedule_;
  std::optional<net::UdpSocket> asterix_socket_;
  std::int64_t asterix_datagrams_ = 0;
  std::optional<RemoteIdEmitter> remote_id_;
  std::optional<service::Schedule> remote_id_schedule_;
  std::optional<net::UdpSocket> remote_id_socket_;
  std::int64_t remote_id_datagrams_ = 0;
  std::int64_t send_errors_ = 0;
  std::int64_t plots_published_ = 0;
  std::int64_t truths_published_ = 0;
  std::int64_t scans_ = 0;
  std::int64_t false_plots_ = 0;
};

}  // namespace

TrafficSimApp::TrafficSimApp(TrafficOptions options, std::shared_ptr<spdlog::logger> logger)
    : options_(std::move(options)), log_(std::move(logger)) {}

int TrafficSimApp::Run() {
  service::Runtime runtime(options_.domain_id, options_.service_id, service_kind::kTraffic, log_);
  TrafficLoop loop(options_, runtime);
  log_->info(
      "scenario {}: {} obstacle(s) ({} vehicle(s) in the file left to the agents), "
      "{} radar(s), seed {}, truth {} Hz",
      options_.scenario_path, options_.scenario.obstacles.size(), options_.scenario.vehicles.size(),
      loop.radar_count(), options_.seed, options_.truth_rate_hz);
  if (!loop.StartSbs() || !loop.StartUdp()) return 1;

  runtime.Run(service::HandlersOf(loop, 0));  // no fixed period: the loop's own deadlines
  return 0;
}

}  // namespace wellclear::traffic
