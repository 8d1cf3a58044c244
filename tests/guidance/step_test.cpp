// The guidance step and its World: propagation and inflation of what is
// known, combining once per r_a, the grid's view equal to every obstacle's,
// route progress and modes.
#include "wellclear/guidance/step.hpp"

#include <gtest/gtest.h>
#include <random>
#include <vector>

#include "wellclear/avoidance/functions.hpp"
#include "wellclear/guidance/world.hpp"

namespace wellclear::guidance {
namespace {

constexpr StampNs kNow = 1'800'000'000'000'000'000;

const avoidance::VehicleParams kVehicle{6.0, 5.0, 5.0, 7.5};  // v_m, l, r_s, r_a
const avoidance::LawParams kLaw{};

const avoidance::Kinematics kAtOrigin{Vec2::Zero(), Vec2::Zero()};

TEST(World, AnObstacleIsPropagatedFromItsStampToNowAndAStampAheadCountsAsNow) {
  World world;
  world.Begin(kNow, {});
  world.AddObstacle({Vec2(10.0, 0.0), Vec2(2.0, -1.0), 3.0, kNow - kNsPerSecond / 2});
  world.AddObstacle({Vec2(10.0, 0.0), Vec2(2.0, -1.0), 3.0, kNow + kNsPerSecond});
  world.Finish({});
  ASSERT_EQ(world.obstacles().size(), 2u);
  EXPECT_EQ(world.obstacles()[0].position, Vec2(11.0, -0.5));
  EXPECT_EQ(world.obstacles()[1].position, Vec2(10.0, 0.0));
  EXPECT_EQ(world.obstacles()[0].radius_m, 3.0);
}

TEST(World, MarginsInflateTheRadiusByKappaSigmaAndByAgeWhenAsked) {
  WorldOptions options;
  options.uncertainty_kappa = 2.0;
  options.radius_growth_mps = 1.5;
  World world;
  world.Begin(kNow, options);
  Mat2 covariance;
  covariance << 9.0, 0.0, 0.0, 4.0;  // σ = 3 m along the worse axis
  world.AddObstacle({Vec2::Zero(), Vec2::Zero(), 1.0, kNow - 2 * kNsPerSecond, covariance});
  world.Finish({});
  EXPECT_DOUBLE_EQ(world.obstacles()[0].radius_m, 1.0 + 2.0 * 3.0 + 1.5 * 2.0);
}

TEST(World, AVehicleSitsAtItsOwnFilteredPosition) {
  World world;
  world.Begin(kNow, {});
  world.AddVehicle({Vec2(5.0, 5.0), Vec2(4.0, 0.0), 2.0, 6.0, kNow});
  world.Finish({});
  EXPECT_EQ(world.vehicles()[0].filtered_position, Vec2(7.0, 5.0));
  EXPECT_EQ(world.max_vehicle_radius_m(), 6.0);
}

// Two obstacles of r_k = 2 m moving in parallel 16 m apart: one group for
// r_a = 7.5 m (16 < 2 r_a + r_i + r_j = 19), two for r_a = 2 m (16 ≥ 8).
std::vector<KnownObstacle> ParallelPair() {
  return {{Vec2(40.0, -8.0), Vec2(-3.0, 0.0), 2.0, kNow},
          {Vec2(40.0, 8.0), Vec2(-3.0, 0.2), 2.0, kNow}};
}

TEST(World, CombinesOncePerAvoidanceRadiusAndSaysHowManyMembers) {
  World world;
  world.Begin(kNow, {});
  for (const KnownObstacle& o : ParallelPair()) world.AddObstacle(o);
  const std::vector<ReaderView> radii{{7.5}, {2.0}, {7.5}};
  world.Finish({radii});
  const ObstacleSet& wide = world.ForAvoidanceRadius(7.5);
  ASSERT_EQ(wide.obstacles.size(), 1u);
  EXPECT_EQ(wide.members(0), 2);
  EXPECT_NEAR(wide.obstacles[0].radius_m, 10.0, 1e-9);  // 16/2 + 2
  const ObstacleSet& narrow = world.ForAvoidanceRadius(2.0);
  EXPECT_EQ(narrow.obstacles.size(), 2u);
  EXPECT_THROW((void)world.ForAvoidanceRadius(3.0), std::invalid_argument);
}

TEST(World, WithoutCombiningEveryReaderGetsTheObstaclesAsTheyAre) {
  WorldOptions options;
  options.combine_parallel_obstacles = false;
  World world;
  world.Begin(kNow, options);
  for (const KnownObstacle& o : ParallelPair()) world.AddObstacle(o);
  world.Finish({});
  EXPECT_EQ(&world.ForAvoidanceRadius(7.5), &world.plain());
  EXPECT_EQ(world.plain().members(0), 1);
}

TEST(World, AnIndexedViewNeedsItsReadersBoundsAndEveryVehiclesGain) {
  WorldOptions options;
  options.index = true;
  World world;
  world.Begin(kNow, options);
  EXPECT_THROW(world.Finish({}), std::invalid_argument);
  world.Begin(kNow, options);
  world.AddVehicle({Vec2::Zero(), Vec2::Zero(), 0.0, 5.0, kNow});
  const ReaderView view{7.5};
  EXPECT_THROW(world.Finish({std::span(&view, 1), 7.5, 5.0}), std::invalid_argument);
}

VehicleInput Flying(const avoidance::Kinematics& own, std::span<const Vec2> route,
                    std::uint32_t index = 0) {
  return {own, kVehicle, kLaw, {route, index, 1.0}};
}

TEST(Guidance, MovesOnToTheNextWaypointByTheFilteredPositionAndArrivesByTheTrueOne) {
  World world;
  world.Begin(kNow, {});
  world.Finish({});
  Guidance guidance;
  const std::vector<Vec2> route{Vec2(10.0, 0.0), Vec2(10.0, 10.0)};
  // p = (7.5, 0), v = (10, 0): ξ = (9.5, 0) is within 1 m of the first waypoint.
  const StepResult& passed = guidance.Step(world, Flying({Vec2(7.5, 0.0), Vec2(10.0, 0.0)}, route));
  EXPECT_TRUE(passed.waypoint_passed);
  EXPECT_EQ(passed.waypoint_index, 1u);
  EXPECT_EQ(passed.target, route[1]);
  EXPECT_EQ(passed.mode, VehicleMode::kEnRoute);
  // At the last waypoint with a velocity whose ξ is away from it: arrived (p).
  const StepResult& at = guidance.Step(world, Flying({Vec2(10.0, 9.5), Vec2(0.0, 0.5)}, route, 1));
  EXPECT_FALSE(at.waypoint_passed);
  EXPECT_TRUE(at.arrived);
  EXPECT_EQ(at.mode, VehicleMode::kArrived);
}

TEST(Guidance, AvoidingInterruptsTheRouteButNotAHold) {
  World world;
  world.Begin(kNow, {});
  world.AddObstacle({Vec2(10.0, 0.0), Vec2::Zero(), 2.0, kNow});
  world.Finish({std::vector<ReaderView>{{kVehicle.avoidance_radius_m}}});
  Guidance guidance;
  const std::vector<Vec2> route{Vec2(30.0, 0.0)};
  const StepResult& flying = guidance.Step(world, Flying({Vec2(2.0, 0.0), Vec2::Zero()}, route));
  EXPECT_EQ(flying.mode, VehicleMode::kAvoiding);
  EXPECT_EQ(flying.law->active_count, 1);
  EXPECT_LT(flying.command.x(), 0.0);  // pushed back, away from the obstacle
  VehicleInput holding = Flying({Vec2(2.0, 0.0), Vec2::Zero()}, route);
  holding.goal.hold_point = Vec2(2.0, 0.0);
  holding.goal.hold_mode = VehicleMode::kFailsafe;
  const StepResult& held = guidance.Step(world, holding);
  EXPECT_EQ(held.mode, VehicleMode::kFailsafe);
  EXPECT_EQ(held.target, Vec2(2.0, 0.0));
  EXPECT_EQ(held.law->active_count, 1);
  VehicleInput blind = Flying({Vec2(2.0, 0.0), Vec2::Zero()}, route);
  blind.avoid = false;
  EXPECT_EQ(guidance.Step(world, blind).mode, VehicleMode::kEnRoute);
  EXPECT_TRUE(guidance.Step(world, blind).law_obstacles.empty());
}

TEST(Guidance, AVehicleIsNotItsOwnObstacle) {
  World world;
  world.Begin(kNow, {});
  world.AddVehicle({Vec2::Zero(), Vec2::Zero(), 5.0, 5.0, kNow});
  world.AddVehicle({Vec2(9.0, 0.0), Vec2::Zero(), 5.0, 5.0, kNow});
  world.Finish({});
  Guidance guidance;
  const std::vector<Vec2> route{Vec2(0.0, 30.0)};
  VehicleInput first = Flying(kAtOrigin, route);
  first.self_index = 0;
  const StepResult& r = guidance.Step(world, first);
  ASSERT_EQ(r.law_obstacles.size(), 1u);
  EXPECT_EQ(r.law_obstacles[0].filtered_position, Vec2(9.0, 0.0));
  const Nearest n = FindNearest(world, Vec2::Zero(), kVehicle.gain_l, 0);
  EXPECT_TRUE(n.is_vehicle);
  EXPECT_EQ(n.index, 1);
  EXPECT_DOUBLE_EQ(n.clearance_m, 4.0);
}

// The grid leaves out only inactive obstacles and keeps the order: the
// command is the same, bit for bit, as with every obstacle and vehicle.
// The law on every obstacle of the reader's set and every other vehicle, in
// the World's order, nothing left out: what a step must give.
Vec2 CommandOnEverything(const World& world, const VehicleInput& in, const Vec2& target) {
  const double l = in.vehicle.gain_l;
  const ObstacleSet& set = world.ForReader({in.vehicle.avoidance_radius_m, in.band});
  std::vector<avoidance::FilteredObstacle> all;
  std::vector<Vec2> velocities;
  for (const Obstacle& o : set.obstacles) {
    all.push_back({avoidance::FilteredPosition(o.position, o.velocity, l), o.radius_m});
    velocities.push_back(o.velocity);
  }
  const auto vehicles = world.vehicles();
  for (std::size_t j = 0; j < vehicles.size(); ++j) {
    if (static_cast<int>(j) == in.self_index) continue;
    all.push_back({vehicles[j].filtered_position, vehicles[j].radius_m});
    velocities.push_back(vehicles[j].velocity);
  }
  const avoidance::Motion motion{in.own.velocity, velocities};
  const Vec2 xi = avoidance::FilteredPosition(in.own.position, in.own.velocity, l);
  return avoidance::ComputeCommand(xi, target, all, in.vehicle, in.law,
                                   in.law.extended() ? &motion : nullptr)
      .command;
}

TEST(Guidance, IndexedOrNotAWorldGivesTheCommandsOfTheLawOnEveryObstacle) {
  // The paper's law, and one with every extension (their look-ahead widens
  // what can matter).
  avoidance::LawParams extended;
  extended.closing_speed_tau_s = 1.0;
  extended.look_ahead_s = 2.0;
  extended.vo_filter_horizon_s = 3.0;
  extended.overtaking_gain = 0.5;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> pos(-300.0, 300.0), vel(-8.0, 8.0), r(0.5, 15.0);
  for (int trial = 0; trial < 10; ++trial) {
    std::vector<KnownObstacle> obstacles;
    for (int k = 0; k < 200; ++k) {
      obstacles.push_back({Vec2(pos(rng), pos(rng)), Vec2(vel(rng), vel(rng)), r(rng), kNow});
      // Every fifth moves in parallel with the one before, close to it.
      if (k % 5 == 0) {
        KnownObstacle twin = obstacles.back();
        twin.position += Vec2(6.0, 3.0);
        obstacles.push_back(twin);
      }
    }
    std::vector<avoidance::Kinematics> vehicles;
    for (int i = 0; i < 60; ++i)
      vehicles.push_back({Vec2(pos(rng), pos(rng)), Vec2(vel(rng), 0.0)});
    const std::vector<ReaderView> radii{{kVehicle.avoidance_radius_m}};
    World plain, indexed;
    for (World* w : {&plain, &indexed}) {
      WorldOptions options;
      options.index = w == &indexed;
      w->Begin(kNow, options);
      for (const KnownObstacle& o : obstacles) w->AddObstacle(o);
      for (const auto& v : vehicles) w->AddVehicle({v.position, v.velocity, 5.0, 5.0, kNow});
      w->Finish({radii, kVehicle.avoidance_radius_m, kVehicle.gain_l});
    }
    Guidance a, b;
    const std::vector<Vec2> route{Vec2(0.0, 0.0)};
    int active = 0;
    for (const avoidance::LawParams& law : {kLaw, extended}) {
      for (std::size_t i = 0; i < vehicles.size(); ++i) {
        VehicleInput in{vehicles[i], kVehicle, law, {route, 0, 1.0}};
        in.self_index = static_cast<int>(i);
        const StepResult& all = a.Step(plain, in);
        const StepResult& near = b.Step(indexed, in);
        const Vec2 expected = CommandOnEverything(plain, in, all.target);
        EXPECT_EQ(all.command, expected) << "trial " << trial << " vehicle " << i;
        EXPECT_EQ(near.command, expected) << "trial " << trial << " vehicle " << i;
        EXPECT_EQ(all.law->active_count, near.law->active_count);
        // (both leave out what cannot be active)
        EXPECT_LT(all.law_obstacles.size(), obstacles.size() + vehicles.size() - 1);
        active += all.law->active_count;
      }
    }
    EXPECT_GT(active, 0) << "the trial must have vehicles that avoid something";
  }
}

}  // namespace
}  // namespace wellclear::guidance
