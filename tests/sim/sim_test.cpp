// libs/sim: obstacle motion, waypoint sequencing, conflict counting and the
// summary's definitions, on small scenarios whose answers are known.
#include <cmath>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <vector>

#include "wellclear/sim/obstacle_motion.hpp"
#include "wellclear/sim/simulator.hpp"

namespace wellclear::sim {
namespace {

using ::testing::HasSubstr;

VehicleSpec Vehicle(std::string id, Vec2 position, std::vector<Vec2> waypoints, double v_m = 10.0) {
  VehicleSpec v;
  v.id = std::move(id);
  v.position = position;
  v.waypoints = std::move(waypoints);
  v.params = {v_m, 5.0, 5.0, 7.5};
  return v;
}

Scenario Base(double duration_s) {
  Scenario s;
  s.name = "test";
  s.duration_s = duration_s;
  return s;
}

std::vector<Snapshot> RunAll(const Scenario& s, Summary* summary = nullptr) {
  std::vector<Snapshot> out;
  const Summary sum = Run(s, [&](const Snapshot& snap) { out.push_back(snap); });
  if (summary != nullptr) *summary = sum;
  return out;
}

TEST(ObstacleMotion, ConstantVelocityMovesInAStraightLine) {
  ObstacleSpec spec;
  spec.radius_m = 1.0;
  spec.position = Vec2(1.0, 2.0);
  spec.velocity = Vec2(-3.0, 4.0);
  ObstacleState state = InitialObstacleState(spec, {}, -1);
  for (int i = 0; i < 250; ++i) {
    AdvanceObstacle(spec, 0.01, state);
    AimObstacle(spec, Vec2::Zero(), state);
  }
  EXPECT_NEAR((state.position - Vec2(1.0 - 7.5, 2.0 + 10.0)).norm(), 0.0, 1e-9);
  EXPECT_EQ(state.velocity, Vec2(-3.0, 4.0));
}

TEST(ObstacleMotion, PathTurnsAtWaypointsWithinAStepAndStopsAtTheLast) {
  ObstacleSpec spec;
  spec.motion = MotionKind::kPath;
  spec.position = Vec2(0.0, 0.0);
  spec.path = {Vec2(10.0, 0.0), Vec2(10.0, 10.0)};
  spec.speed_mps = 4.0;
  ObstacleState state = InitialObstacleState(spec, {}, -1);
  EXPECT_EQ(state.velocity, Vec2(4.0, 0.0));
  AdvanceObstacle(spec, 3.0, state);  // 12 m: 10 east, then 2 north
  EXPECT_NEAR((state.position - Vec2(10.0, 2.0)).norm(), 0.0, 1e-12);
  AimObstacle(spec, Vec2::Zero(), state);
  EXPECT_NEAR((state.velocity - Vec2(0.0, 4.0)).norm(), 0.0, 1e-12);
  AdvanceObstacle(spec, 5.0, state);  // would be 20 m more: stops at the end
  EXPECT_EQ(state.position, Vec2(10.0, 10.0));
  EXPECT_TRUE(state.stopped);
  AimObstacle(spec, Vec2::Zero(), state);
  EXPECT_EQ(state.velocity, Vec2::Zero());
}

TEST(ObstacleMotion, LoopingPathStartsOverAtTheFirstWaypoint) {
  ObstacleSpec spec;
  spec.motion = MotionKind::kPath;
  spec.position = Vec2(0.0, 0.0);
  spec.path = {Vec2(10.0, 0.0), Vec2(10.0, 10.0), Vec2(0.0, 0.0)};
  spec.speed_mps = 1.0;
  spec.loop = true;
  ObstacleState state = InitialObstacleState(spec, {}, -1);
  // One lap is 10 + 10 + √200 m; after a lap and 5 m it is halfway along the
  // first leg again.
  const double lap = 20.0 + std::sqrt(200.0);
  for (int i = 0; i < 1000; ++i) AdvanceObstacle(spec, (lap + 5.0) / 1000.0, state);
  EXPECT_NEAR((state.position - Vec2(5.0, 0.0)).norm(), 0.0, 1e-9);
  EXPECT_FALSE(state.stopped);
}

TEST(ObstacleMotion, ChaseHeadsForTheTargetsCurrentPosition) {
  ObstacleSpec spec;
  spec.motion = MotionKind::kChase;
  spec.position = Vec2(0.0, 0.0);
  spec.speed_mps = 5.0;
  const std::vector<Vec2> vehicles = {Vec2(300.0, 400.0)};
  ObstacleState state = InitialObstacleState(spec, vehicles, 0);
  EXPECT_NEAR((state.velocity - Vec2(3.0, 4.0)).norm(), 0.0, 1e-12);
  AimObstacle(spec, Vec2(0.0, -100.0), state);  // the target moved
  EXPECT_NEAR((state.velocity - Vec2(0.0, -5.0)).norm(), 0.0, 1e-12);
}

TEST(Simulator, ChaseObstacleClosesOnAFarVehicleAtItsSpeed) {
  Scenario s = Base(2.0);
  s.vehicles.push_back(Vehicle("uav", Vec2(1000.0, 0.0), {Vec2(1000.0, 0.0)}));
  ObstacleSpec chaser;
  chaser.id = "hawk";
  chaser.radius_m = 1.0;
  chaser.motion = MotionKind::kChase;
  chaser.target_vehicle_id = "uav";
  chaser.speed_mps = 7.0;
  s.obstacles.push_back(chaser);
  const std::vector<Snapshot> samples = RunAll(s);
  EXPECT_NEAR(samples.back().obstacles[0].position.x(), 14.0, 1e-9);
}

TEST(Simulator, PassesWaypointsInOrderAndHoldsTheLast) {
  Scenario s = Base(40.0);
  s.vehicles.push_back(
      Vehicle("uav", Vec2(0.0, 0.0), {Vec2(50.0, 0.0), Vec2(50.0, 50.0), Vec2(0.0, 50.0)}));
  Summary summary;
  const std::vector<Snapshot> samples = RunAll(s, &summary);
  int previous = 0;
  for (const Snapshot& snap : samples) {
    const VehicleSample& v = snap.vehicles[0];
    EXPECT_GE(v.waypoint_index, previous);
    EXPECT_LE(v.waypoint_index, previous + 1);
    previous = v.waypoint_index;
  }
  EXPECT_EQ(samples.back().vehicles[0].waypoint_index, 2);
  EXPECT_EQ(samples.back().vehicles[0].mode, VehicleMode::kArrived);
  // It turned the corners: its path passed near (50, 0) and (50, 50).
  double near_first = 1e9, near_second = 1e9;
  for (const Snapshot& snap : samples) {
    near_first = std::min(near_first, (snap.vehicles[0].position - Vec2(50.0, 0.0)).norm());
    near_second = std::min(near_second, (snap.vehicles[0].position - Vec2(50.0, 50.0)).norm());
  }
  EXPECT_LT(near_first, 5.0);
  EXPECT_LT(near_second, 5.0);
  ASSERT_TRUE(summary.vehicles[0].arrived);
  EXPECT_LT(summary.vehicles[0].final_waypoint_distance_m, 1e-3);
  EXPECT_FALSE(summary.vehicles[0].min_obstacle_clearance_m.has_value());
  EXPECT_FALSE(summary.vehicles[0].min_vehicle_separation_m.has_value());
}

TEST(Simulator, ArrivalTimeIsTheFirstInstantAfterWhichItStaysWithinTolerance) {
  Scenario s = Base(20.0);
  s.output_period_s = s.control_period_s;  // every instant
  s.vehicles.push_back(Vehicle("uav", Vec2(0.0, 0.0), {Vec2(30.0, 0.0)}));
  Summary summary;
  const std::vector<Snapshot> samples = RunAll(s, &summary);
  ASSERT_TRUE(summary.vehicles[0].arrival_time_s.has_value());
  const double t_arrive = *summary.vehicles[0].arrival_time_s;
  for (const Snapshot& snap : samples) {
    const double d = (snap.vehicles[0].position - Vec2(30.0, 0.0)).norm();
    if (snap.time_s >= t_arrive - 1e-9) {
      EXPECT_LE(d, 1.0) << "t = " << snap.time_s;
    }
    if (std::abs(snap.time_s - (t_arrive - 0.01)) < 1e-9) {
      EXPECT_GT(d, 1.0);
    }
  }
}

// Two vehicles that do not avoid each other: B's ξ moves at exactly v_m east
// (ξ' = v_c, paper eq. 6) past A hovering at the origin, 3 m off its line.
// The conflict ‖ξ_A − ξ_B‖ ≤ 10 m lasts while |−100 + 10 t| ≤ √91, so it ends
// at t = 10 + √91/10 — and B coming back makes a second one.
TEST(Simulator, CountsEachMaximalConflictIntervalPerPair) {
  Scenario s = Base(40.0);
  s.vehicles_avoid_each_other = false;
  s.vehicles.push_back(Vehicle("a", Vec2(0.0, 0.0), {Vec2(0.0, 0.0)}));
  VehicleSpec b = Vehicle("b", Vec2(-100.0, 3.0), {Vec2(100.0, 3.0)});
  b.velocity = Vec2(10.0, 0.0);  // already at v_m: ξ = p + v/l starts at (−100, 3)
  b.position = Vec2(-102.0, 3.0);
  s.vehicles.push_back(b);
  Summary one;
  RunAll(s, &one);
  EXPECT_EQ(one.conflicts, 1);
  ASSERT_TRUE(one.last_conflict_end_s.has_value());
  EXPECT_NEAR(*one.last_conflict_end_s, 10.0 + std::sqrt(91.0) / 10.0, 0.011);
  EXPECT_NEAR(*one.vehicles[0].min_vehicle_separation_m, 3.0, 0.06);

  s.vehicles[1].waypoints.push_back(Vec2(-100.0, 3.0));  // and back again
  Summary two;
  RunAll(s, &two);
  EXPECT_EQ(two.conflicts, 2);
  EXPECT_GT(*two.last_conflict_end_s, 25.0);
}

TEST(Simulator, ObstacleConflictsAndClearancesUseRealObstacles) {
  // A static obstacle right on the path: the vehicle goes round it, and the
  // clearance stays above r_s, filtered and true.
  Scenario s = Base(30.0);
  s.vehicles.push_back(Vehicle("uav", Vec2(-40.0, 0.2), {Vec2(40.0, 0.2)}, 6.0));
  ObstacleSpec rock;
  rock.id = "rock";
  rock.radius_m = 5.0;
  rock.position = Vec2(0.0, 0.0);
  s.obstacles.push_back(rock);
  Summary summary;
  RunAll(s, &summary);
  EXPECT_TRUE(summary.vehicles[0].arrived);
  EXPECT_GT(*summary.vehicles[0].min_obstacle_clearance_m, 5.0);
  EXPECT_GT(*summary.vehicles[0].min_obstacle_clearance_true_m, 4.0);
  EXPECT_EQ(summary.conflicts, 0);
}

TEST(Simulator, IsDeterministic) {
  Scenario s = Base(20.0);
  for (int i = 0; i < 6; ++i) {
    const double a = i * 3.14159 / 3.0;
    s.vehicles.push_back(Vehicle("v" + std::to_string(i), 60.0 * Vec2(std::cos(a), std::sin(a)),
                                 {-60.0 * Vec2(std::cos(a), std::sin(a))}, 5.0 + i));
  }
  const Summary first = sim::Run(s);
  const Summary second = sim::Run(s);
  ASSERT_EQ(first.vehicles.size(), second.vehicles.size());
  for (std::size_t i = 0; i < first.vehicles.size(); ++i) {
    EXPECT_EQ(first.vehicles[i].path_length_m, second.vehicles[i].path_length_m);
    EXPECT_EQ(first.vehicles[i].min_vehicle_separation_m,
              second.vehicles[i].min_vehicle_separation_m);
  }
}

TEST(Simulator, RefusesAScenarioWithErrors) {
  Scenario s = Base(10.0);
  s.vehicles.push_back(Vehicle("uav", Vec2(0.0, 0.0), {Vec2(1.0, 0.0)}));
  s.vehicles[0].params.gain_l = 0.0;
  EXPECT_THROW(Simulator{s}, std::invalid_argument);
}

std::vector<std::string> Messages(const std::vector<Finding>& findings,
                                  Finding::Severity severity) {
  std::vector<std::string> out;
  for (const Finding& f : findings) {
    if (f.severity == severity) out.push_back(FieldPathString(f.path) + ": " + f.message);
  }
  return out;
}

TEST(CheckScenario, ReportsEachProblemWithItsField) {
  Scenario s = Base(0.0);
  s.vehicles.push_back(Vehicle("uav", Vec2(0.0, 0.0), {}));
  s.vehicles[0].params.max_speed_mps = 0.0;
  s.vehicles.push_back(Vehicle("uav", Vec2(0.0, 0.0), {Vec2(1.0, 1.0)}));
  s.vehicles[1].law.gamma = 0.5;
  ObstacleSpec o;
  o.id = "hawk";
  o.motion = MotionKind::kChase;
  o.target_vehicle_id = "nobody";
  s.obstacles.push_back(o);
  const auto errors = Messages(CheckScenario(s), Finding::Severity::kError);
  EXPECT_THAT(errors, ::testing::Contains(HasSubstr("duration_s: duration_s = 0: missing")));
  EXPECT_THAT(errors, ::testing::Contains(HasSubstr("vehicles[0].max_speed_mps: vehicle 'uav'")));
  EXPECT_THAT(errors, ::testing::Contains(
                          HasSubstr("vehicles[0].waypoints: vehicle 'uav': waypoints: missing")));
  EXPECT_THAT(errors, ::testing::Contains(HasSubstr("vehicles[1].id: id 'uav': used twice")));
  EXPECT_THAT(errors,
              ::testing::Contains(HasSubstr("vehicles[1].law.gamma: vehicle 'uav': gamma = 0.5")));
  EXPECT_THAT(errors, ::testing::Contains(HasSubstr("obstacles[0].radius_m")));
  EXPECT_THAT(errors, ::testing::Contains(HasSubstr("obstacles[0].chase.speed_mps")));
  EXPECT_THAT(errors, ::testing::Contains(HasSubstr("'nobody': no such vehicle")));
  s.obstacles[0].transponder_id = "4ca2z1";
  s.obstacles[0].callsign = "eik123";
  const auto more = Messages(CheckScenario(s), Finding::Severity::kError);
  EXPECT_THAT(more, ::testing::Contains(HasSubstr("obstacles[0].transponder_id")));
  EXPECT_THAT(more, ::testing::Contains(HasSubstr("obstacles[0].callsign")));
}

TEST(CheckScenario, WaypointNearAStaticObstacleIsAnErrorStartInConflictAWarning) {
  Scenario s = Base(10.0);
  s.vehicles.push_back(Vehicle("uav", Vec2(0.0, 0.0), {Vec2(100.0, 0.0), Vec2(200.0, 0.0)}));
  ObstacleSpec rock;
  rock.id = "rock";
  rock.radius_m = 10.0;
  rock.position = Vec2(110.0, 5.0);  // 11.2 m from waypoint 0 < r_a + r_o = 17.5
  s.obstacles.push_back(rock);
  ObstacleSpec bird;
  bird.id = "bird";
  bird.radius_m = 1.0;
  bird.position = Vec2(3.0, 0.0);
  bird.velocity = Vec2(0.0, 1.0);
  s.obstacles.push_back(bird);
  const std::vector<Finding> findings = CheckScenario(s);
  EXPECT_THAT(
      Messages(findings, Finding::Severity::kError),
      ::testing::ElementsAre(HasSubstr("vehicles[0].waypoints[0]: vehicle 'uav': waypoint 0 is")));
  EXPECT_THAT(Messages(findings, Finding::Severity::kWarning),
              ::testing::Contains(HasSubstr("starts in conflict with obstacle 'bird'")));
  // A moving obstacle near a waypoint is no error: it will move on.
  s.obstacles[0].velocity = Vec2(1.0, 0.0);
  EXPECT_TRUE(Messages(CheckScenario(s), Finding::Severity::kError).empty());
}

}  // namespace
}  // namespace wellclear::sim
