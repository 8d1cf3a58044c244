#include "vehicle_agent_app.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <utility>
#include <vector>

#include "backend.hpp"

#include "wellclear/bus/participant.hpp"
#include "wellclear/bus/reader.hpp"
#include "wellclear/bus/status.hpp"
#include "wellclear/bus/waitset.hpp"
#include "wellclear/bus/writer.hpp"

namespace wellclear::agent {
namespace {

std::chrono::nanoseconds Period(double rate_hz) {
  return std::chrono::nanoseconds(static_cast<std::int64_t>(std::llround(1e9 / rate_hz)));
}

// VehicleState.source_stamp_ns: the newest source stamp of the obstacles a
// tick used (vehicles carry none).
StampNs NewestSourceStamp(const std::vector<ObstacleInUse>& obstacles) {
  StampNs newest = 0;
  for (const ObstacleInUse& o : obstacles) newest = std::max(newest, o.source_stamp_ns);
  return newest;
}

}  // namespace

VehicleAgentApp::VehicleAgentApp(AgentOptions options, std::shared_ptr<spdlog::logger> logger)
    : options_(std::move(options)), log_(std::move(logger)) {}

int VehicleAgentApp::Run() {
  const AgentSettings& settings = options_.settings;
  bus::Participant participant(static_cast<dds_domainid_t>(options_.domain_id));
  const bus::ReaderOptions reader_options{log_};
  bus::Reader<Track> tracks(participant, bus::TopicTraits<Track>::ReaderQos(), reader_options);
  bus::Reader<VehicleState> vehicles(participant, bus::TopicTraits<VehicleState>::ReaderQos(),
                                     reader_options);
  bus::Reader<Mission> missions(participant, bus::TopicTraits<Mission>::ReaderQos(),
                                reader_options);
  bus::Reader<ServiceStatus> statuses(participant, bus::TopicTraits<ServiceStatus>::ReaderQos(),
                                      reader_options);
  bus::Writer<VehicleState> state_writer(participant);
  bus::StatusPublisher status(participant, settings.id, "agent");
  status.Watch(tracks);
  status.Watch(vehicles);
  status.Watch(missions);
  status.Watch(state_writer);
  bus::WaitSet waitset(participant);
  bus::ShutdownSignals signals(waitset);
  if (options_.tick_on_track) waitset.Attach(tracks.condition());

  AgentCore core(settings);
  core.SetRoute(options_.route);
  StampNs now = WallClockNowNs();
  SimulatedBackend backend(options_.initial, settings.vehicle.gain_l, now);
  log_->info(
      "vehicle {}: backend {}, start ({:.1f}, {:.1f}) m, route of {} waypoint(s), control {} Hz, "
      "state {} Hz{}, v_m {} m/s, l {} 1/s, r_s {} m, r_a {} m{}",
      settings.id, backend.name(), options_.initial.position.x(), options_.initial.position.y(),
      options_.route.size(), options_.control_rate_hz, options_.state_rate_hz,
      options_.tick_on_track ? " and on each track arrival" : "", settings.vehicle.max_speed_mps,
      settings.vehicle.gain_l, settings.vehicle.safety_radius_m,
      settings.vehicle.avoidance_radius_m, settings.avoidance_enabled ? "" : ", AVOIDANCE OFF");

  const auto control_period = Period(options_.control_rate_hz);
  const auto state_period = Period(options_.state_rate_hz);
  const auto status_period = std::chrono::milliseconds(250);  // heartbeat well inside 1 s
  std::int64_t next_tick = MonotonicNowNs();
  std::int64_t next_state = next_tick;
  std::int64_t next_status = next_tick;
  VehicleMode last_mode = VehicleMode::kIdle;
  bool first = true;
  VehicleState state;

  auto make_state = [&](const avoidance::Kinematics& own, const TickResult& r, StampNs stamp) {
    VehicleState s;
    s.vehicle_id = settings.id;
    s.stamp_ns = stamp;
    s.position = own.position;
    s.velocity = own.velocity;
    s.command = r.command;
    s.max_speed_mps = settings.vehicle.max_speed_mps;
    s.gain_l = settings.vehicle.gain_l;
    s.safety_radius_m = settings.vehicle.safety_radius_m;
    s.avoidance_radius_m = settings.vehicle.avoidance_radius_m;
    s.mode = r.mode;
    s.waypoint_index = r.waypoint_index;
    s.nearest_obstacle_id = r.nearest_obstacle_id;
    s.nearest_clearance_m = r.nearest_clearance_m;
    s.source_stamp_ns = NewestSourceStamp(core.obstacles_in_use());
    return s;
  };

  while (!bus::ShutdownSignals::requested()) {
    const std::int64_t wait_ns = next_tick - MonotonicNowNs();
    bool tracks_arrived = false;  // a tick before it is due (tick_on_track)
    if (wait_ns > 0) {
      const Result<int> woke = waitset.Wait(std::chrono::nanoseconds(wait_ns));
      if (!woke) log_->warn("{}", woke.error().message);
      if (waitset.triggered()) break;
      tracks_arrived = woke && woke.value() > 0;
    }
    now = WallClockNowNs();
    bus::TakeAllOrWarn(missions, *log_, [&](const Mission& m) { core.OnMission(m); });
    bus::TakeAllOrWarn(statuses, *log_, [&](const ServiceStatus& s) {
      if (s.kind == kTrackerKind && s.state != ServiceState::kStopping)
        core.OnTrackerHeartbeat(now);
    });
    bus::TakeAllOrWarn(vehicles, *log_,
                       [&](const VehicleState& v) { core.OnVehicleState(v, now); });
    bus::TakeAllOrWarn(tracks, *log_, [&](const Track& t) { core.OnTrack(t, now); });

    const avoidance::Kinematics own = backend.Read(now);
    const TickResult result = core.Tick(own, now);
    backend.Command(result.command, now);
    for (const AgentEvent& e : result.events) {
      switch (e.kind) {
        case AgentEvent::Kind::kFailsafeEntered:
          log_->warn("FAILSAFE: {}; holding position, avoiding the last known obstacles", e.detail);
          break;
        case AgentEvent::Kind::kFlyingWithoutTracker:
          log_->warn("{}", e.detail);
          break;
        case AgentEvent::Kind::kMissionApplied:
          log_->info("mission applied: {}", e.detail);
          break;
        default:
          log_->info("{}", e.detail);
      }
    }
    if (first || result.mode != last_mode) {
      log_->info("mode {}", VehicleModeName(result.mode));
      last_mode = result.mode;
      first = false;
    }

    const std::int64_t mono = MonotonicNowNs();
    state = make_state(own, result, now);
    const bool state_due = mono >= next_state;
    if (state_due || tracks_arrived) {
      if (auto w = state_writer.Write(state); !w) log_->warn("{}", w.error().message);
    }
    if (state_due) {
      next_state += state_period.count();
      if (next_state < mono) next_state = mono + state_period.count();
    }
    if (mono >= next_status) {
      status.SetState(ServiceState::kRunning, std::string(VehicleModeName(result.mode)));
      status.SetCounter("obstacles_active", result.active_obstacles);
      status.SetCounter("waypoint_index", result.waypoint_index);
      if (auto w = status.Publish(now); !w) log_->warn("{}", w.error().message);
      next_status = mono + status_period.count();
    }
    if (!tracks_arrived) {
      next_tick += control_period.count();
      if (next_tick < mono - control_period.count()) next_tick = mono;  // overran: do not burst
    }
  }

  log_->info("shutting down: last state, then dispose");
  state.stamp_ns = WallClockNowNs();
  if (auto w = state_writer.Write(state); !w) log_->warn("{}", w.error().message);
  if (auto d = state_writer.Dispose(state); !d) log_->warn("{}", d.error().message);
  status.SetState(ServiceState::kStopping);
  (void)status.Publish();
  return 0;
}

}  // namespace wellclear::agent
