#include "agent_core.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "wellclear/avoidance/functions.hpp"

namespace wellclear::agent {

double LargestEigenvalue(const Mat2& p) {
  const double mean = 0.5 * (p(0, 0) + p(1, 1));
  const double half_diff = 0.5 * (p(0, 0) - p(1, 1));
  const double off = 0.5 * (p(0, 1) + p(1, 0));
  return std::max(0.0, mean + std::sqrt(half_diff * half_diff + off * off));
}

AgentCore::AgentCore(AgentSettings settings) : settings_(std::move(settings)) {}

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

void AgentCore::OnTrack(const Track& track, StampNs received_ns) {
  TrackEntry& entry = tracks_[track.track_id];
  entry.track = track;  // assignment reuses the entry's string buffers
  entry.received_ns = received_ns;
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

void AgentCore::CollectObstacles(StampNs now_ns, bool failsafe) {
  in_use_.clear();
  const double l = settings_.vehicle.gain_l;
  for (auto it = tracks_.begin(); it != tracks_.end();) {
    const Track& t = it->second.track;
    const double heard_s = NsToSeconds(now_ns - it->second.received_ns);
    const double limit_s =
        failsafe ? settings_.failsafe_max_track_age_s : settings_.staleness_timeout_s;
    if (t.status == TrackStatus::kDeleted || heard_s > limit_s) {
      it = tracks_.erase(it);
      continue;
    }
    ++it;
    // A track of a cooperative vehicle is that vehicle, which is avoided
    // through its own VehicleState (or is this vehicle itself).
    if (!t.external_id.empty() && cooperative_ids_.count(t.external_id) != 0) continue;
    // Latency compensation: propagate from the measurement time to now.
    const double age_s = std::max(0.0, NsToSeconds(now_ns - t.stamp_ns));
    ObstacleInUse o;
    o.id = t.track_id;
    o.source_stamp_ns = t.source_stamp_ns;
    o.position = t.position + t.velocity * age_s;
    o.velocity = t.velocity;
    o.radius_m = t.radius_m;
    if (settings_.uncertainty_kappa > 0.0) {
      o.radius_m +=
          settings_.uncertainty_kappa * std::sqrt(LargestEigenvalue(t.position_covariance));
    }
    if (failsafe) o.radius_m += settings_.failsafe_radius_growth_mps * age_s;
    o.filtered_position = avoidance::FilteredPosition(o.position, o.velocity, l);
    in_use_.push_back(std::move(o));
  }
  for (auto it = vehicles_.begin(); it != vehicles_.end();) {
    const VehicleState& v = it->second.state;
    if (NsToSeconds(now_ns - it->second.received_ns) > settings_.staleness_timeout_s) {
      it = vehicles_.erase(it);
      continue;
    }
    ++it;
    const double age_s = std::max(0.0, NsToSeconds(now_ns - v.stamp_ns));
    ObstacleInUse o;
    o.id = v.vehicle_id;
    o.position = v.position + v.velocity * age_s;
    o.velocity = v.velocity;
    o.radius_m = v.safety_radius_m;
    o.is_vehicle = true;
    // Another vehicle sits at ξ_j = p_j + v_j/l_j with its own l (DESIGN.md §4).
    o.filtered_position =
        avoidance::FilteredPosition(o.position, o.velocity, v.gain_l > 0.0 ? v.gain_l : l);
    in_use_.push_back(std::move(o));
  }
}

TickResult AgentCore::Tick(const avoidance::Kinematics& own, StampNs now_ns) {
  TickResult out;
  out.events = std::move(pending_events_);
  pending_events_.clear();
  if (!first_tick_ns_) first_tick_ns_ = now_ns;
  const avoidance::VehicleParams& vehicle = settings_.vehicle;
  const Vec2 xi = avoidance::FilteredPosition(own.position, own.velocity, vehicle.gain_l);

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

  // Where to go: the route, or hold where it is while IDLE or in FAILSAFE.
  const bool waiting_for_surveillance =
      settings_.require_surveillance && !last_tracker_heartbeat_ns_;
  Vec2 target;
  if (failsafe_ || waiting_for_surveillance || route_.empty()) {
    if (!hold_point_) hold_point_ = xi;
    target = *hold_point_;
    out.mode = failsafe_ ? VehicleMode::kFailsafe : VehicleMode::kIdle;
  } else {
    hold_point_.reset();
    if (waypoint_index_ + 1 < route_.size() &&
        (xi - route_[waypoint_index_]).norm() <= settings_.arrival_tolerance_m) {
      ++waypoint_index_;
      out.events.push_back({AgentEvent::Kind::kWaypointPassed,
                            "waypoint " + std::to_string(waypoint_index_ - 1) + " passed"});
    }
    target = route_[waypoint_index_];
    const bool arrived = waypoint_index_ + 1 == route_.size() &&
                         (own.position - target).norm() <= settings_.arrival_tolerance_m;
    if (arrived && !arrived_reported_) {
      arrived_reported_ = true;
      out.events.push_back({AgentEvent::Kind::kArrived, "at the last waypoint"});
    }
    out.mode = arrived ? VehicleMode::kArrived : VehicleMode::kEnRoute;
  }
  out.waypoint_index = waypoint_index_;

  CollectObstacles(now_ns, failsafe_);

  // The law's obstacles: tracks (combined when they move in parallel, with
  // this vehicle's r_a), then the other vehicles.
  law_obstacles_.clear();
  if (settings_.avoidance_enabled) {
    const double l = vehicle.gain_l;
    if (settings_.combine_parallel_obstacles) {
      moving_.clear();
      for (const ObstacleInUse& o : in_use_) {
        if (!o.is_vehicle) moving_.push_back({o.position, o.velocity, o.radius_m});
      }
      avoidance::CombineParallelObstacles(
          moving_,
          {vehicle.avoidance_radius_m, settings_.combine_velocity_tolerance_mps,
           settings_.combine_with_grid},
          combine_workspace_, combined_);
      for (const avoidance::MovingObstacle& g : combined_) {
        law_obstacles_.push_back(
            {avoidance::FilteredPosition(g.position, g.velocity, l), g.radius_m});
      }
    } else {
      for (const ObstacleInUse& o : in_use_) {
        if (!o.is_vehicle) law_obstacles_.push_back({o.filtered_position, o.radius_m});
      }
    }
    for (const ObstacleInUse& o : in_use_) {
      if (o.is_vehicle) law_obstacles_.push_back({o.filtered_position, o.radius_m});
    }
  }

  avoidance::VehicleParams limited = vehicle;
  if (speed_limit_mps_ > 0.0)
    limited.max_speed_mps = std::min(vehicle.max_speed_mps, speed_limit_mps_);
  avoidance::ComputeCommand(xi, target, law_obstacles_, limited, settings_.law, command_);
  out.command = command_.command;
  out.active_obstacles = command_.active_count;
  if (command_.active_count > 0 &&
      (out.mode == VehicleMode::kEnRoute || out.mode == VehicleMode::kArrived)) {
    out.mode = VehicleMode::kAvoiding;
  }

  // Nearest real obstacle (not the combined ones), by filtered clearance.
  double nearest = std::numeric_limits<double>::infinity();
  for (const ObstacleInUse& o : in_use_) {
    const double clearance = (xi - o.filtered_position).norm() - o.radius_m;
    if (clearance < nearest) {
      nearest = clearance;
      out.nearest_obstacle_id.assign(o.id);
    }
  }
  out.nearest_clearance_m = std::isfinite(nearest) ? nearest : 0.0;
  return out;
}

}  // namespace wellclear::agent
