#include "wellclear/guidance/agent_core.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include "wellclear/avoidance/functions.hpp"

namespace wellclear::guidance {

AgentCore::AgentCore(AgentSettings settings)
    : settings_(std::move(settings)), altitude_m_(settings_.altitude_m) {}

void AgentCore::SetAltitude(double altitude_m, double vertical_speed_mps) {
  altitude_m_ = altitude_m;
  vertical_speed_mps_ = vertical_speed_mps;
}

void AgentCore::SetRoute(std::vector<Vec2> route) {
  route_ = std::move(route);
  waypoint_index_ = 0;
  arrived_reported_ = false;
}

bool AgentCore::OnMission(const Mission& mission) {
  if (mission.vehicle_id != settings_.id) return false;
  if (has_mission_ && mission.revision == mission_revision_) return false;
  has_mission_ = true;
  mission_revision_ = mission.revision;
  speed_limit_mps_ = mission.speed_limit_mps;
  SetRoute(mission.waypoints);
  pending_events_.push_back({AgentEvent::Kind::kMissionApplied,
                             "revision " + std::to_string(mission.revision) + ", " +
                                 std::to_string(mission.waypoints.size()) + " waypoint(s)"});
  return true;
}

namespace {

// a == b, without a call to memcmp for the short ids trackers give (the
// same-order hint compares one per sample).
bool SameId(const std::string& a, const std::string& b) {
  const std::size_t n = a.size();
  if (n != b.size()) return false;
  const char* x = a.data();
  const char* y = b.data();
  for (std::size_t i = 0; i < n; ++i) {
    if (x[i] != y[i]) return false;
  }
  return true;
}

}  // namespace

std::uint32_t AgentCore::SlotFor(const std::string& track_id) {
  if (const auto it = slot_of_.find(track_id); it != slot_of_.end()) return it->second;
  std::uint32_t slot;
  if (free_slots_.empty()) {
    slot = static_cast<std::uint32_t>(slots_.size());
    slots_.emplace_back();
    in_use_current_ = false;  // the ids' strings may have moved
  } else {
    slot = free_slots_.back();
    free_slots_.pop_back();
  }
  slots_[slot].track_id = track_id;
  slots_[slot].used = true;
  slot_of_.emplace(track_id, slot);
  return slot;
}

void AgentCore::FreeSlot(std::uint32_t slot) {
  TrackSlot& s = slots_[slot];
  slot_of_.erase(s.track_id);
  s.used = false;  // no hint takes it, SlotFor gives it the next new id
  free_slots_.push_back(slot);
}

bool AgentCore::OnTrack(const Track& track, StampNs received_ns) {
  const std::size_t call = track_calls_++;
  std::uint32_t slot = 0;
  if (call < track_hints_.size() && slots_[track_hints_[call]].used &&
      SameId(slots_[track_hints_[call]].track_id, track.track_id)) {
    slot = track_hints_[call];
  } else {
    slot = SlotFor(track.track_id);
    if (call < track_hints_.size()) {
      track_hints_[call] = slot;
    } else if (call == track_hints_.size()) {
      track_hints_.push_back(slot);
    }
  }
  TrackSlot& s = slots_[slot];
  // Reuses the slot's buffer; most tracks (radar) have no id: no call then.
  if (!(s.external_id.empty() && track.external_id.empty())) s.external_id = track.external_id;
  s.deleted = track.status == TrackStatus::kDeleted;
  s.received_ns = received_ns;
  s.source_stamp_ns = track.source_stamp_ns;
  KnownObstacle& known = s.known;
  known.position = track.position;
  known.velocity = track.velocity;
  known.radius_m = track.radius_m;
  known.stamp_ns = track.stamp_ns;
  known.position_covariance = track.position_covariance;
  known.vertical =
      track.has_altitude ? VerticalExtent{track.altitude_m, 0.0} : VerticalExtent::Everywhere();
  known.vertical_speed_mps = track.has_altitude ? track.vertical_speed_mps : 0.0;
  if (!last_position_) return true;
  const double reach =
      settings_.vehicle.avoidance_radius_m + track.radius_m +
      (settings_.vehicle.max_speed_mps + track.velocity.norm()) * settings_.track_wake_look_ahead_s;
  return (track.position - *last_position_).squaredNorm() <= reach * reach;
}

void AgentCore::OnVehicleState(const VehicleState& state, StampNs received_ns) {
  cooperative_ids_[state.vehicle_id] = true;
  if (state.vehicle_id == settings_.id) return;  // its own state is not an obstacle
  vehicles_[state.vehicle_id] = {state, received_ns};
}

void AgentCore::OnTrackerHeartbeat(StampNs received_ns) {
  if (!last_tracker_heartbeat_ns_ || received_ns > *last_tracker_heartbeat_ns_) {
    last_tracker_heartbeat_ns_ = received_ns;
  }
}

bool AgentCore::SurveillanceLost(StampNs now_ns) const {
  return last_tracker_heartbeat_ns_ &&
         NsToSeconds(now_ns - *last_tracker_heartbeat_ns_) > settings_.staleness_timeout_s;
}

// The World of this tick: the tracks that are obstacles (not deleted, not
// stale, not a cooperative vehicle), then the other vehicles, propagated to
// now and inflated (FAILSAFE: by their age too).
void AgentCore::CollectObstacles(StampNs now_ns, bool failsafe, TickResult& out) {
  WorldOptions options;
  options.combine_parallel_obstacles = settings_.combine_parallel_obstacles;
  options.combine_velocity_tolerance_mps = settings_.combine_velocity_tolerance_mps;
  options.combine_with_grid = settings_.combine_with_grid;
  options.uncertainty_kappa = settings_.uncertainty_kappa;
  options.latency_margin_s = settings_.latency_margin_s;
  options.radius_growth_mps = failsafe ? settings_.failsafe_radius_growth_mps : 0.0;
  world_.Begin(now_ns, options);
  track_calls_ = 0;
  obstacle_slots_.clear();
  vehicle_ids_.clear();
  in_use_current_ = false;
  const double limit_s =
      failsafe ? settings_.failsafe_max_track_age_s : settings_.staleness_timeout_s;
  for (std::uint32_t slot = 0; slot < slots_.size(); ++slot) {
    const TrackSlot& t = slots_[slot];
    if (!t.used) continue;
    if (t.deleted || NsToSeconds(now_ns - t.received_ns) > limit_s) {
      FreeSlot(slot);
      continue;
    }
    // A track of a cooperative vehicle is that vehicle, which is avoided
    // through its own VehicleState (or is this vehicle itself).
    if (!t.external_id.empty() && cooperative_ids_.count(t.external_id) != 0) continue;
    world_.AddObstacle(t.known);
    obstacle_slots_.push_back(slot);
    out.newest_source_stamp_ns = std::max(out.newest_source_stamp_ns, t.source_stamp_ns);
  }
  for (auto it = vehicles_.begin(); it != vehicles_.end();) {
    const VehicleState& v = it->second.state;
    if (NsToSeconds(now_ns - it->second.received_ns) > settings_.staleness_timeout_s) {
      it = vehicles_.erase(it);
      continue;
    }
    ++it;
    world_.AddVehicle({v.position,
                       v.velocity,
                       v.gain_l,
                       v.safety_radius_m,
                       v.stamp_ns,
                       {v.altitude_m, HalfHeightFromBus(v.safety_half_height_m)},
                       v.vertical_speed_mps});
    vehicle_ids_.emplace_back(v.vehicle_id);
  }
  const ReaderView view{settings_.vehicle.avoidance_radius_m, band()};
  world_.Finish({std::span(&view, 1)});
}

void AgentCore::UpdateFailsafe(const Vec2& xi, StampNs now_ns, TickResult& out) {
  const bool lost = SurveillanceLost(now_ns);
  if (lost && !failsafe_) {
    failsafe_ = true;
    hold_point_ = xi;
    out.events.push_back({AgentEvent::Kind::kFailsafeEntered,
                          "no tracker heartbeat for more than " +
                              std::to_string(settings_.staleness_timeout_s) + " s"});
  } else if (!lost && failsafe_) {
    failsafe_ = false;
    hold_point_.reset();
    out.events.push_back({AgentEvent::Kind::kFailsafeCleared, "tracker heartbeat back"});
  }
  if (!last_tracker_heartbeat_ns_ && !said_no_tracker_ && !settings_.require_surveillance &&
      NsToSeconds(now_ns - *first_tick_ns_) > settings_.staleness_timeout_s) {
    said_no_tracker_ = true;
    out.events.push_back({AgentEvent::Kind::kFlyingWithoutTracker,
                          "no tracker heartbeat seen: flying on the tracks received alone"});
  }
}

// Where to go: the route, or hold where it is while IDLE or in FAILSAFE.
Goal AgentCore::ChooseGoal(const Vec2& xi) {
  Goal goal(route_, waypoint_index_, settings_.arrival_tolerance_m);
  const bool waiting_for_surveillance =
      settings_.require_surveillance && !last_tracker_heartbeat_ns_;
  if (failsafe_ || waiting_for_surveillance || route_.empty()) {
    if (!hold_point_) hold_point_ = xi;
    goal.hold_point = *hold_point_;
    goal.hold_mode = failsafe_ ? VehicleMode::kFailsafe : VehicleMode::kIdle;
  } else {
    hold_point_.reset();
  }
  return goal;
}

TickResult AgentCore::Tick(const avoidance::Kinematics& own, StampNs now_ns) {
  TickResult out;
  out.events = std::move(pending_events_);
  pending_events_.clear();
  if (!first_tick_ns_) first_tick_ns_ = now_ns;
  last_position_ = own.position;
  const avoidance::VehicleParams& vehicle = settings_.vehicle;
  const Vec2 xi = avoidance::FilteredPosition(own.position, own.velocity, vehicle.gain_l);
  UpdateFailsafe(xi, now_ns, out);
  const Goal goal = ChooseGoal(xi);
  CollectObstacles(now_ns, failsafe_, out);

  avoidance::VehicleParams limited = vehicle;
  if (speed_limit_mps_ > 0.0)
    limited.max_speed_mps = std::min(vehicle.max_speed_mps, speed_limit_mps_);
  VehicleInput input(own, limited, settings_.law, goal, -1, settings_.avoidance_enabled);
  input.band = band();
  const StepResult& step = guidance_.Step(world_, input);
  waypoint_index_ = step.waypoint_index;
  if (step.waypoint_passed) {
    out.events.push_back({AgentEvent::Kind::kWaypointPassed,
                          "waypoint " + std::to_string(waypoint_index_ - 1) + " passed"});
  }
  if (step.arrived && !arrived_reported_) {
    arrived_reported_ = true;
    out.events.push_back({AgentEvent::Kind::kArrived, "at the last waypoint"});
  }
  out.mode = step.mode;
  out.waypoint_index = waypoint_index_;
  out.command = step.command;
  out.active_obstacles = step.law->active_count;

  // Nearest real obstacle (not the combined ones), by filtered clearance.
  const Nearest nearest = FindNearest(world_, xi, vehicle.gain_l, -1, band());
  if (nearest.index >= 0) {
    const auto k = static_cast<std::size_t>(nearest.index);
    out.nearest_obstacle_id.assign(nearest.is_vehicle ? std::string_view(vehicle_ids_[k])
                                                      : slots_[obstacle_slots_[k]].track_id);
    out.nearest_clearance_m = std::isfinite(nearest.clearance_m) ? nearest.clearance_m : 0.0;
  }
  return out;
}

const std::vector<ObstacleInUse>& AgentCore::obstacles_in_use() const {
  if (in_use_current_) return in_use_;
  in_use_.clear();
  const double l = settings_.vehicle.gain_l;
  const auto obstacles = world_.obstacles();
  for (std::size_t k = 0; k < obstacles.size(); ++k) {
    const Obstacle& o = obstacles[k];
    const TrackSlot& slot = slots_[obstacle_slots_[k]];
    in_use_.push_back({slot.track_id, o.position, o.velocity,
                       avoidance::FilteredPosition(o.position, o.velocity, l), o.radius_m, false,
                       slot.source_stamp_ns});
  }
  const auto vehicles = world_.vehicles();
  for (std::size_t j = 0; j < vehicles.size(); ++j) {
    const Vehicle& v = vehicles[j];
    in_use_.push_back({vehicle_ids_[j], v.position, v.velocity,
                       v.gain_l > 0.0 ? v.filtered_position
                                      : avoidance::FilteredPosition(v.position, v.velocity, l),
                       v.radius_m, true, 0});
  }
  in_use_current_ = true;
  return in_use_;
}

}  // namespace wellclear::guidance
