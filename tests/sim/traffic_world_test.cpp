// The live traffic world steps its obstacles with the Simulator's code:
// advance with the held velocity, then aim at the new instant.
#include "wellclear/sim/traffic_world.hpp"

#include <gtest/gtest.h>
#include <optional>
#include <string>
#include <vector>

namespace wellclear::sim {
namespace {

constexpr std::int64_t kStepNs = 100'000'000;  // 0.1 s

std::vector<ObstacleSpec> Specs() {
  ObstacleSpec drift;
  drift.id = "drift";
  drift.radius_m = 5;
  drift.position = Vec2(0, 0);
  drift.velocity = Vec2(2, 0);
  ObstacleSpec chaser;
  chaser.id = "chaser";
  chaser.radius_m = 10;
  chaser.motion = MotionKind::kChase;
  chaser.position = Vec2(0, 100);
  chaser.speed_mps = 5;
  chaser.target_vehicle_id = "v1";
  chaser.transponder_id = "4CA2D6";
  return {drift, chaser};
}

TEST(TrafficWorld, StepsInWholePeriodsOnlyUpToTheInstant) {
  const std::vector<ObstacleSpec> specs = Specs();
  TrafficWorld world(specs, 1'000, 0.1);
  const auto none = [](const std::string&, StampNs) { return std::optional<Vec2>(); };
  // When asked for an instant short of a whole step, nothing moves
  world.AdvanceTo(1'000 + kStepNs - 1, none);
  EXPECT_EQ(world.motion_ns(), 1'000);
  // Then three whole steps
  world.AdvanceTo(1'000 + 3 * kStepNs + 5, none);
  EXPECT_EQ(world.motion_ns(), 1'000 + 3 * kStepNs);
  EXPECT_NEAR(world.states()[0].position.x(), 0.6, 1e-12);
  // A chaser without a live target holds its position
  EXPECT_EQ(world.states()[1].position, Vec2(0, 100));
  EXPECT_EQ(world.states()[1].velocity, Vec2::Zero());
}

TEST(TrafficWorld, MatchesAdvanceThenAimWithTheTargetAtEachNewInstant) {
  const std::vector<ObstacleSpec> specs = Specs();
  TrafficWorld world(specs, 0, 0.1);
  // The target vehicle flies east at 3 m/s from (50, 0)
  const auto target_at = [](StampNs t) { return Vec2(50 + 3 * NsToSeconds(t), 0); };
  const auto vehicle_at = [&](const std::string& id, StampNs t) -> std::optional<Vec2> {
    if (id != "v1") return std::nullopt;
    return target_at(t);
  };
  // Reference: the per-period order of Simulator::Step, by hand
  std::vector<ObstacleState> expected = {InitialObstacleState(specs[0], {}, -1),
                                         InitialObstacleState(specs[1], {}, -1)};
  for (int step = 1; step <= 20; ++step) {
    for (std::size_t k = 0; k < 2; ++k) AdvanceObstacle(specs[k], 0.1, expected[k]);
    AimObstacle(specs[0], expected[0].position, expected[0]);
    AimObstacle(specs[1], target_at(step * kStepNs), expected[1]);
  }
  world.AdvanceTo(20 * kStepNs, vehicle_at);
  for (std::size_t k = 0; k < 2; ++k) {
    EXPECT_EQ(world.states()[k].position, expected[k].position) << k;  // bit for bit
    EXPECT_EQ(world.states()[k].velocity, expected[k].velocity) << k;
  }
  // The chaser closed in on its target
  EXPECT_LT((world.states()[1].position - target_at(20 * kStepNs)).norm(),
            (Vec2(0, 100) - target_at(0)).norm());
}

TEST(TrafficWorld, RadarTargetsAreTheObstaclesExtrapolatedToTheScanInstant) {
  const std::vector<ObstacleSpec> specs = Specs();
  TrafficWorld world(specs, 0, 0.1);
  const std::vector<RadarTarget> targets = world.RadarTargets(50'000'000);  // half a step on
  ASSERT_EQ(targets.size(), 2U);
  EXPECT_EQ(targets[0].object_id, "drift");
  EXPECT_NEAR(targets[0].position.x(), 0.1, 1e-12);
  EXPECT_EQ(targets[1].transponder_id, "4CA2D6");
  EXPECT_EQ(targets[1].position, Vec2(0, 100));
}

}  // namespace
}  // namespace wellclear::sim
