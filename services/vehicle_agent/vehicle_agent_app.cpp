#include "vehicle_agent_app.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <string_view>
#include <utility>
#include <vector>

#include "backend.hpp"
#include "mavlink_backend.hpp"

#include "wellclear/service/runtime.hpp"

namespace wellclear::agent {
namespace {

void LogEvents(spdlog::logger& log, const std::vector<guidance::AgentEvent>& events) {
  for (const guidance::AgentEvent& e : events) {
    switch (e.kind) {
      case guidance::AgentEvent::Kind::kFailsafeEntered:
        log.warn("FAILSAFE: {}; holding position, avoiding the last known obstacles", e.detail);
        break;
      case guidance::AgentEvent::Kind::kFlyingWithoutTracker:
        log.warn("{}", e.detail);
        break;
      case guidance::AgentEvent::Kind::kMissionApplied:
        log.info("mission applied: {}", e.detail);
        break;
      default:
        log.info("{}", e.detail);
    }
  }
}

// The agent's handlers: the bus feeds guidance::AgentCore, each tick drives the
// backend and publishes the state. The runtime owns the loop.
class AgentLoop {
 public:
  // `mavlink`: the same backend when it is an autopilot's (it says why the
  // vehicle is not placed yet), else null.
  AgentLoop(const AgentOptions& options, std::unique_ptr<VehicleBackend> backend,
            const MavlinkBackend* mavlink, service::Runtime& runtime)
      : settings_(options.settings),
        log_(runtime.log()),
        core_(options.settings),
        backend_(std::move(backend)),
        mavlink_(mavlink),
        state_schedule_(service::PeriodNs(options.state_rate_hz), MonotonicNowNs()),
        placed_(mavlink == nullptr) {  // the model starts where the config says
    core_.SetRoute(options.route);
    // Dispatch order: missions, tracker heartbeats, vehicles, then tracks.
    runtime.Subscribe<Mission>([this](const Mission& m) {
      if (core_.OnMission(m)) backend_->Resume();
    });
    // Only the trackers' statuses (the surveillance heartbeat) enter the
    // reader, not those of every service in the airspace.
    runtime.Subscribe<ServiceStatus>(
        [this, &runtime](const ServiceStatus& s) {
          if (s.state != ServiceState::kStopping) core_.OnTrackerHeartbeat(runtime.cycle().now);
        },
        service::Wake::kAtTick,
        [](const wellclear_ServiceStatus& s) {
          return s.kind != nullptr && std::string_view(s.kind) == service_kind::kTracker;
        });
    // With sectors, from the cells around the vehicle (Tick moves them).
    vehicles_in_ = runtime.SubscribeAirspace<VehicleState>(
        options.sectors,
        [this, &runtime](const VehicleState& v) { core_.OnVehicleState(v, runtime.cycle().now); });
    tracks_in_ = runtime.SubscribeAirspace<Track>(
        options.sectors,
        [this, &runtime](const Track& t) { return core_.OnTrack(t, runtime.cycle().now); },
        options.tick_on_track ? service::Wake::kOnData : service::Wake::kAtTick);
    state_writer_ =
        runtime.PublishAirspace<VehicleState>(options.sectors, &VehicleState::vehicle_id);
    if (options.mavlink && options.mavlink->adsb_from_autopilot)
      plot_writer_ = &runtime.Publish<Plot>();
  }

  [[nodiscard]] std::string backend_name() const { return backend_->Describe(); }

  void Tick(const service::Cycle& cycle) {
    PublishPlots();
    const std::optional<avoidance::Kinematics> own = backend_->Read(cycle.now);
    if (!own) {
      NotPlaced();
      return;
    }
    if (!placed_) {
      placed_ = true;
      if (mavlink_ != nullptr) {
        log_.info("placed at ({:.1f}, {:.1f}) m: publishing the vehicle's state", own->position.x(),
                  own->position.y());
      }
    }
    vehicles_in_.MoveTo(own->position);
    tracks_in_.MoveTo(own->position);
    if (const auto altitude = backend_->Altitude())
      core_.SetAltitude(altitude->first, altitude->second);
    const std::optional<VehicleMode> taken = backend_->Override();
    // The law flies only what is ours to fly; in PILOT or LINK_LOST the
    // state still says where the vehicle is, and why it is not commanded.
    if (taken == VehicleMode::kPilot || taken == VehicleMode::kLinkLost) {
      result_.command = Vec2::Zero();
      result_.mode = *taken;
      result_.events.clear();
    } else {
      result_ = core_.Tick(*own, cycle.now);
      backend_->Command(result_.command, cycle.now);
      if (taken) result_.mode = *taken;  // connecting: streaming, not yet flying it
    }
    LogEvents(log_, result_.events);
    if (first_ || result_.mode != last_mode_) {
      log_.info("mode {}", VehicleModeName(result_.mode));
      last_mode_ = result_.mode;
      first_ = false;
    }
    const std::int64_t mono = MonotonicNowNs();
    state_ = MakeState(*own, cycle.now);
    have_state_ = true;
    const bool state_due = state_schedule_.Due(mono);
    if (state_due || cycle.data_woke) WriteState();
    if (state_due) state_schedule_.Advance(mono);
  }

  void FillStatus(bus::StatusPublisher& status) const {
    if (placed_) {
      status.SetState(ServiceState::kRunning, std::string(VehicleModeName(result_.mode)));
    } else {
      // Up, but publishing no state: the operator sees the mode and why here.
      status.SetState(ServiceState::kDegraded, NotPlacedDetail());
    }
    status.SetCounter("obstacles_active", result_.active_obstacles);
    status.SetCounter("waypoint_index", result_.waypoint_index);
    // The safety extensions in use (docs/safety.md), in thousandths: counters are integers.
    const avoidance::LawParams& law = settings_.law;
    status.SetCounter("extensions.closing_speed_tau_ms",
                      std::llround(1000.0 * law.closing_speed_tau_s));
    status.SetCounter("extensions.overtaking_gain_milli",
                      std::llround(1000.0 * law.overtaking_gain));
    status.SetCounter("extensions.uncertainty_kappa_milli",
                      std::llround(1000.0 * settings_.uncertainty_kappa));
    status.SetCounter("extensions.latency_margin_ms",
                      std::llround(1000.0 * settings_.latency_margin_s));
    backend_->FillStatus(status);
  }

  // A last state, then the instance disposed.
  void Stop() {
    if (!have_state_) return;  // never published one
    log_.info("shutting down: last state, then dispose");
    state_.stamp_ns = WallClockNowNs();
    WriteState();
    if (auto d = state_writer_.Dispose(state_); !d) log_.warn("{}", d.error().message);
  }

 private:
  // What the vehicle's own ADS-B receiver heard, for the tracker.
  void PublishPlots() {
    if (plot_writer_ == nullptr) return;
    for (const Plot& p : backend_->TakePlots()) {
      if (auto w = plot_writer_->Write(p); !w) log_.warn("{}", w.error().message);
    }
  }

  // No position yet (an autopilot not heard, or its EKF origin or local
  // position not come): no VehicleState, since any position would be made
  // up. The mode (IDLE while connecting, LINK_LOST) and the reason go into
  // the status, and into the log once each time they change.
  void NotPlaced() {
    result_.mode = backend_->Override().value_or(VehicleMode::kIdle);
    result_.command = Vec2::Zero();
    result_.events.clear();
    not_placed_why_ =
        mavlink_ != nullptr ? mavlink_->NotPlacedReason() : std::string("no position yet");
    std::string line = NotPlacedDetail();
    if (line == not_placed_logged_) return;
    if (result_.mode == VehicleMode::kLinkLost) {
      log_.warn("mode {}", line);
    } else {
      log_.info("mode {}", line);
    }
    not_placed_logged_ = std::move(line);
    last_mode_ = result_.mode;
    first_ = false;
  }

  [[nodiscard]] std::string NotPlacedDetail() const {
    return fmt::format("{}, not placed: {}; no vehicle state published until it is",
                       VehicleModeName(result_.mode), not_placed_why_);
  }

  void WriteState() {
    if (auto w = state_writer_.Write(state_, state_.position); !w)
      log_.warn("{}", w.error().message);
  }

  [[nodiscard]] VehicleState MakeState(const avoidance::Kinematics& own, StampNs stamp) const {
    VehicleState s;
    s.vehicle_id = settings_.id;
    s.stamp_ns = stamp;
    s.position = own.position;
    s.velocity = own.velocity;
    s.command = result_.command;
    s.max_speed_mps = settings_.vehicle.max_speed_mps;
    s.gain_l = settings_.vehicle.gain_l;
    s.safety_radius_m = settings_.vehicle.safety_radius_m;
    s.avoidance_radius_m = settings_.vehicle.avoidance_radius_m;
    s.mode = result_.mode;
    s.waypoint_index = result_.waypoint_index;
    s.nearest_obstacle_id = result_.nearest_obstacle_id;
    s.nearest_clearance_m = result_.nearest_clearance_m;
    s.source_stamp_ns = result_.newest_source_stamp_ns;
    s.altitude_m = core_.altitude_m();
    s.vertical_speed_mps = core_.vertical_speed_mps();
    s.safety_half_height_m = HalfHeightToBus(settings_.safety_half_height_m);
    s.avoidance_half_height_m = HalfHeightToBus(settings_.avoidance_half_height_m);
    return s;
  }

  const guidance::AgentSettings& settings_;
  spdlog::logger& log_;
  guidance::AgentCore core_;
  std::unique_ptr<VehicleBackend> backend_;
  const MavlinkBackend* mavlink_;
  service::Schedule state_schedule_;
  // With sectors: the state into the cells around the vehicle, the others'
  // states and the tracks from the cells near it.
  bus::AirspaceWriter<VehicleState> state_writer_;
  service::AirspaceSubscription vehicles_in_;
  service::AirspaceSubscription tracks_in_;
  bus::Writer<Plot>* plot_writer_ = nullptr;
  bool have_state_ = false;
  bool placed_;                                     // the backend gave a position once
  std::string not_placed_why_ = "no position yet";  // until then, why not
  std::string not_placed_logged_;                   // the last NotPlacedDetail logged
  guidance::TickResult result_;
  VehicleState state_;
  VehicleMode last_mode_ = VehicleMode::kIdle;
  bool first_ = true;
};

}  // namespace

VehicleAgentApp::VehicleAgentApp(AgentOptions options, std::shared_ptr<spdlog::logger> logger)
    : options_(std::move(options)), log_(std::move(logger)) {}

int VehicleAgentApp::Run() {
  const guidance::AgentSettings& settings = options_.settings;
  std::unique_ptr<VehicleBackend> backend;
  const MavlinkBackend* mavlink = nullptr;
  if (options_.mavlink) {
    Result<std::unique_ptr<MavlinkBackend>> started =
        MavlinkBackend::Start(*options_.mavlink, log_);
    if (!started) {
      log_->error("backend MAVLINK: {}", started.error().message);
      return 1;
    }
    mavlink = started.value().get();
    backend = std::move(started).value();
  } else {
    backend = std::make_unique<SimulatedBackend>(options_.initial, settings.vehicle.gain_l,
                                                 WallClockNowNs());
  }
  service::Runtime runtime(options_.domain_id, settings.id, service_kind::kAgent, log_);
  AgentLoop loop(options_, std::move(backend), mavlink, runtime);
  log_->info(
      "vehicle {}: backend {}, start {}, route of {} waypoint(s), control {} Hz, "
      "state {} Hz{}, v_m {} m/s, l {} 1/s, r_s {} m, r_a {} m{}",
      settings.id, loop.backend_name(),
      options_.mavlink ? std::string("where the autopilot is")
                       : fmt::format("({:.1f}, {:.1f}) m", options_.initial.position.x(),
                                     options_.initial.position.y()),
      options_.route.size(), options_.control_rate_hz, options_.state_rate_hz,
      options_.tick_on_track
          ? fmt::format(" and on track arrivals (at most every {} s)", options_.min_step_interval_s)
          : std::string(),
      settings.vehicle.max_speed_mps, settings.vehicle.gain_l, settings.vehicle.safety_radius_m,
      settings.vehicle.avoidance_radius_m, settings.avoidance_enabled ? "" : ", AVOIDANCE OFF");
  if (options_.sectors) {
    log_->info("sectors of {} m: tracks and vehicle states within {} m of the vehicle",
               options_.sectors->side_m, options_.sectors->reach_m);
  }

  service::LoopHandlers handlers =
      service::HandlersOf(loop, service::PeriodNs(options_.control_rate_hz));
  // A step for a track stands for the periodic one: the control period bounds
  // the time between steps instead of adding steps beside them.
  handlers.min_data_interval_ns = SecondsToNs(options_.min_step_interval_s);
  handlers.data_tick_restarts_period = true;
  handlers.receive_in_listener = options_.receive_in_listener;
  runtime.Run(handlers);
  return 0;
}

}  // namespace wellclear::agent
