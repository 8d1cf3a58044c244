#include "vehicle_agent_app.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <utility>
#include <vector>

#include "backend.hpp"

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
  AgentLoop(const AgentOptions& options, service::Runtime& runtime)
      : settings_(options.settings),
        log_(runtime.log()),
        core_(options.settings),
        backend_(options.initial, options.settings.vehicle.gain_l, WallClockNowNs()),
        state_schedule_(service::PeriodNs(options.state_rate_hz), MonotonicNowNs()) {
    core_.SetRoute(options.route);
    // Dispatch order: missions, tracker heartbeats, vehicles, then tracks.
    runtime.Subscribe<Mission>([this](const Mission& m) { core_.OnMission(m); });
    runtime.Subscribe<ServiceStatus>([this, &runtime](const ServiceStatus& s) {
      if (s.kind == kTrackerKind && s.state != ServiceState::kStopping)
        core_.OnTrackerHeartbeat(runtime.cycle().now);
    });
    runtime.Subscribe<VehicleState>(
        [this, &runtime](const VehicleState& v) { core_.OnVehicleState(v, runtime.cycle().now); });
    runtime.Subscribe<Track>(
        [this, &runtime](const Track& t) { core_.OnTrack(t, runtime.cycle().now); },
        options.tick_on_track ? service::Wake::kOnData : service::Wake::kAtTick);
    state_writer_ = &runtime.Publish<VehicleState>();
  }

  [[nodiscard]] std::string backend_name() const { return backend_.name(); }

  void Tick(const service::Cycle& cycle) {
    const avoidance::Kinematics own = backend_.Read(cycle.now);
    result_ = core_.Tick(own, cycle.now);
    backend_.Command(result_.command, cycle.now);
    LogEvents(log_, result_.events);
    if (first_ || result_.mode != last_mode_) {
      log_.info("mode {}", VehicleModeName(result_.mode));
      last_mode_ = result_.mode;
      first_ = false;
    }
    const std::int64_t mono = MonotonicNowNs();
    state_ = MakeState(own, cycle.now);
    const bool state_due = state_schedule_.Due(mono);
    if (state_due || cycle.data_woke) WriteState();
    if (state_due) state_schedule_.Advance(mono);
  }

  void FillStatus(bus::StatusPublisher& status) const {
    status.SetState(ServiceState::kRunning, std::string(VehicleModeName(result_.mode)));
    status.SetCounter("obstacles_active", result_.active_obstacles);
    status.SetCounter("waypoint_index", result_.waypoint_index);
  }

  // A last state, then the instance disposed.
  void Stop() {
    log_.info("shutting down: last state, then dispose");
    state_.stamp_ns = WallClockNowNs();
    WriteState();
    if (auto d = state_writer_->Dispose(state_); !d) log_.warn("{}", d.error().message);
  }

 private:
  void WriteState() {
    if (auto w = state_writer_->Write(state_); !w) log_.warn("{}", w.error().message);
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
    return s;
  }

  const guidance::AgentSettings& settings_;
  spdlog::logger& log_;
  guidance::AgentCore core_;
  SimulatedBackend backend_;
  service::Schedule state_schedule_;
  bus::Writer<VehicleState>* state_writer_ = nullptr;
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
  service::Runtime runtime(options_.domain_id, settings.id, "agent", log_);
  AgentLoop loop(options_, runtime);
  log_->info(
      "vehicle {}: backend {}, start ({:.1f}, {:.1f}) m, route of {} waypoint(s), control {} Hz, "
      "state {} Hz{}, v_m {} m/s, l {} 1/s, r_s {} m, r_a {} m{}",
      settings.id, loop.backend_name(), options_.initial.position.x(),
      options_.initial.position.y(), options_.route.size(), options_.control_rate_hz,
      options_.state_rate_hz, options_.tick_on_track ? " and on each track arrival" : "",
      settings.vehicle.max_speed_mps, settings.vehicle.gain_l, settings.vehicle.safety_radius_m,
      settings.vehicle.avoidance_radius_m, settings.avoidance_enabled ? "" : ", AVOIDANCE OFF");

  runtime.Run(service::HandlersOf(loop, service::PeriodNs(options_.control_rate_hz)));
  return 0;
}

}  // namespace wellclear::agent
