// The outcomes of the paper's simulations (§V-A) with the default law
// parameters, from the shipped scenario files.
#include <gtest/gtest.h>

#include "scenario_runs.hpp"

namespace wellclear::sim {
namespace {

constexpr double kSafetyRadius = 5.0;  // r_s of the single-vehicle scenarios

TEST(Paper, HeadOnSymmetricStartStaysClearButNeverArrives) {
  const Summary s = RunShippedScenario("paper_head_on");
  ASSERT_EQ(s.vehicles.size(), 1u);
  EXPECT_GT(*s.vehicles[0].min_obstacle_clearance_m, kSafetyRadius);
  EXPECT_FALSE(s.vehicles[0].arrived);
  EXPECT_EQ(s.conflicts, 0);
}

TEST(Paper, HeadOnMovedOneCentimetreSidewaysStaysClearAndArrives) {
  const Summary s = RunShippedScenario("paper_head_on_offset");
  ASSERT_EQ(s.vehicles.size(), 1u);
  EXPECT_DOUBLE_EQ(s.duration_s, 60.0);
  EXPECT_GT(*s.vehicles[0].min_obstacle_clearance_m, kSafetyRadius);
  EXPECT_TRUE(s.vehicles[0].arrived);
  EXPECT_EQ(s.conflicts, 0);
}

TEST(Paper, ConvergingStaysClearAndArrives) {
  const Summary s = RunShippedScenario("paper_converging");
  ASSERT_EQ(s.vehicles.size(), 1u);
  EXPECT_GT(*s.vehicles[0].min_obstacle_clearance_m, kSafetyRadius);
  EXPECT_GT(*s.vehicles[0].min_obstacle_clearance_true_m, 0.0);
  EXPECT_TRUE(s.vehicles[0].arrived);
  EXPECT_EQ(s.conflicts, 0);
}

TEST(Paper, VFormationAvoidedOneByOneDragsTheVehicleAway) {
  const Summary s = RunShippedScenario("paper_v_formation_raw");
  ASSERT_EQ(s.vehicles.size(), 1u);
  EXPECT_GT(*s.vehicles[0].min_obstacle_clearance_m, kSafetyRadius);
  EXPECT_FALSE(s.vehicles[0].arrived);
  // Dragged: it ends up far from its waypoint, not just short of it.
  EXPECT_GT(s.vehicles[0].final_waypoint_distance_m, 100.0);
}

TEST(Paper, VFormationCombinedStaysClearOfEveryRealObstacleAndArrives) {
  const Summary s = RunShippedScenario("paper_v_formation_combined");
  ASSERT_EQ(s.vehicles.size(), 1u);
  // The clearance is measured against the five real obstacles.
  EXPECT_GT(*s.vehicles[0].min_obstacle_clearance_m, kSafetyRadius);
  EXPECT_TRUE(s.vehicles[0].arrived);
  EXPECT_EQ(s.conflicts, 0);
}

TEST(Paper, SuperConflictSeparatesThePairQuicklyAndAll41Arrive) {
  const Summary s = RunShippedScenario("paper_super_conflict");
  ASSERT_EQ(s.vehicles.size(), 41u);
  // The only conflict is the pair that starts 5 m apart (uav1, uav41); it is
  // over within 2.5 s (the paper: about 2 s) and none begins after it.
  EXPECT_EQ(s.conflicts, 1);
  ASSERT_TRUE(s.last_conflict_end_s.has_value());
  EXPECT_LE(*s.last_conflict_end_s, 2.5);
  EXPECT_DOUBLE_EQ(*s.vehicles[0].min_vehicle_separation_m, 5.0);
  EXPECT_DOUBLE_EQ(*s.vehicles[40].min_vehicle_separation_m, 5.0);
  for (const VehicleSummary& v : s.vehicles) {
    EXPECT_TRUE(v.arrived) << v.id;
    ASSERT_TRUE(v.arrival_time_s.has_value()) << v.id;
    EXPECT_LE(*v.arrival_time_s, 300.0) << v.id;
  }
}

}  // namespace
}  // namespace wellclear::sim
