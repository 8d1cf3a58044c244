// Properties 6 and 7 of the foundation issue: the velocity command of paper
// eq. (20) inside the safety area (Remark 5) and with a far waypoint
// (Remark 3).
#include <cmath>
#include <gtest/gtest.h>
#include <numbers>
#include <vector>

#include "wellclear/avoidance/functions.hpp"
#include "wellclear/avoidance/law.hpp"

namespace wellclear::avoidance {
namespace {

const VehicleParams kPaperVehicle{6.0, 5.0, 5.0, 7.5};

// 6. Inside the safety area (clearance ‖ξ − ξ_k‖ − r_k < r_s) the command
//    has magnitude v_m and points away from the obstacle. The push there is
//    at least P = k2/(ε (r_s + r_k)²) and the attraction at most v_m, so the
//    command is within asin(v_m / P) of the outward direction (P > 2 v_m
//    for these radii with the default ε).
TEST(Command, InsideTheSafetyAreaFleesAtFullSpeed) {
  const LawParams law;
  for (double r_k : {0.5, 10.0, 20.0}) {
    const FilteredObstacle obstacle{Vec2(3.0, -4.0), r_k};
    const double push = law.k2 / (law.epsilon * std::pow(kPaperVehicle.safety_radius_m + r_k, 2));
    ASSERT_GT(push, 2.0 * kPaperVehicle.max_speed_mps);  // so ‖attraction − repulsion‖ ≥ v_m
    const double max_angle = std::asin(kPaperVehicle.max_speed_mps / push);
    for (double angle = 0.0; angle < 2.0 * std::numbers::pi; angle += std::numbers::pi / 36) {
      for (double clearance : {-r_k + 0.01, -0.5 * r_k, 0.0, 1.0, 2.5, 4.99}) {
        const Vec2 outward(std::cos(angle), std::sin(angle));
        const Vec2 xi = obstacle.filtered_position + (r_k + clearance) * outward;
        // Waypoints everywhere, including straight through the obstacle.
        for (const Vec2& waypoint : {Vec2(xi - 200.0 * outward), Vec2(xi + 50.0 * outward),
                                     Vec2(100.0, 100.0), Vec2(xi)}) {
          const CommandResult r =
              ComputeCommand(xi, waypoint, std::span(&obstacle, 1), kPaperVehicle, law);
          EXPECT_NEAR(r.command.norm(), kPaperVehicle.max_speed_mps, 1e-9);
          const double cos_angle = r.command.normalized().dot(outward);
          EXPECT_GE(cos_angle, std::cos(max_angle) - 1e-12)
              << "r_k " << r_k << " clearance " << clearance << " angle " << angle;
          EXPECT_EQ(r.active_count, 1);
          EXPECT_NEAR(r.nearest_clearance_m, clearance, 1e-9);
        }
      }
    }
  }
}

// 7. With the waypoint far away the attractive term never exceeds v_m
//    (Remark 3); with no obstacle in range the command is
//    −sat(k1 (ξ − p_wp), v_m).
TEST(Command, AttractionIsSaturatedAndAloneGivesTheGoToWaypointCommand) {
  LawParams law;
  for (double k1 : {0.2, 1.0, 3.0}) {
    law.k1 = k1;
    const std::vector<FilteredObstacle> far_obstacles = {
        {Vec2(500.0, 500.0), 10.0}, {Vec2(-800.0, 0.0), 40.0}, {Vec2(0.0, 1e4), 1.0}};
    for (double angle = 0.0; angle < 2.0 * std::numbers::pi; angle += std::numbers::pi / 18) {
      for (double distance : {0.0, 0.5, 3.0, 10.0, 1e3, 1e6}) {
        const Vec2 xi(1.0, -2.0);
        const Vec2 waypoint = xi + distance * Vec2(std::cos(angle), std::sin(angle));
        const CommandResult r = ComputeCommand(xi, waypoint, far_obstacles, kPaperVehicle, law);
        EXPECT_LE(r.attraction.norm(), kPaperVehicle.max_speed_mps * (1.0 + 1e-12));
        const Vec2 expected = -Sat(k1 * (xi - waypoint), kPaperVehicle.max_speed_mps);
        EXPECT_NEAR((r.command - expected).norm(), 0.0, 1e-12);
        EXPECT_EQ(r.active_count, 0);
        EXPECT_EQ(r.repulsion, Vec2::Zero());
        ASSERT_EQ(r.terms.size(), far_obstacles.size());
        for (const ObstacleTerm& term : r.terms) {
          EXPECT_FALSE(term.active);
          EXPECT_EQ(term.gain, 0.0);
        }
      }
    }
  }
}

TEST(Command, ReportsPerObstacleTermsAndTheNearest) {
  const std::vector<FilteredObstacle> obstacles = {
      {Vec2(30.0, 0.0), 10.0},  // clearance 20: outside r_a + r_k = 17.5
      {Vec2(0.0, 15.0), 3.0},   // clearance 12: outside 10.5
      {Vec2(-12.0, 0.0), 5.0},  // clearance 7: inside r_a + r_k = 12.5
  };
  const CommandResult r =
      ComputeCommand(Vec2::Zero(), Vec2(100.0, 0.0), obstacles, kPaperVehicle, LawParams{});
  ASSERT_EQ(r.terms.size(), 3u);
  EXPECT_DOUBLE_EQ(r.terms[0].distance_m, 30.0);
  EXPECT_DOUBLE_EQ(r.terms[2].clearance_m, 7.0);
  EXPECT_FALSE(r.terms[0].active);
  EXPECT_FALSE(r.terms[1].active);
  EXPECT_TRUE(r.terms[2].active);
  EXPECT_GT(r.terms[2].gain, 0.0);
  EXPECT_EQ(r.active_count, 1);
  EXPECT_EQ(r.nearest_index, 2);
  EXPECT_DOUBLE_EQ(r.nearest_clearance_m, 7.0);
  // The repulsion is the active obstacle's gain times ξ − ξ_k.
  EXPECT_NEAR((r.repulsion - r.terms[2].gain * Vec2(12.0, 0.0)).norm(), 0.0, 1e-12);
}

TEST(Command, ReusedResultIsOverwrittenNotAppended) {
  CommandResult out;
  const std::vector<FilteredObstacle> three(3, {Vec2(5.0, 0.0), 1.0});
  ComputeCommand(Vec2::Zero(), Vec2(10.0, 0.0), three, kPaperVehicle, {}, out);
  EXPECT_EQ(out.terms.size(), 3u);
  ComputeCommand(Vec2::Zero(), Vec2(10.0, 0.0), {}, kPaperVehicle, {}, out);
  EXPECT_TRUE(out.terms.empty());
  EXPECT_EQ(out.active_count, 0);
  EXPECT_EQ(out.nearest_index, -1);
}

}  // namespace
}  // namespace wellclear::avoidance
