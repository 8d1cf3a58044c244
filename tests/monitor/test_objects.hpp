#pragma once

// Bus messages as the monitor's and the agent's (tests/guidance) tests and
// the monitor benchmark build them: a vehicle state with the paper's law
// parameters and a confirmed track, every other field left at its default.

#include <string>
#include <utility>

#include "wellclear/core/messages.hpp"

namespace wellclear::fixtures {

/// A vehicle at `p` moving at `v`, stamped `stamp`, with the paper's l 5,
/// r_s 5 m and r_a 7.5 m (v_m 0 and mode IDLE unless the caller sets them).
inline VehicleState MakeVehicleState(std::string id, Vec2 p, Vec2 v, StampNs stamp) {
  VehicleState s;
  s.vehicle_id = std::move(id);
  s.stamp_ns = stamp;
  s.position = p;
  s.velocity = v;
  s.gain_l = 5;
  s.safety_radius_m = 5;
  s.avoidance_radius_m = 7.5;
  return s;
}

/// A CONFIRMED radar track of radius `radius_m` at `p` moving at `v`.
inline Track MakeConfirmedTrack(std::string id, Vec2 p, Vec2 v, StampNs stamp, double radius_m) {
  Track t;
  t.track_id = std::move(id);
  t.stamp_ns = stamp;
  t.position = p;
  t.velocity = v;
  t.radius_m = radius_m;
  t.status = TrackStatus::kConfirmed;
  return t;
}

}  // namespace wellclear::fixtures
