// Issue 22's contract for an altitude nobody reported: unknown altitude =
// at every altitude. A vehicle whose agent sends no altitude (a VehicleState
// whose four appended fields — altitude_m, vertical_speed_mps and both half
// heights — all read 0, as a writer older than the issue sends it) is,
// for the monitor, at every altitude: judged against manned traffic by a
// manned profile it is alerted whatever the aircraft's height, and its
// alerts say vertical distance −1. The sim's vehicles always have an
// altitude, and the agents' law takes such a vehicle as a volume unbounded
// vertically (tests/guidance/agent_core_test.cpp), so the monitor is where
// it was decided. (The monitor's own tests live in tests/monitor; this one
// sits here with the other issue 22 checks of the contract across programs.)
#include <gtest/gtest.h>
#include <optional>
#include <string>
#include <vector>

#include "wellclear/monitor/monitor.hpp"

namespace wellclear::monitor {
namespace {

constexpr StampNs kT0 = 1'800'000'000'000'000'000;
constexpr double kFt = 0.3048;

VehicleState Vehicle(std::optional<double> altitude_m) {
  VehicleState s;
  s.vehicle_id = "uav1";
  s.stamp_ns = kT0;
  s.gain_l = 5;
  s.safety_radius_m = 5;
  s.avoidance_radius_m = 7.5;
  s.max_speed_mps = 6;
  s.mode = VehicleMode::kEnRoute;
  if (altitude_m) {
    s.altitude_m = *altitude_m;
    s.safety_half_height_m = 10;
    s.avoidance_half_height_m = 20;
  }
  return s;
}

Track Aircraft(double altitude_m) {
  Track t;
  t.track_id = "ac";
  t.stamp_ns = kT0;
  t.position = Vec2(300, 0);
  t.radius_m = 10;
  t.status = TrackStatus::kConfirmed;
  t.has_altitude = true;
  t.altitude_m = altitude_m;
  t.category = ObjectCategory::kMannedAircraft;
  return t;
}

ConflictAlert OneAlert(WellClearProfile profile, const VehicleState& v, const Track& t) {
  MonitorConfig config;
  config.manned_profile = profile;
  Monitor m(config);
  m.OnVehicleState(v);
  m.OnTrack(t);
  m.Evaluate(kT0);
  const std::vector<Encounter> active = m.ActiveEncounters();
  return active.empty() ? ConflictAlert{} : active.front().alert;
}

TEST(UnknownAltitude, AVehicleThatSendsNoAltitudeIsAtEveryAltitudeForMannedProfiles) {
  // A manned aircraft 300 m away (inside ASTM F3442's 2000 ft) and 500 ft
  // up: clear of a vehicle that says it is at 30 m with half heights...
  const double high = 30 + 500 * kFt;
  EXPECT_EQ(OneAlert(WellClearProfile::kAstmF3442, Vehicle(30.0), Aircraft(high)).level,
            AlertLevel::kClear);
  // ... but a loss of well clear for a vehicle that says nothing of its
  // altitude, at 500 ft as at 5000 ft, with the vertical distance unknown.
  for (const double z : {high, 5000 * kFt}) {
    const ConflictAlert a =
        OneAlert(WellClearProfile::kAstmF3442, Vehicle(std::nullopt), Aircraft(z));
    EXPECT_EQ(a.level, AlertLevel::kConflict) << "aircraft at " << z << " m";
    EXPECT_EQ(a.profile, WellClearProfile::kAstmF3442);
    EXPECT_EQ(a.vertical_distance_m, -1.0);
  }
  // DO-365B too, with an aircraft 1000 ft above the layer (beyond the
  // preventive 700 ft): 300 m is inside DMOD 4000 ft, so for a vehicle of
  // unknown altitude the well clear is lost now.
  const double higher = 30 + 1000 * kFt;
  EXPECT_EQ(OneAlert(WellClearProfile::kDo365b, Vehicle(std::nullopt), Aircraft(higher)).level,
            AlertLevel::kConflict);
  EXPECT_EQ(OneAlert(WellClearProfile::kDo365b, Vehicle(30.0), Aircraft(higher)).level,
            AlertLevel::kClear);
}

TEST(UnknownAltitude, TheNumberZeroAloneIsAnAltitude) {
  // A vehicle at altitude 0 that sends a half height (or climbs) says it
  // knows its altitude: judged at 0 m.
  VehicleState at_zero = Vehicle(0.0);
  EXPECT_EQ(OneAlert(WellClearProfile::kAstmF3442, at_zero, Aircraft(500 * kFt)).level,
            AlertLevel::kClear);
  VehicleState climbing = Vehicle(std::nullopt);
  climbing.vertical_speed_mps = 1.0;
  EXPECT_EQ(OneAlert(WellClearProfile::kAstmF3442, climbing, Aircraft(500 * kFt)).level,
            AlertLevel::kClear);
}

}  // namespace
}  // namespace wellclear::monitor
