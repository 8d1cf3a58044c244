#include "traffic_sim_app.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <deque>
#include <map>
#include <optional>
#include <utility>

#include "sbs_emitter.hpp"

#include "wellclear/bus/domain.hpp"
#include "wellclear/bus/participant.hpp"
#include "wellclear/bus/reader.hpp"
#include "wellclear/bus/status.hpp"
#include "wellclear/bus/waitset.hpp"
#include "wellclear/bus/writer.hpp"
#include "wellclear/feeds/tcp.hpp"
#include "wellclear/sim/obstacle_motion.hpp"

namespace wellclear::traffic {
namespace {

// Vehicles not heard from for this long are no longer seen by the radars.
constexpr double kVehicleTimeoutS = 2.0;

struct Obstacle {
  const sim::ObstacleSpec* spec = nullptr;
  sim::ObstacleState state;
  // Position at `stamp_ns` (within a motion step of the state's time).
  [[nodiscard]] Vec2 PositionAt(StampNs state_ns, StampNs stamp_ns) const {
    return state.position + state.velocity * NsToSeconds(stamp_ns - state_ns);
  }
};

struct Radar {
  RadarOptions options;
  sim::RadarModel model;
  std::int64_t next_scan = 0;  // index k of the next scan
};

using bus::ToBusPlot;

}  // namespace

TrafficSimApp::TrafficSimApp(TrafficOptions options, std::shared_ptr<spdlog::logger> logger)
    : options_(std::move(options)), log_(std::move(logger)) {}

int TrafficSimApp::Run() {
  bus::Participant participant(static_cast<dds_domainid_t>(options_.domain_id));
  // The vehicles' states matter only to a radar that sees them and to
  // obstacles that chase them; otherwise every state written would wake this
  // process for nothing.
  const bool needs_vehicles =
      std::any_of(options_.radars.begin(), options_.radars.end(),
                  [](const auto& r) { return r.sees_vehicles; }) ||
      std::any_of(options_.scenario.obstacles.begin(), options_.scenario.obstacles.end(),
                  [](const sim::ObstacleSpec& o) { return o.motion == sim::MotionKind::kChase; });
  std::optional<bus::Reader<VehicleState>> vehicles;
  if (needs_vehicles) {
    vehicles.emplace(participant, bus::TopicTraits<VehicleState>::ReaderQos(),
                     bus::ReaderOptions{log_});
  }
  bus::Writer<TruthState> truth_writer(participant);
  bus::Writer<Plot> plot_writer(participant);
  bus::StatusPublisher status(participant, options_.service_id, kTrafficKind);
  if (vehicles) status.Watch(*vehicles);
  status.Watch(truth_writer);
  status.Watch(plot_writer);
  bus::WaitSet waitset(participant);
  bus::ShutdownSignals signals(waitset);

  // Time: wall-clock stamps that advance with the monotonic clock.
  const StampNs t0 = WallClockNowNs();
  const std::int64_t mono0 = MonotonicNowNs();
  auto now_ns = [&] { return t0 + (MonotonicNowNs() - mono0); };

  std::vector<Obstacle> obstacles;
  for (const sim::ObstacleSpec& spec : options_.scenario.obstacles) {
    obstacles.push_back({&spec, sim::InitialObstacleState(spec, {}, -1)});
  }
  std::vector<Radar> radars;
  for (std::size_t i = 0; i < options_.radars.size(); ++i) {
    // One stream per radar, all from the one seed.
    const std::uint64_t seed = options_.seed + 0x9E3779B97F4A7C15ULL * i;
    radars.push_back({options_.radars[i], sim::RadarModel(options_.radars[i].params, seed), 0});
  }
  log_->info(
      "scenario {}: {} obstacle(s) ({} vehicle(s) in the file left to the agents), "
      "{} radar(s), seed {}, truth {} Hz",
      options_.scenario_path, obstacles.size(), options_.scenario.vehicles.size(), radars.size(),
      options_.seed, options_.truth_rate_hz);

  // The SBS-1 server: transponder-equipped obstacles as dump1090 serves them.
  std::optional<feeds::TcpLineServer> sbs_server;
  std::optional<SbsEmitter> sbs;
  std::int64_t sbs_bytes = 0;
  if (options_.sbs_server) {
    Result<feeds::TcpLineServer> listening =
        feeds::TcpLineServer::Listen(options_.sbs_server->host, options_.sbs_server->port);
    if (!listening) {
      log_->error("SBS-1 server: cannot listen on {}", listening.error().message);
      return 1;
    }
    sbs_server.emplace(std::move(listening).value());
    sbs.emplace(options_.origin, options_.seed);
    const auto equipped = std::count_if(obstacles.begin(), obstacles.end(), [](const Obstacle& o) {
      return !o.spec->transponder_id.empty();
    });
    log_->info("SBS-1 server on {}:{}: {} transponder-equipped obstacle(s)",
               options_.sbs_server->host, sbs_server->port(), equipped);
  }

  std::map<std::string, VehicleState> live;  // latest state per vehicle
  auto vehicle_at = [&](const VehicleState& v, StampNs t) {
    return Vec2(v.position + v.velocity * NsToSeconds(t - v.stamp_ns));
  };
  auto drain_vehicles = [&](StampNs now) {
    if (!vehicles) return;
    const Result<std::size_t> taken = vehicles->TakeAll([&](VehicleState&& v) {
      auto it = live.find(v.vehicle_id);
      if (it == live.end() || v.stamp_ns >= it->second.stamp_ns) live[v.vehicle_id] = std::move(v);
    });
    if (!taken) log_->warn("{}", taken.error().message);
    std::erase_if(live, [&](const auto& kv) {
      return NsToSeconds(now - kv.second.stamp_ns) > kVehicleTimeoutS;
    });
  };

  const std::int64_t step_ns = SecondsToNs(options_.motion_step_s);
  StampNs motion_ns = t0;  // time of the obstacles' states
  auto advance_motion = [&](StampNs until) {
    while (motion_ns + step_ns <= until) {
      for (Obstacle& o : obstacles) {
        if (o.spec->motion == sim::MotionKind::kChase) {
          const auto it = live.find(o.spec->target_vehicle_id);
          // No live target: hold position (aim at itself).
          const Vec2 target =
              it != live.end() ? vehicle_at(it->second, motion_ns) : o.state.position;
          sim::AimObstacle(*o.spec, target, o.state);
        } else {
          sim::AimObstacle(*o.spec, Vec2::Zero(), o.state);
        }
        sim::AdvanceObstacle(*o.spec, options_.motion_step_s, o.state);
      }
      motion_ns += step_ns;
    }
  };

  const std::int64_t truth_period = SecondsToNs(1.0 / options_.truth_rate_hz);
  const std::int64_t status_period = 250'000'000;  // 4 Hz
  StampNs next_truth = t0;
  StampNs next_status = t0;
  std::deque<sim::RadarScan> pending;  // in delivery order per radar; sorted on insertion
  std::int64_t plots_published = 0, truths_published = 0, scans = 0, false_plots = 0;

  while (!bus::ShutdownSignals::requested()) {
    StampNs wake = std::min(next_truth, next_status);
    for (const Radar& r : radars) wake = std::min(wake, r.model.ScanStampNs(t0, r.next_scan));
    if (!pending.empty()) wake = std::min(wake, pending.front().delivery_stamp_ns);
    if (sbs && sbs->NextDueNs() != 0) wake = std::min(wake, sbs->NextDueNs());
    const std::int64_t wait_ns = wake - now_ns();
    if (wait_ns > 0) {
      const Result<int> woke = waitset.Wait(std::chrono::nanoseconds(wait_ns));
      if (!woke) log_->warn("{}", woke.error().message);
      if (waitset.triggered()) break;
    }
    const StampNs now = now_ns();
    drain_vehicles(now);
    advance_motion(now);

    if (now >= next_truth) {
      for (const Obstacle& o : obstacles) {
        TruthState t;
        t.object_id = o.spec->id;
        t.stamp_ns = now;
        t.position = o.PositionAt(motion_ns, now);
        t.velocity = o.state.velocity;
        t.radius_m = o.state.radius_m;
        if (auto w = truth_writer.Write(t); !w) {
          log_->warn("{}", w.error().message);
        } else {
          ++truths_published;
        }
      }
      next_truth += truth_period;
      if (next_truth <= now) next_truth = now + truth_period;  // overran: do not burst
    }

    for (Radar& r : radars) {
      StampNs scan_ns = r.model.ScanStampNs(t0, r.next_scan);
      if (scan_ns > now) continue;
      // Scans missed by a long stall are skipped, not made up.
      while (r.model.ScanStampNs(t0, r.next_scan + 1) <= now) ++r.next_scan;
      ++r.next_scan;
      // The scan is taken now, when this loop got to it (its schedule's
      // instant or a little after): the plots describe the world at the
      // instant they are stamped with, and the time a plot takes to reach the
      // tracker is the bus's, not this process's wake-up lag.
      scan_ns = now;
      std::vector<sim::RadarTarget> targets;
      for (const Obstacle& o : obstacles) {
        targets.push_back({o.spec->id, o.PositionAt(motion_ns, scan_ns), o.spec->transponder_id,
                           o.spec->callsign, o.spec->altitude_m});
      }
      if (r.options.sees_vehicles) {
        for (const auto& [id, v] : live)
          targets.push_back({id, vehicle_at(v, scan_ns), {}, {}, {}});
      }
      sim::RadarScan scan = r.model.Scan(scan_ns, targets);
      ++scans;
      for (const sim::RadarPlot& p : scan.plots) false_plots += p.object_id.empty() ? 1 : 0;
      const auto at = std::upper_bound(
          pending.begin(), pending.end(), scan.delivery_stamp_ns,
          [](StampNs t, const sim::RadarScan& s) { return t < s.delivery_stamp_ns; });
      pending.insert(at, std::move(scan));
    }

    while (!pending.empty() && pending.front().delivery_stamp_ns <= now) {
      for (const sim::RadarPlot& p : pending.front().plots) {
        if (auto w = plot_writer.Write(ToBusPlot(p)); !w) {
          log_->warn("{}", w.error().message);
        } else {
          ++plots_published;
        }
      }
      pending.pop_front();
    }

    if (sbs_server) {
      if (const int joined = sbs_server->Accept(); joined > 0)
        log_->info("SBS-1 server: {} client(s) connected", sbs_server->clients());
      std::vector<SbsTarget> targets;
      for (const Obstacle& o : obstacles) {
        if (o.spec->transponder_id.empty()) continue;
        targets.push_back({o.spec->transponder_id, o.spec->callsign, o.PositionAt(motion_ns, now),
                           o.state.velocity, o.spec->altitude_m});
      }
      if (const std::string lines = sbs->Due(now, targets); !lines.empty()) {
        sbs_server->Broadcast(lines);
        sbs_bytes += static_cast<std::int64_t>(lines.size());
      }
    }

    if (now >= next_status) {
      status.SetState(ServiceState::kRunning);
      if (sbs_server) {
        status.SetCounter("sbs.clients", static_cast<std::int64_t>(sbs_server->clients()));
        status.SetCounter("sbs.bytes", sbs_bytes);
      }
      status.SetCounter("obstacles", static_cast<std::int64_t>(obstacles.size()));
      status.SetCounter("vehicles_seen", static_cast<std::int64_t>(live.size()));
      status.SetCounter("scans", scans);
      status.SetCounter("plots", plots_published);
      status.SetCounter("false_plots", false_plots);
      status.SetCounter("truths", truths_published);
      if (auto w = status.Publish(now); !w) log_->warn("{}", w.error().message);
      next_status = now + status_period;
    }
  }

  log_->info("shutting down: dispose the truths ({} plots, {} truths published)", plots_published,
             truths_published);
  for (const Obstacle& o : obstacles) {
    TruthState t;
    t.object_id = o.spec->id;
    if (auto d = truth_writer.Dispose(t); !d) log_->warn("{}", d.error().message);
  }
  status.SetState(ServiceState::kStopping);
  (void)status.Publish();
  return 0;
}

}  // namespace wellclear::traffic
