// Closest approach and the level of one pair (geometry.hpp), against values
// worked out by hand.
#include "wellclear/monitor/geometry.hpp"

#include <gtest/gtest.h>

namespace wellclear::monitor {
namespace {

constexpr double kTol = 1e-9;
constexpr double kLookAhead = 10.0;

Object Vehicle(Vec2 p, Vec2 v, double r_s = 5.0, double r_a = 7.5, double l = 5.0) {
  Object o;
  o.vehicle = true;
  o.position = p;
  o.velocity = v;
  o.gain_l = l;
  o.avoidance_radius_m = r_a;
  o.radius_m = r_s;
  o.body_radius_m = 0.5;
  return o;
}

Object TrackAt(Vec2 p, Vec2 v, double r_k = 10.0) {
  Object o;
  o.position = p;
  o.velocity = v;
  o.radius_m = r_k;
  o.body_radius_m = r_k;
  return o;
}

TEST(ClosestApproach, HeadOnMeetsAfterDistanceOverClosingSpeed) {
  const ClosestApproach c = ComputeClosestApproach({100, 0}, {-10, 0});
  EXPECT_NEAR(c.time_s, 10.0, kTol);
  EXPECT_NEAR(c.distance_m, 0.0, kTol);
}

TEST(ClosestApproach, CrossingWithAnOffset) {
  // Δp = (−20, 10), Δv = (4, 0): t = 80 / 16 = 5 s, at (0, 10).
  const ClosestApproach c = ComputeClosestApproach({-20, 10}, {4, 0});
  EXPECT_NEAR(c.time_s, 5.0, kTol);
  EXPECT_NEAR(c.distance_m, 10.0, kTol);
}

TEST(ClosestApproach, ObliqueApproach) {
  // Δp = (0, −30), Δv = (3, 4): t = 120 / 25 = 4.8 s, at (14.4, −10.8), 18 m.
  const ClosestApproach c = ComputeClosestApproach({0, -30}, {3, 4});
  EXPECT_NEAR(c.time_s, 4.8, kTol);
  EXPECT_NEAR(c.distance_m, 18.0, kTol);
}

TEST(ClosestApproach, DivergingOrStillIsNow) {
  const ClosestApproach away = ComputeClosestApproach({10, 0}, {1, 0});
  EXPECT_EQ(away.time_s, 0.0);
  EXPECT_NEAR(away.distance_m, 10.0, kTol);
  const ClosestApproach still = ComputeClosestApproach({3, 4}, {0, 0});
  EXPECT_EQ(still.time_s, 0.0);
  EXPECT_NEAR(still.distance_m, 5.0, kTol);
}

// Vehicle at rest at the origin (r_s 5, r_a 7.5, body 0.5), a static track of
// radius 10: ADVISORY ≤ 17.5, CONFLICT ≤ 15, COLLISION ≤ 10.5.
AlertLevel StaticLevel(double distance) {
  return AssessPair(Vehicle({0, 0}, {0, 0}), TrackAt({distance, 0}, {0, 0}), 0, 1, kLookAhead)
      .level;
}

TEST(PairLevel, EachLevelOfAStaticTrack) {
  EXPECT_EQ(StaticLevel(17.6), AlertLevel::kClear);
  EXPECT_EQ(StaticLevel(17.5), AlertLevel::kAdvisory);
  EXPECT_EQ(StaticLevel(15.1), AlertLevel::kAdvisory);
  EXPECT_EQ(StaticLevel(15.0), AlertLevel::kConflict);
  EXPECT_EQ(StaticLevel(10.6), AlertLevel::kConflict);
  EXPECT_EQ(StaticLevel(10.5), AlertLevel::kCollision);
}

TEST(PairLevel, ThresholdsAndDistances) {
  const PairAssessment a =
      AssessPair(Vehicle({0, 0}, {5, 0}), TrackAt({30, 0}, {-5, 0}), 0, 1, kLookAhead);
  // ξ = (1, 0), ξ_k = (30 − 1, 0) with the vehicle's l.
  EXPECT_NEAR(a.distance_m, 30.0, kTol);
  EXPECT_NEAR(a.filtered_distance_m, 28.0, kTol);
  EXPECT_NEAR(a.cpa.time_s, 3.0, kTol);
  EXPECT_NEAR(a.advisory_threshold_m, 17.5, kTol);
  EXPECT_NEAR(a.safety_threshold_m, 15.0, kTol);
  EXPECT_NEAR(a.collision_threshold_m, 10.5, kTol);
}

TEST(PairLevel, FilteredDistanceDecidesAdvisory) {
  // Moving at 5 m/s towards a static track 18.4 m away: ξ is 1 m ahead, so
  // the filtered distance 17.4 m is inside r_a + r_k = 17.5 m. The same
  // geometry at rest is CLEAR, but this one is also predicted to collide
  // within the look-ahead, so check the filtered distance directly.
  const PairAssessment moving =
      AssessPair(Vehicle({0, 0}, {5, 0}), TrackAt({18.4, 0}, {0, 0}), 0, 1, kLookAhead);
  EXPECT_NEAR(moving.filtered_distance_m, 17.4, kTol);
  EXPECT_TRUE(LevelHolds(moving, AlertLevel::kAdvisory, 0.0, kLookAhead));
  EXPECT_FALSE(LevelHolds(moving, AlertLevel::kConflict, 0.0, kLookAhead));
  EXPECT_EQ(StaticLevel(18.4), AlertLevel::kClear);
}

TEST(PairLevel, WarningWhenTheClosestApproachIsNearEnoughAndSoonEnough) {
  // Track 100 m ahead, 5 m to the side, closing at 10 m/s: CPA 5 m in 10 s.
  const PairAssessment soon =
      AssessPair(Vehicle({0, 0}, {0, 0}), TrackAt({100, 5}, {-10, 0}), 0, 1, kLookAhead);
  EXPECT_NEAR(soon.cpa.time_s, 10.0, kTol);
  EXPECT_NEAR(soon.cpa.distance_m, 5.0, kTol);
  EXPECT_EQ(soon.level, AlertLevel::kWarning);
  // 120 m away: 12 s, beyond the look-ahead.
  EXPECT_EQ(
      AssessPair(Vehicle({0, 0}, {0, 0}), TrackAt({120, 5}, {-10, 0}), 0, 1, kLookAhead).level,
      AlertLevel::kClear);
  // Passing 16 m to the side: beyond r_s + r_k = 15 m.
  EXPECT_EQ(
      AssessPair(Vehicle({0, 0}, {0, 0}), TrackAt({50, 16}, {-10, 0}), 0, 1, kLookAhead).level,
      AlertLevel::kClear);
}

TEST(PairLevel, VehiclePairsUseBothSidesAndBothBodies) {
  // uav1 r_a 7.5, r_s 5; uav2 r_a 20, r_s 5. 20 m apart at rest: from uav1's
  // side 7.5 + 5 < 20, from uav2's 20 + 5 ≥ 20, so ADVISORY.
  const Object a = Vehicle({0, 0}, {0, 0}, 5.0, 7.5);
  const Object b = Vehicle({20, 0}, {0, 0}, 5.0, 20.0);
  const PairAssessment p = AssessPair(a, b, 0, 1, kLookAhead);
  EXPECT_NEAR(p.advisory_threshold_m, 25.0, kTol);
  EXPECT_EQ(p.level, AlertLevel::kAdvisory);
  EXPECT_EQ(AssessPair(b, a, 1, 0, kLookAhead).level, AlertLevel::kAdvisory);
  // COLLISION at the sum of the bodies (0.5 + 0.5), not r_s,j + body.
  const PairAssessment close = AssessPair(a, Vehicle({1.0, 0}, {0, 0}), 0, 1, kLookAhead);
  EXPECT_NEAR(close.collision_threshold_m, 1.0, kTol);
  EXPECT_EQ(close.level, AlertLevel::kCollision);
  EXPECT_EQ(AssessPair(a, Vehicle({5.4, 0}, {0, 0}), 0, 1, kLookAhead).level,
            AlertLevel::kConflict);
}

TEST(PairLevel, OtherVehicleFilteredWithItsOwnGain) {
  // uav2 flies at 4 m/s with l = 2: ξ_2 is 2 m ahead of it; uav1 at rest.
  const Object a = Vehicle({0, 0}, {0, 0});
  const Object b = Vehicle({20, 0}, {4, 0}, 5.0, 7.5, 2.0);
  EXPECT_NEAR(AssessPair(a, b, 0, 1, kLookAhead).filtered_distance_m, 22.0, kTol);
}

TEST(PairLevel, MarginGrowsEveryThreshold) {
  const PairAssessment a =
      AssessPair(Vehicle({0, 0}, {0, 0}), TrackAt({15.8, 0}, {0, 0}), 0, 1, kLookAhead);
  EXPECT_EQ(a.level, AlertLevel::kAdvisory);
  EXPECT_EQ(LevelWithin(a, 1.0, kLookAhead), AlertLevel::kConflict);
  EXPECT_EQ(LevelWithin(a, 0.5, kLookAhead), AlertLevel::kAdvisory);
}

}  // namespace
}  // namespace wellclear::monitor
