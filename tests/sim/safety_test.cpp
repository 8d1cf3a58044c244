// Safety beyond the paper (docs/safety.md) in the simulator and the Monte
// Carlo: the overtaking scenario, the overtaking encounters, the extended law
// equal to the paper's when every extension is off, the margins' growth, and
// the tracked sensor's and the velocity obstacle's runs.
#include <cmath>
#include <gtest/gtest.h>
#include <numbers>

#include "scenario_runs.hpp"

#include "wellclear/avoidance/functions.hpp"
#include "wellclear/guidance/world.hpp"
#include "wellclear/sim/batch.hpp"
#include "wellclear/sim/encounter.hpp"

namespace wellclear::sim {
namespace {

// The shipped scenario: with the extension the vehicle passes the slower
// obstacle and arrives; with the paper's law it trails it to the end.
TEST(OvertakingScenario, ArrivesWithTheExtensionAndTrailsWithout) {
  const Result<config::LoadedScenario> loaded =
      config::LoadScenarioFile(ScenarioPath("overtaking"));
  ASSERT_TRUE(loaded) << loaded.error().message;
  Scenario scenario = loaded.value().scenario;
  ASSERT_EQ(scenario.vehicles.size(), 1U);
  ASSERT_GT(scenario.vehicles[0].law.overtaking_gain, 0.0);
  const double r_s = scenario.vehicles[0].params.safety_radius_m;

  const Summary extended = sim::Run(scenario);
  ASSERT_EQ(extended.vehicles.size(), 1U);
  EXPECT_TRUE(extended.vehicles[0].arrived);
  ASSERT_TRUE(extended.vehicles[0].min_obstacle_clearance_m);
  EXPECT_GT(*extended.vehicles[0].min_obstacle_clearance_m, r_s);
  EXPECT_EQ(extended.conflicts, 0);

  scenario.vehicles[0].law.overtaking_gain = 0.0;
  const Summary paper = sim::Run(scenario);
  EXPECT_FALSE(paper.vehicles[0].arrived);
  EXPECT_GT(paper.vehicles[0].final_waypoint_distance_m, 30.0);
  EXPECT_GT(*paper.vehicles[0].min_obstacle_clearance_m, r_s);
  EXPECT_EQ(paper.conflicts, 0);
}

TEST(GenerateOvertaking, OneSlowerObstacleAheadGoingTheSameWay) {
  for (std::uint64_t i = 0; i < 300; ++i) {
    const Encounter e = GenerateOvertaking(4, i);
    EXPECT_EQ(e.kind, EncounterKind::kOvertaking);
    ASSERT_EQ(e.obstacles.size(), 1U);
    const avoidance::MovingObstacle& o = e.obstacles[0];
    const double v_m = e.vehicle.max_speed_mps;
    EXPECT_GE(o.velocity.norm(), 0.3 * v_m - 1e-9);
    EXPECT_LE(o.velocity.norm(), 0.7 * v_m + 1e-9);
    EXPECT_LE(std::abs(std::atan2(o.velocity.y(), o.velocity.x())), 20.0 * std::numbers::pi / 180);
    const double r_a = e.vehicle.avoidance_radius_m;
    EXPECT_GE(o.position.x(), 2.0 * r_a + o.radius_m - 1e-9);
    EXPECT_LE(o.position.x(), 6.0 * r_a + o.radius_m + 1e-9);
    EXPECT_LE(std::abs(o.position.y()), 0.25 * r_a + 1e-9);
    const double l = e.vehicle.gain_l;
    const Vec2 xi = avoidance::FilteredPosition(e.start.position, e.start.velocity, l);
    EXPECT_GT((xi - avoidance::FilteredPosition(o.position, o.velocity, l)).norm(),
              r_a + o.radius_m);
    EXPECT_EQ(GenerateOvertaking(4, i).obstacles[0].position, o.position);
  }
  // Not the crossing encounter of the same index.
  EXPECT_NE(GenerateOvertaking(4, 0).obstacles[0].position,
            GenerateEncounter(4, 0).obstacles[0].position);
}

void ExpectSame(const EncounterOutcome& a, const EncounterOutcome& b, std::uint64_t i) {
  EXPECT_EQ(a.min_filtered_clearance_m, b.min_filtered_clearance_m) << "encounter " << i;
  EXPECT_EQ(a.min_true_clearance_m, b.min_true_clearance_m) << "encounter " << i;
  EXPECT_EQ(a.path_length_m, b.path_length_m) << "encounter " << i;
  EXPECT_EQ(a.arrival_time_s, b.arrival_time_s) << "encounter " << i;
}

// With every extension off the extended law is the paper's, bit for bit,
// on a noisy picture and on a tracked one.
TEST(ExtendedLaw, IsThePapersWithEveryExtensionOff) {
  EncounterSettings noisy;
  noisy.perception.noise_sigma_m = 1.0;
  noisy.perception.latency_s = 0.1;
  EncounterSettings tracked;
  tracked.perception.tracked = true;
  for (const EncounterSettings* settings : {&noisy, &tracked}) {
    for (std::uint64_t i = 0; i < 6; ++i) {
      const Encounter e = GenerateEncounter(9, i);
      ExpectSame(RunEncounter(e, LawKind::kPaper, *settings),
                 RunEncounter(e, LawKind::kExtended, *settings), i);
    }
  }
}

// Overtaking encounters: the extension arrives in time at least as often as
// the paper's law, without a collision; and on the route's line itself, where
// the paper's law trails, it arrives in time and the paper's law does not.
TEST(ExtendedLaw, OvertakesWhereThePapersLawTrails) {
  EncounterSettings settings;
  settings.extensions.overtaking_gain = 0.5;
  auto timely = [](const EncounterOutcome& o) {
    return o.arrived && o.arrival_time_s <= 2.0 * o.straight_time_s;
  };
  int paper_timely = 0, extended_timely = 0;
  for (std::uint64_t i = 0; i < 40; ++i) {
    const Encounter e = GenerateOvertaking(2, i);
    paper_timely += timely(RunEncounter(e, LawKind::kPaper, settings)) ? 1 : 0;
    const EncounterOutcome extended = RunEncounter(e, LawKind::kExtended, settings);
    extended_timely += timely(extended) ? 1 : 0;
    EXPECT_FALSE(extended.collision) << "encounter " << i;
  }
  EXPECT_GE(extended_timely, paper_timely);

  // The shipped scenario's vehicle; the obstacle 2.5 r_a + r_k ahead, on the
  // line, at 0.3 v_m; 30 s of cruise beyond it (trailing it takes 100 s).
  Encounter aligned = GenerateOvertaking(2, 0);
  aligned.vehicle = {6.0, 5.0, 5.0, 12.0};
  const double v_m = aligned.vehicle.max_speed_mps;
  aligned.start = {Vec2::Zero(), Vec2(v_m, 0.0)};
  aligned.obstacles[0] = {Vec2(2.5 * 12.0 + 4.0, 0.0), Vec2(0.3 * v_m, 0.0), 4.0};
  aligned.waypoint = Vec2(34.0 + 30.0 * v_m, 0.0);
  aligned.time_limit_s = 2.0 * aligned.waypoint.x() / v_m + 20.0;
  const EncounterOutcome paper = RunEncounter(aligned, LawKind::kPaper, settings);
  const EncounterOutcome extended = RunEncounter(aligned, LawKind::kExtended, settings);
  EXPECT_FALSE(timely(paper));
  EXPECT_TRUE(timely(extended));
  EXPECT_FALSE(extended.loss_of_separation);
}

// The tracked sensor and the velocity obstacle fly the encounters
// deterministically (the batch's results do not depend on threads).
TEST(RunBatch, TrackedAndEveryLawAreTheSameOnOneAndTwoThreads) {
  BatchSettings settings;
  settings.encounters = 4;
  settings.seed = 3;
  settings.encounter.perception.tracked = true;
  settings.encounter.extensions = {1.0, 0.1, 2.0, 5.0, 10.0, 1.0, 0.5};
  settings.threads = 1;
  const std::vector<EncounterResult> one = RunBatch(settings);
  settings.threads = 2;
  const std::vector<EncounterResult> two = RunBatch(settings);
  for (std::size_t i = 0; i < one.size(); ++i) {
    for (const LawKind law : kLawKinds) ExpectSame(one[i].of(law), two[i].of(law), i);
    // Every law flew: a path was flown.
    for (const LawKind law : kLawKinds) EXPECT_GT(one[i].of(law).path_length_m, 0.0);
  }
  const std::vector<GroupFigures> groups = Summarise(one, settings.laws);
  EXPECT_EQ(groups[0].of(LawKind::kVelocityObstacle).arrival.trials, 4U);
}

TEST(RunBatch, OvertakingBatchHasOneGroup) {
  BatchSettings settings;
  settings.encounters = 2;
  settings.kind = EncounterKind::kOvertaking;
  settings.laws = {LawKind::kPaper, LawKind::kExtended};
  const std::vector<EncounterResult> results = RunBatch(settings);
  const std::vector<GroupFigures> groups = Summarise(results, settings.laws);
  ASSERT_EQ(groups.size(), 1U);
  EXPECT_EQ(groups[0].group, "all");
  ASSERT_EQ(groups[0].laws.size(), 2U);
  EXPECT_THROW(static_cast<void>(groups[0].of(LawKind::kTraditional)), std::invalid_argument);
}

// The uncertainty margin grows with σ and the latency margin with ‖v_k‖.
TEST(Margins, GrowWithSigmaAndSpeed) {
  guidance::WorldOptions options;
  options.combine_parallel_obstacles = false;
  options.uncertainty_kappa = 2.0;
  options.latency_margin_s = 0.2;
  guidance::World world;
  world.Begin(0, options);
  double last = 0.0;
  for (double sigma : {0.0, 0.5, 1.0, 2.0, 4.0}) {
    const std::size_t k =
        world.AddObstacle({Vec2::Zero(), Vec2(3.0, 4.0), 5.0, 0, sigma * sigma * Mat2::Identity()});
    const double r = world.obstacles()[k].radius_m;
    EXPECT_NEAR(r, 5.0 + 2.0 * sigma + 0.2 * 5.0, 1e-12);
    EXPECT_GT(r, last);
    last = r;
  }
  last = 0.0;
  for (double speed : {0.0, 1.0, 5.0, 20.0}) {
    const std::size_t k = world.AddObstacle({Vec2::Zero(), Vec2(speed, 0.0), 5.0});
    EXPECT_NEAR(world.obstacles()[k].radius_m, 5.0 + 0.2 * speed, 1e-12);
    EXPECT_GE(world.obstacles()[k].radius_m, last);
    last = world.obstacles()[k].radius_m;
  }
}

}  // namespace
}  // namespace wellclear::sim
