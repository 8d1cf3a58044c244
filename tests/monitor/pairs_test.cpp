// The grid search returns exactly what brute force over all pairs returns
// (pairs.hpp), on random sets of 2,000 objects.
#include "wellclear/monitor/pairs.hpp"

#include <cmath>
#include <gtest/gtest.h>
#include <random>
#include <vector>

namespace wellclear::monitor {
namespace {

constexpr double kLookAhead = 10.0;

// `n` objects, a third of them vehicles, uniformly over a square sized for
// `per_km2` objects per km², with speeds up to `max_speed`.
std::vector<Object> RandomObjects(unsigned seed, std::size_t n, double per_km2, double max_speed) {
  std::mt19937_64 rng(seed);
  const double side = std::sqrt(static_cast<double>(n) / per_km2) * 1000.0;
  std::uniform_real_distribution<double> pos(-side / 2, side / 2);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<Object> out(n);
  for (std::size_t i = 0; i < n; ++i) {
    Object& o = out[i];
    o.vehicle = i % 3 == 0;
    o.position = {pos(rng), pos(rng)};
    const double heading = 2 * M_PI * unit(rng);
    const double speed = max_speed * unit(rng);
    o.velocity = {speed * std::cos(heading), speed * std::sin(heading)};
    if (o.vehicle) {
      o.gain_l = 2.0 + 4.0 * unit(rng);
      o.radius_m = 3.0 + 4.0 * unit(rng);
      o.avoidance_radius_m = 1.5 * o.radius_m + 2.0 * unit(rng);
      o.body_radius_m = 0.5;
    } else {
      o.radius_m = 1.0 + 20.0 * unit(rng);
      o.body_radius_m = o.radius_m;
    }
  }
  return out;
}

void ExpectSame(const PairAssessment& a, const PairAssessment& b) {
  EXPECT_EQ(a.first, b.first);
  EXPECT_EQ(a.second, b.second);
  EXPECT_EQ(a.level, b.level);
  EXPECT_EQ(a.distance_m, b.distance_m);
  EXPECT_EQ(a.filtered_distance_m, b.filtered_distance_m);
  EXPECT_EQ(a.cpa.time_s, b.cpa.time_s);
  EXPECT_EQ(a.cpa.distance_m, b.cpa.distance_m);
}

class GridEqualsBruteForce : public ::testing::TestWithParam<unsigned> {};

TEST_P(GridEqualsBruteForce, OnTwoThousandRandomObjects) {
  // Dense enough (500 per km², up to 12 m/s) for every level to occur.
  const std::vector<Object> objects = RandomObjects(GetParam(), 2000, 500.0, 12.0);
  const PairSearchResult grid = FindPairs(objects, kLookAhead, PairSearch::kGrid);
  const PairSearchResult brute = FindPairs(objects, kLookAhead, PairSearch::kBruteForce);

  ASSERT_EQ(grid.alerting.size(), brute.alerting.size());
  for (std::size_t i = 0; i < grid.alerting.size(); ++i)
    ExpectSame(grid.alerting[i], brute.alerting[i]);
  EXPECT_EQ(grid.pairs_checked, brute.pairs_checked);
  EXPECT_EQ(grid.min_distance_m, brute.min_distance_m);
  EXPECT_EQ(grid.min_clearance_m, brute.min_clearance_m);

  // The set exercises every level, and WARNING pairs that are far apart now
  // (beyond three times their avoidance threshold) — the reach must cover
  // look-ahead × relative speed, not just the avoidance areas.
  std::array<int, 5> by_level{};
  int far_warnings = 0;
  for (const PairAssessment& p : grid.alerting) {
    ++by_level[static_cast<std::size_t>(p.level)];
    if (p.level == AlertLevel::kWarning && p.distance_m > 3.0 * p.advisory_threshold_m)
      ++far_warnings;
  }
  for (std::size_t level = 1; level < by_level.size(); ++level) {
    EXPECT_GT(by_level[level], 0) << "no pair at level " << level;
  }
  EXPECT_GT(far_warnings, 0);
  // The grid did look at far fewer pairs than there are.
  EXPECT_LT(grid.pairs_checked, 2000U * 2000U / 10U);
}

INSTANTIATE_TEST_SUITE_P(Seeds, GridEqualsBruteForce, ::testing::Values(1U, 2U, 3U, 4U, 5U));

TEST(PairSearch, NoLevelHoldsBeyondAPairsOwnReach) {
  // Every pair of a dense random set, assessed in full: beyond ReachOf the
  // pair is CLEAR, so the search may skip assessing it.
  const std::vector<Object> objects = RandomObjects(11, 600, 2000.0, 15.0);
  int beyond = 0, alerting_within = 0;
  for (std::size_t i = 0; i < objects.size(); ++i) {
    if (!objects[i].vehicle) continue;
    for (std::size_t j = 0; j < objects.size(); ++j) {
      if (j == i) continue;
      const PairAssessment a = AssessPair(objects[i], objects[j], i, j, kLookAhead);
      if (a.distance_m > ReachOf(objects[i], objects[j], kLookAhead)) {
        ++beyond;
        EXPECT_EQ(a.level, AlertLevel::kClear) << i << " " << j;
      } else if (a.level != AlertLevel::kClear) {
        ++alerting_within;
      }
    }
  }
  EXPECT_GT(beyond, 1000);
  EXPECT_GT(alerting_within, 100);
}

TEST(PairSearch, NeverPairsTwoTracks) {
  std::vector<Object> objects = RandomObjects(7, 200, 20000.0, 5.0);
  for (Object& o : objects) o.vehicle = false;
  objects[0].vehicle = true;
  objects[0].gain_l = 5.0;
  objects[0].radius_m = 5.0;
  objects[0].avoidance_radius_m = 7.5;
  const PairSearchResult r = FindPairs(objects, kLookAhead, PairSearch::kBruteForce);
  for (const PairAssessment& p : r.alerting) EXPECT_EQ(p.first, 0U);
  EXPECT_LE(r.pairs_checked, 199U);
}

TEST(PairSearch, NoVehicleNoPairs) {
  std::vector<Object> objects = RandomObjects(8, 100, 20000.0, 5.0);
  for (Object& o : objects) o.vehicle = false;
  const PairSearchResult r = FindPairs(objects, kLookAhead);
  EXPECT_TRUE(r.alerting.empty());
  EXPECT_EQ(r.pairs_checked, 0U);
  EXPECT_FALSE(r.min_distance_m.has_value());
}

}  // namespace
}  // namespace wellclear::monitor
