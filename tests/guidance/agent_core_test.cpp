// AgentCore: mode transitions, waypoint sequencing, which tracks are
// obstacles and how they are propagated, FAILSAFE entry and exit.
#include "wellclear/guidance/agent_core.hpp"

#include <algorithm>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <map>
#include <optional>
#include <string>

#include "../monitor/test_objects.hpp"

namespace wellclear::guidance {
namespace {

constexpr StampNs kT0 = 1'800'000'000'000'000'000;  // an epoch time, ns
constexpr StampNs kTick = 50'000'000;               // 20 Hz

AgentSettings Settings() {
  AgentSettings s;
  s.id = "uav1";
  s.vehicle = {6.0, 5.0, 5.0, 7.5};
  return s;
}

Track MakeTrack(std::string id, Vec2 p, Vec2 v, StampNs stamp, double radius = 10.0) {
  return fixtures::MakeConfirmedTrack(std::move(id), p, v, stamp, radius);
}

// Another vehicle with the paper's l and r_s (its r_a is not an agent's concern).
VehicleState MakeVehicle(std::string id, Vec2 p, Vec2 v, StampNs stamp) {
  VehicleState s = fixtures::MakeVehicleState(std::move(id), p, v, stamp);
  s.max_speed_mps = 6.0;
  return s;
}

bool HasEvent(const TickResult& r, AgentEvent::Kind kind) {
  return std::any_of(r.events.begin(), r.events.end(),
                     [&](const AgentEvent& e) { return e.kind == kind; });
}

const avoidance::Kinematics kAtOrigin{Vec2::Zero(), Vec2::Zero()};

TEST(AgentCore, WithoutARouteItIsIdleAndHolds) {
  AgentCore core(Settings());
  const TickResult r = core.Tick(kAtOrigin, kT0);
  EXPECT_EQ(r.mode, VehicleMode::kIdle);
  EXPECT_EQ(r.command, Vec2::Zero());
}

TEST(AgentCore, FliesTheRouteWaypointByWaypointAndArrives) {
  AgentCore core(Settings());
  core.SetRoute({Vec2(20.0, 0.0), Vec2(20.0, 20.0)});
  // The vehicle holds each command over the tick (the model of DESIGN.md §4).
  avoidance::Kinematics vehicle = kAtOrigin;
  std::vector<std::uint32_t> indices;
  bool passed = false, arrived = false;
  TickResult r;
  for (StampNs t = kT0; t < kT0 + 20 * kNsPerSecond; t += kTick) {
    r = core.Tick(vehicle, t);
    vehicle = avoidance::StepExact(vehicle, r.command, 5.0, NsToSeconds(kTick));
    passed = passed || HasEvent(r, AgentEvent::Kind::kWaypointPassed);
    arrived = arrived || HasEvent(r, AgentEvent::Kind::kArrived);
    if (indices.empty() || indices.back() != r.waypoint_index) indices.push_back(r.waypoint_index);
  }
  EXPECT_EQ(indices, (std::vector<std::uint32_t>{0, 1}));
  EXPECT_TRUE(passed);
  EXPECT_TRUE(arrived);
  EXPECT_EQ(r.mode, VehicleMode::kArrived);
  EXPECT_LT((vehicle.position - Vec2(20.0, 20.0)).norm(), 1.0);
}

TEST(AgentCore, AMissionReplacesTheRouteOnceperRevision) {
  AgentCore core(Settings());
  core.SetRoute({Vec2(100.0, 0.0)});
  Mission m;
  m.vehicle_id = "uav1";
  m.waypoints = {Vec2(0.0, 50.0), Vec2(0.0, 80.0)};
  m.revision = 3;
  EXPECT_TRUE(core.OnMission(m));
  EXPECT_EQ(core.route(), m.waypoints);
  EXPECT_FALSE(core.OnMission(m));  // the same revision again (transient local)
  Mission other = m;
  other.vehicle_id = "uav2";
  other.revision = 4;
  EXPECT_FALSE(core.OnMission(other));  // not ours
  const TickResult r = core.Tick(kAtOrigin, kT0);
  EXPECT_TRUE(HasEvent(r, AgentEvent::Kind::kMissionApplied));
  EXPECT_GT(r.command.y(), 5.9);  // heading north, to the new route
  EXPECT_EQ(core.mission_revision(), 3u);
}

TEST(AgentCore, MissionSpeedLimitCapsTheCommand) {
  AgentCore core(Settings());
  Mission m;
  m.vehicle_id = "uav1";
  m.waypoints = {Vec2(100.0, 0.0)};
  m.speed_limit_mps = 2.0;
  m.revision = 1;
  core.OnMission(m);
  EXPECT_NEAR(core.Tick(kAtOrigin, kT0).command.norm(), 2.0, 1e-12);
}

TEST(AgentCore, TracksArePropagatedFromTheirStampToNow) {
  AgentCore core(Settings());
  core.SetRoute({Vec2(100.0, 0.0)});
  // Measured 0.4 s ago at (50, 0) moving (−5, 0): now at (48, 0).
  core.OnTrack(MakeTrack("t1", Vec2(50.0, 0.0), Vec2(-5.0, 0.0), kT0 - 400'000'000), kT0);
  core.Tick(kAtOrigin, kT0);
  ASSERT_EQ(core.obstacles_in_use().size(), 1u);
  const ObstacleInUse& o = core.obstacles_in_use()[0];
  EXPECT_NEAR((o.position - Vec2(48.0, 0.0)).norm(), 0.0, 1e-9);
  EXPECT_NEAR((o.filtered_position - Vec2(47.0, 0.0)).norm(), 0.0, 1e-9);  // ξ_k = p_k + v_k/l
}

TEST(AgentCore, ObstaclesInUseCarryTheirTracksSourceStamp) {
  AgentCore core(Settings());
  core.SetRoute({Vec2(100.0, 0.0)});
  Track t = MakeTrack("t1", Vec2(50.0, 0.0), Vec2::Zero(), kT0 - 100'000'000);
  t.source_stamp_ns = kT0 - 120'000'000;  // the plot, before the track's predicted stamp
  core.OnTrack(t, kT0);
  core.Tick(kAtOrigin, kT0);
  ASSERT_EQ(core.obstacles_in_use().size(), 1u);
  EXPECT_EQ(core.obstacles_in_use()[0].source_stamp_ns, kT0 - 120'000'000);
}

// The ids of the last tick's obstacles.
std::vector<std::string> IdsInUse(const AgentCore& core) {
  std::vector<std::string> ids;
  for (const ObstacleInUse& o : core.obstacles_in_use()) ids.emplace_back(o.id);
  return ids;
}

TEST(AgentCore, SkipsDeletedStaleAndCooperativeTracksAndItself) {
  AgentCore core(Settings());
  core.SetRoute({Vec2(100.0, 0.0)});
  Track deleted = MakeTrack("gone", Vec2(30.0, 0.0), Vec2::Zero(), kT0);
  deleted.status = TrackStatus::kDeleted;
  core.OnTrack(deleted, kT0);
  core.OnTrack(MakeTrack("old", Vec2(30.0, 5.0), Vec2::Zero(), kT0 - 3 * kNsPerSecond),
               kT0 - 2 * kNsPerSecond);  // heard 2 s ago > 1 s staleness
  Track peer = MakeTrack("t-peer", Vec2(40.0, 0.0), Vec2::Zero(), kT0);
  peer.external_id = "uav2";
  core.OnTrack(peer, kT0);
  Track self = MakeTrack("t-self", Vec2(0.0, 0.0), Vec2::Zero(), kT0);
  self.external_id = "uav1";
  core.OnTrack(self, kT0);
  core.OnTrack(MakeTrack("bird", Vec2(60.0, 0.0), Vec2::Zero(), kT0), kT0);
  core.OnVehicleState(MakeVehicle("uav2", Vec2(40.0, 0.0), Vec2::Zero(), kT0), kT0);
  core.OnVehicleState(MakeVehicle("uav1", Vec2(0.0, 0.0), Vec2::Zero(), kT0), kT0);  // own echo
  core.Tick(kAtOrigin, kT0);
  EXPECT_THAT(IdsInUse(core), ::testing::UnorderedElementsAre("bird", "uav2"));
}

// A track's identity is the newest sample's: one that loses it, or a new
// track in the slot of one that had it, is an obstacle again.
TEST(AgentCore, ATracksIdentityIsItsNewestSamples) {
  AgentCore core(Settings());
  core.SetRoute({Vec2(100.0, 0.0)});
  core.OnVehicleState(MakeVehicle("uav2", Vec2(40.0, 0.0), Vec2::Zero(), kT0), kT0);
  Track peer = MakeTrack("t-1", Vec2(40.0, 0.0), Vec2::Zero(), kT0);
  peer.external_id = "uav2";
  core.OnTrack(peer, kT0);
  core.Tick(kAtOrigin, kT0);
  EXPECT_THAT(IdsInUse(core), ::testing::UnorderedElementsAre("uav2"));  // the track is uav2

  core.OnVehicleState(MakeVehicle("uav2", Vec2(40.0, 0.0), Vec2::Zero(), kT0 + kTick), kT0 + kTick);
  peer.external_id.clear();  // the tracker no longer says it is uav2
  peer.stamp_ns = kT0 + kTick;
  core.OnTrack(peer, kT0 + kTick);
  core.Tick(kAtOrigin, kT0 + kTick);
  EXPECT_THAT(IdsInUse(core), ::testing::UnorderedElementsAre("t-1", "uav2"));

  // t-1 goes with uav2's id; t-2, without one, takes its slot.
  const StampNs t = kT0 + 2 * kTick;
  core.OnVehicleState(MakeVehicle("uav2", Vec2(40.0, 0.0), Vec2::Zero(), t), t);
  peer.external_id = "uav2";
  peer.stamp_ns = t;
  core.OnTrack(peer, t);
  core.Tick(kAtOrigin, t);
  peer.status = TrackStatus::kDeleted;
  core.OnTrack(peer, t + kTick);
  core.OnVehicleState(MakeVehicle("uav2", Vec2(40.0, 0.0), Vec2::Zero(), t + kTick), t + kTick);
  core.Tick(kAtOrigin, t + kTick);  // frees t-1's slot
  core.OnTrack(MakeTrack("t-2", Vec2(60.0, 0.0), Vec2::Zero(), t + 2 * kTick), t + 2 * kTick);
  core.OnVehicleState(MakeVehicle("uav2", Vec2(40.0, 0.0), Vec2::Zero(), t + 2 * kTick),
                      t + 2 * kTick);
  core.Tick(kAtOrigin, t + 2 * kTick);
  EXPECT_THAT(IdsInUse(core), ::testing::UnorderedElementsAre("t-2", "uav2"));
}

// The obstacles of a tick as id → position.
std::map<std::string, Vec2> InUse(const AgentCore& core) {
  std::map<std::string, Vec2> out;
  for (const ObstacleInUse& o : core.obstacles_in_use()) out.emplace(std::string(o.id), o.position);
  return out;
}

TEST(AgentCore, TheTrackTableFollowsTracksThatComeGoAndComeBackInAnyOrder) {
  AgentCore core(Settings());
  core.SetRoute({Vec2(100.0, 0.0)});
  using Positions = std::map<std::string, Vec2>;
  // Feeds tracks at rest on the x axis (stamped kT0: no propagation, x is
  // what the tick sees) in the order given, then ticks.
  auto tick = [&](StampNs now, std::initializer_list<std::pair<const char*, double>> tracks) {
    for (const auto& [id, x] : tracks)
      core.OnTrack(MakeTrack(id, Vec2(x, 0.0), Vec2::Zero(), kT0), now);
    return core.Tick(kAtOrigin, now);
  };
  // Given three tracks in one order, a tick, then the same in another order
  // with new positions (the n-th call no longer names the n-th track)
  tick(kT0, {{"a", 10.0}, {"b", 10.0}, {"c", 10.0}});
  tick(kT0 + kTick, {{"c", 33.0}, {"a", 31.0}, {"b", 32.0}});
  // Then each id has its own new state
  EXPECT_EQ(InUse(core),
            (Positions{{"a", Vec2(31.0, 0.0)}, {"b", Vec2(32.0, 0.0)}, {"c", Vec2(33.0, 0.0)}}));
  // When b goes stale and is dropped and c is deleted, only a is left
  const StampNs later = kT0 + 2 * kNsPerSecond;
  Track deleted = MakeTrack("c", Vec2(43.0, 0.0), Vec2::Zero(), kT0);
  deleted.status = TrackStatus::kDeleted;
  core.OnTrack(deleted, later);
  tick(later, {{"a", 41.0}});
  EXPECT_EQ(InUse(core), (Positions{{"a", Vec2(41.0, 0.0)}}));
  // and two new tracks take the freed places
  tick(later + kTick, {{"d", 54.0}, {"a", 51.0}, {"e", 55.0}});
  EXPECT_EQ(InUse(core),
            (Positions{{"a", Vec2(51.0, 0.0)}, {"d", Vec2(54.0, 0.0)}, {"e", Vec2(55.0, 0.0)}}));
  // And a deleted id that comes back is a track again
  const TickResult r = tick(later + 2 * kTick, {{"c", 63.0}, {"a", 61.0}});
  EXPECT_EQ(InUse(core).at("c"), Vec2(63.0, 0.0));
  EXPECT_EQ(InUse(core).size(), 4u);      // a, c and d, e (heard 0.1 s ago)
  EXPECT_EQ(r.nearest_obstacle_id, "d");  // at rest, r_k alike: the nearest position
}

TEST(AgentCore, VehiclesAreObstaclesAtTheirFilteredPositionWithTheirSafetyRadius) {
  AgentCore core(Settings());
  core.SetRoute({Vec2(100.0, 0.0)});
  VehicleState other = MakeVehicle("uav2", Vec2(10.0, 0.0), Vec2(0.0, 5.0), kT0 - 200'000'000);
  other.gain_l = 2.0;
  other.safety_radius_m = 7.0;
  core.OnVehicleState(other, kT0);
  core.Tick(kAtOrigin, kT0);
  ASSERT_EQ(core.obstacles_in_use().size(), 1u);
  const ObstacleInUse& o = core.obstacles_in_use()[0];
  EXPECT_TRUE(o.is_vehicle);
  EXPECT_DOUBLE_EQ(o.radius_m, 7.0);
  // p propagated 0.2 s: (10, 1); ξ_j = p_j + v_j/l_j = (10, 1 + 2.5).
  EXPECT_NEAR((o.filtered_position - Vec2(10.0, 3.5)).norm(), 0.0, 1e-9);
}

TEST(AgentCore, UncertaintyInflatesTheRadiusByKappaSigma) {
  AgentSettings s = Settings();
  s.uncertainty_kappa = 2.0;
  AgentCore core(s);
  core.SetRoute({Vec2(100.0, 0.0)});
  Track t = MakeTrack("t", Vec2(50.0, 0.0), Vec2::Zero(), kT0, 3.0);
  t.position_covariance << 9.0, 0.0, 0.0, 4.0;  // σ_max = 3 m
  core.OnTrack(t, kT0);
  core.Tick(kAtOrigin, kT0);
  EXPECT_DOUBLE_EQ(core.obstacles_in_use()[0].radius_m, 3.0 + 2.0 * 3.0);
  Mat2 rotated;
  rotated << 5.0, 2.0, 2.0, 2.0;  // eigenvalues 6 and 1
  EXPECT_NEAR(LargestEigenvalue(rotated), 6.0, 1e-12);
}

TEST(AgentCore, AvoidsAnObstacleOnItsWayAndSaysSo) {
  AgentCore core(Settings());
  core.SetRoute({Vec2(100.0, 0.0)});
  core.OnTrack(MakeTrack("rock", Vec2(12.0, 0.5), Vec2::Zero(), kT0), kT0);
  const TickResult r = core.Tick(kAtOrigin, kT0);
  EXPECT_EQ(r.mode, VehicleMode::kAvoiding);
  EXPECT_EQ(r.active_obstacles, 1);
  EXPECT_EQ(r.nearest_obstacle_id, "rock");
  EXPECT_NEAR(r.nearest_clearance_m, std::hypot(12.0, 0.5) - 10.0, 1e-9);
}

TEST(AgentCore, AvoidanceOffIgnoresObstacles) {
  AgentSettings s = Settings();
  s.avoidance_enabled = false;
  AgentCore core(s);
  core.SetRoute({Vec2(100.0, 0.0)});
  core.OnTrack(MakeTrack("rock", Vec2(12.0, 0.5), Vec2::Zero(), kT0), kT0);
  const TickResult r = core.Tick(kAtOrigin, kT0);
  EXPECT_EQ(r.mode, VehicleMode::kEnRoute);
  EXPECT_NEAR((r.command - Vec2(6.0, 0.0)).norm(), 0.0, 1e-12);
  EXPECT_EQ(r.nearest_obstacle_id, "rock");  // still reported
}

TEST(AgentCore, ParallelTracksAreCombined) {
  // Two geese 20 m apart flying together, r = 10 m each: for the law one
  // obstacle of radius 20 centred between them. From ξ = (0, 2) the combined
  // ξ_c = (0, 30 − 8/5) is 26.4 m away, inside r_a + 20 = 27.5; each goose
  // alone is 28.2 m away, outside r_a + 10 = 17.5.
  auto run = [](bool combine) {
    AgentSettings s = Settings();
    s.combine_parallel_obstacles = combine;
    AgentCore core(s);
    core.SetRoute({Vec2(0.0, 100.0)});
    core.OnTrack(MakeTrack("g1", Vec2(-10.0, 30.0), Vec2(0.0, -8.0), kT0, 10.0), kT0);
    core.OnTrack(MakeTrack("g2", Vec2(10.0, 30.0), Vec2(0.0, -8.0), kT0, 10.0), kT0);
    return core.Tick({Vec2(0.0, 2.0), Vec2::Zero()}, kT0);
  };
  EXPECT_EQ(run(true).active_obstacles, 1);
  EXPECT_EQ(run(false).active_obstacles, 0);
  EXPECT_EQ(run(true).nearest_obstacle_id.substr(0, 1), "g");  // a real track, not the group
}

// FAILSAFE: a tracker heartbeat seen and then missing longer than the
// staleness timeout.
TEST(AgentCore, FailsafeWhenTheTrackerHeartbeatStopsAndBackWhenItReturns) {
  AgentCore core(Settings());
  core.SetRoute({Vec2(100.0, 0.0)});
  core.OnTrackerHeartbeat(kT0);
  core.OnTrack(MakeTrack("bird", Vec2(50.0, 30.0), Vec2(0.0, -1.0), kT0, 2.0), kT0);
  EXPECT_EQ(core.Tick(kAtOrigin, kT0 + 900'000'000).mode, VehicleMode::kEnRoute);
  const TickResult lost = core.Tick(kAtOrigin, kT0 + 1'050'000'000);
  EXPECT_EQ(lost.mode, VehicleMode::kFailsafe);
  EXPECT_TRUE(HasEvent(lost, AgentEvent::Kind::kFailsafeEntered));
  // It holds where it was and keeps the last known obstacle, propagated,
  // its radius grown with its age (1 m/s by default).
  EXPECT_NEAR(lost.command.norm(), 0.0, 1e-9);
  const TickResult later = core.Tick(kAtOrigin, kT0 + 5 * kNsPerSecond);
  EXPECT_EQ(later.mode, VehicleMode::kFailsafe);
  ASSERT_EQ(core.obstacles_in_use().size(), 1u);
  EXPECT_NEAR(core.obstacles_in_use()[0].radius_m, 2.0 + 5.0, 1e-9);
  EXPECT_NEAR((core.obstacles_in_use()[0].position - Vec2(50.0, 25.0)).norm(), 0.0, 1e-9);
  // Heartbeat back: route resumed.
  core.OnTrackerHeartbeat(kT0 + 6 * kNsPerSecond);
  const TickResult back = core.Tick(kAtOrigin, kT0 + 6 * kNsPerSecond + kTick);
  EXPECT_EQ(back.mode, VehicleMode::kEnRoute);
  EXPECT_TRUE(HasEvent(back, AgentEvent::Kind::kFailsafeCleared));
  EXPECT_GT(back.command.x(), 5.9);
}

TEST(AgentCore, NeverSeeingATrackerIsNotAFaultButIsSaidOnce) {
  AgentCore core(Settings());
  core.SetRoute({Vec2(100.0, 0.0)});
  int said = 0;
  for (StampNs t = kT0; t < kT0 + 5 * kNsPerSecond; t += kTick) {
    const TickResult r = core.Tick(kAtOrigin, t);
    EXPECT_EQ(r.mode, VehicleMode::kEnRoute);
    said += HasEvent(r, AgentEvent::Kind::kFlyingWithoutTracker) ? 1 : 0;
  }
  EXPECT_EQ(said, 1);
}

TEST(AgentCore, RequireSurveillanceWaitsIdleUntilATrackerIsHeard) {
  AgentSettings s = Settings();
  s.require_surveillance = true;
  AgentCore core(s);
  core.SetRoute({Vec2(100.0, 0.0)});
  EXPECT_EQ(core.Tick(kAtOrigin, kT0).mode, VehicleMode::kIdle);
  EXPECT_EQ(core.Tick(kAtOrigin, kT0 + 3 * kNsPerSecond).mode, VehicleMode::kIdle);
  core.OnTrackerHeartbeat(kT0 + 3 * kNsPerSecond);
  EXPECT_EQ(core.Tick(kAtOrigin, kT0 + 3 * kNsPerSecond + kTick).mode, VehicleMode::kEnRoute);
}

// --- issue 22: the law's set is the vertical band |z_i − z_k| ≤ h_a,i + h_k ---

// A vehicle on the layer 30 m with h_s 10 m, h_a 20 m, flying east past a
// rock on its way (as AvoidsAnObstacleOnItsWayAndSaysSo).
AgentSettings Layered() {
  AgentSettings s = Settings();
  s.altitude_m = 30.0;
  s.safety_half_height_m = 10.0;
  s.avoidance_half_height_m = 20.0;
  return s;
}

Track RockAt(std::optional<double> altitude_m, double vertical_speed_mps = 0.0) {
  Track t = MakeTrack("rock", Vec2(12.0, 0.5), Vec2::Zero(), kT0);
  if (altitude_m) {
    t.has_altitude = true;
    t.altitude_m = *altitude_m;
    t.vertical_speed_mps = vertical_speed_mps;
  }
  return t;
}

TickResult TickWith(const AgentSettings& settings, const Track& track) {
  AgentCore core(settings);
  core.SetRoute({Vec2(100.0, 0.0)});
  core.OnTrack(track, kT0);
  return core.Tick(kAtOrigin, kT0);
}

void ExpectStraight(const TickResult& r) {
  EXPECT_EQ(r.mode, VehicleMode::kEnRoute);
  EXPECT_EQ(r.active_obstacles, 0);
  EXPECT_TRUE(r.nearest_obstacle_id.empty()) << r.nearest_obstacle_id;
  EXPECT_NEAR((r.command - Vec2(6.0, 0.0)).norm(), 0.0, 1e-12);
}

void ExpectAvoided(const TickResult& r, const std::string& id) {
  EXPECT_EQ(r.mode, VehicleMode::kAvoiding);
  EXPECT_EQ(r.active_obstacles, 1);
  EXPECT_EQ(r.nearest_obstacle_id, id);
}

TEST(AgentCoreVertical, ATrackOutsideTheAvoidanceBandIsNotInTheLawNorTheNearest) {
  // 60 m above the layer: |30 − 90| = 60 > h_a + h_k = 20 + 0.
  ExpectStraight(TickWith(Layered(), RockAt(90.0)));
  // The band's edges: 20 m below and above are in it (≤), 20.5 m is not.
  ExpectAvoided(TickWith(Layered(), RockAt(10.0)), "rock");
  ExpectAvoided(TickWith(Layered(), RockAt(50.0)), "rock");
  ExpectStraight(TickWith(Layered(), RockAt(50.5)));
  // 15 m above: avoided exactly as in the plane (the same command).
  const TickResult near = TickWith(Layered(), RockAt(45.0));
  const TickResult plane = TickWith(Settings(), RockAt(std::nullopt));
  ExpectAvoided(near, "rock");
  EXPECT_EQ(near.command, plane.command);
  EXPECT_EQ(near.nearest_clearance_m, plane.nearest_clearance_m);
}

TEST(AgentCoreVertical, UnknownAltitudeOrUnboundedBandIsEveryAltitude) {
  // A track without an altitude is at every altitude: avoided by a layered vehicle.
  ExpectAvoided(TickWith(Layered(), RockAt(std::nullopt)), "rock");
  // A vehicle without half heights (the paper's plane) avoids a track 500 m up.
  ExpectAvoided(TickWith(Settings(), RockAt(530.0)), "rock");
}

TEST(AgentCoreVertical, ATracksAltitudeIsPropagatedWithItsVerticalSpeed) {
  // Stamped 2 s ago at 90 m descending at 20 m/s: at 50 m now, in the band.
  Track descending = RockAt(90.0, -20.0);
  descending.stamp_ns = kT0 - 2 * kNsPerSecond;
  descending.velocity = Vec2::Zero();
  ExpectAvoided(TickWith(Layered(), descending), "rock");
  // Climbing from 90 m: further out.
  Track climbing = RockAt(90.0, 20.0);
  climbing.stamp_ns = kT0 - 2 * kNsPerSecond;
  ExpectStraight(TickWith(Layered(), climbing));
}

TEST(AgentCoreVertical, SetAltitudeMovesTheBand) {
  AgentCore core(Layered());
  core.SetRoute({Vec2(100.0, 0.0)});
  core.OnTrack(RockAt(90.0), kT0);
  ExpectStraight(core.Tick(kAtOrigin, kT0));
  core.SetAltitude(80.0, 0.0);  // the backend reports 80 m: 10 m below the rock
  EXPECT_DOUBLE_EQ(core.altitude_m(), 80.0);
  ExpectAvoided(core.Tick(kAtOrigin, kT0 + kTick), "rock");
}

TEST(AgentCoreVertical, AnotherVehicleCountsWithItsSafetyHalfHeight) {
  // uav2 on its way; its band is h_a,1 + h_s,2 = 20 + 10 = 30 m around z_1 = 30.
  const auto tick_with_vehicle = [](double z2, double h_s2_bus) {
    AgentCore core(Layered());
    core.SetRoute({Vec2(100.0, 0.0)});
    VehicleState other = MakeVehicle("uav2", Vec2(12.0, 0.5), Vec2::Zero(), kT0);
    other.altitude_m = z2;
    other.safety_half_height_m = h_s2_bus;  // on the bus 0 = unbounded
    core.OnVehicleState(other, kT0);
    return core.Tick(kAtOrigin, kT0);
  };
  ExpectAvoided(tick_with_vehicle(60.0, 10.0), "uav2");  // |Δz| = 30 ≤ 30
  ExpectStraight(tick_with_vehicle(61.0, 10.0));         // 31 > 30
  // A vehicle that sends no altitude (altitude 0, half heights 0 on the
  // bus: unbounded) is at every altitude, even 30 m below this layer and more.
  ExpectAvoided(tick_with_vehicle(0.0, 0.0), "uav2");
  ExpectAvoided(tick_with_vehicle(500.0, 0.0), "uav2");
}

}  // namespace
}  // namespace wellclear::guidance
