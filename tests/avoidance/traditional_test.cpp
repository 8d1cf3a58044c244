// The traditional barrier V = k2/(‖p − p_k‖ − R) of the paper's Introduction.
#include "wellclear/avoidance/traditional.hpp"

#include <cmath>
#include <gtest/gtest.h>
#include <limits>
#include <stdexcept>
#include <vector>

namespace wellclear::avoidance {
namespace {

// The paper's head-on vehicle (§V-A): v_m = 6 m/s, l = 5, r_s = 5 m, r_a = 7.5 m.
const VehicleParams kVehicle{6.0, 5.0, 5.0, 7.5};
const LawParams kLaw{};
constexpr double kObstacleRadius = 10.0;

BarrierRange Range() { return BarrierRangeFor(kVehicle, kLaw, kObstacleRadius); }  // R = 16, 17.5

TEST(TraditionalBarrier, IsZeroOutsideTheAvoidanceAreaSingularAtRAndNegativeInside) {
  const BarrierRange range = Range();
  EXPECT_EQ(TraditionalBarrier(range.outer_m, range, kLaw), 0.0);
  EXPECT_EQ(TraditionalBarrier(range.outer_m + 5.0, range, kLaw), 0.0);
  EXPECT_EQ(TraditionalBarrier(range.inner_m, range, kLaw),
            std::numeric_limits<double>::infinity());
  // Inside the separation distance σ = 1, so V = k2/(d − R) < 0.
  EXPECT_DOUBLE_EQ(TraditionalBarrier(range.inner_m - 4.0, range, kLaw), -0.25);
  EXPECT_GT(TraditionalBarrier(range.inner_m + 0.5, range, kLaw), 0.0);
}

TEST(TraditionalRepulsionGain, IsMinusTheBarrierSlopeOverDistance) {
  const BarrierRange range = Range();
  for (double d : {2.0, 8.0, 15.0, 16.2, 16.8, 17.4}) {
    const double h = 1e-6;
    const double slope =
        (TraditionalBarrier(d + h, range, kLaw) - TraditionalBarrier(d - h, range, kLaw)) /
        (2.0 * h);
    EXPECT_NEAR(TraditionalRepulsionGain(d, range, kLaw), -slope / d,
                1e-5 * std::abs(slope / d) + 1e-9)
        << "d = " << d;
    EXPECT_GE(TraditionalRepulsionGain(d, range, kLaw), 0.0);
  }
  EXPECT_EQ(TraditionalRepulsionGain(range.outer_m, range, kLaw), 0.0);
  EXPECT_TRUE(std::isfinite(TraditionalRepulsionGain(range.inner_m, range, kLaw)));
}

TEST(TraditionalRepulsionGain, FallsOffDeepInsideUnlikeThePaperBarrier) {
  // Given a vehicle 8 m inside R, the traditional push a·d = k2/(d − R)² is
  // 1/64 m/s, while the paper's is k2/(ε d²) (Remark 5): 26 v_m.
  const BarrierRange range = Range();
  const double d = range.inner_m - 8.0;
  EXPECT_NEAR(TraditionalRepulsionGain(d, range, kLaw) * d, 1.0 / 64.0, 1e-12);
  EXPECT_NEAR(RepulsionGain(d, range, kLaw) * d, 1.0 / (kLaw.epsilon * d * d), 1e-6);  // 156 m/s
}

TEST(ComputeTraditionalCommand, AttractsOnTheActualPositionWithNoObstacleNear) {
  CommandResult out;
  const std::vector<Circle> far{{Vec2(0.0, 100.0), kObstacleRadius}};
  ComputeTraditionalCommand(Vec2(0.0, 0.0), Vec2(3.0, 4.0), far, kVehicle, kLaw, out);
  EXPECT_NEAR(out.command.x(), 3.0, 1e-12);  // k1 (p_wp − p), below v_m
  EXPECT_NEAR(out.command.y(), 4.0, 1e-12);
  EXPECT_EQ(out.active_count, 0);
  EXPECT_NEAR(out.nearest_clearance_m, 90.0, 1e-12);
}

TEST(ComputeTraditionalCommand, PushesOutAtFullSpeedNearRButFliesThroughDeepInside) {
  // The waypoint lies beyond the obstacle, along +x.
  const Vec2 waypoint(100.0, 0.0);
  CommandResult out;
  // Just outside R: the singular term dominates and the command is v_m away.
  std::vector<Circle> obstacle{{Vec2(16.05, 0.0), kObstacleRadius}};
  ComputeTraditionalCommand(Vec2::Zero(), waypoint, obstacle, kVehicle, kLaw, out);
  EXPECT_NEAR(out.command.norm(), kVehicle.max_speed_mps, 1e-9);
  EXPECT_LT(out.command.x(), 0.0);
  EXPECT_EQ(out.active_count, 1);
  // 8 m inside R the attraction wins: the command goes on towards the obstacle.
  obstacle[0].centre = Vec2(8.0, 0.0);
  ComputeTraditionalCommand(Vec2::Zero(), waypoint, obstacle, kVehicle, kLaw, out);
  EXPECT_GT(out.command.x(), 0.9 * kVehicle.max_speed_mps);
  // The paper's law, given the same circle as its filtered obstacle, flees.
  const std::vector<FilteredObstacle> filtered{{Vec2(8.0, 0.0), kObstacleRadius}};
  const CommandResult paper = ComputeCommand(Vec2::Zero(), waypoint, filtered, kVehicle, kLaw);
  EXPECT_LT(paper.command.x(), -0.99 * kVehicle.max_speed_mps);
}

TEST(ComputeTraditionalCommand, RejectsParametersTheLawRejects) {
  CommandResult out;
  VehicleParams bad = kVehicle;
  bad.avoidance_radius_m = 5.5;  // below γ r_s = 6
  EXPECT_THROW(ComputeTraditionalCommand(Vec2::Zero(), Vec2::UnitX(), {}, bad, kLaw, out),
               std::invalid_argument);
}

}  // namespace
}  // namespace wellclear::avoidance
