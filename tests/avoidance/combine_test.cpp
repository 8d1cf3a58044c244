// Property 10 of the foundation issue: combined obstacles (paper §IV-E(1)).
#include "wellclear/avoidance/combine.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <gtest/gtest.h>
#include <random>
#include <vector>

namespace wellclear::avoidance {
namespace {

// The five "V" obstacles of paper §V-A(2): centres (15i − 45, 70 − 15|i − 3|),
// radii 10 + 2i, all moving (0, −8) m/s.
std::vector<MovingObstacle> PaperVFormation() {
  std::vector<MovingObstacle> out;
  for (int i = 1; i <= 5; ++i) {
    out.push_back(
        {Vec2(15.0 * i - 45.0, 70.0 - 15.0 * std::abs(i - 3)), Vec2(0.0, -8.0), 10.0 + 2.0 * i});
  }
  return out;
}

TEST(Combine, PaperVFormationIsOneObstacleOfRadius46) {
  const auto groups = CombineParallelObstacles(PaperVFormation(), {7.5, 0.5});
  ASSERT_EQ(groups.size(), 1u);
  EXPECT_EQ(groups[0].members, (std::vector<int>{0, 1, 2, 3, 4}));
  EXPECT_NEAR(groups[0].obstacle.radius_m, 46.0, 0.05);
  EXPECT_EQ(groups[0].obstacle.velocity, Vec2(0.0, -8.0));
  for (const MovingObstacle& member : PaperVFormation()) {
    EXPECT_LE((member.position - groups[0].obstacle.position).norm() + member.radius_m,
              groups[0].obstacle.radius_m + 1e-6);
  }
}

TEST(Combine, PairFartherThanThePaperConditionStaysTwo) {
  // ‖p_i − p_j‖ ≥ 2 r_a + r_i + r_j = 15 + 10 + 10 = 35: the paper's
  // condition (38) holds, so they are avoided one at a time.
  const std::vector<MovingObstacle> pair = {{Vec2(0.0, 0.0), Vec2(0.0, -8.0), 10.0},
                                            {Vec2(35.0, 0.0), Vec2(0.0, -8.0), 10.0}};
  EXPECT_EQ(CombineParallelObstacles(pair, {7.5, 0.5}).size(), 2u);
  const std::vector<MovingObstacle> closer = {{Vec2(0.0, 0.0), Vec2(0.0, -8.0), 10.0},
                                              {Vec2(34.9, 0.0), Vec2(0.0, -8.0), 10.0}};
  const auto groups = CombineParallelObstacles(closer, {7.5, 0.5});
  ASSERT_EQ(groups.size(), 1u);
  EXPECT_NEAR(groups[0].obstacle.radius_m, (34.9 + 20.0) / 2.0, 1e-9);
  EXPECT_NEAR((groups[0].obstacle.position - Vec2(17.45, 0.0)).norm(), 0.0, 1e-9);
}

TEST(Combine, PairWithDifferentVelocitiesIsNotCombined) {
  const std::vector<MovingObstacle> pair = {{Vec2(0.0, 0.0), Vec2(0.0, -8.0), 10.0},
                                            {Vec2(20.0, 0.0), Vec2(0.6, -8.0), 10.0}};
  EXPECT_EQ(CombineParallelObstacles(pair, {7.5, 0.5}).size(), 2u);
  // Within the tolerance they are parallel, and the group moves with the mean.
  const std::vector<MovingObstacle> near_parallel = {{Vec2(0.0, 0.0), Vec2(0.0, -8.0), 10.0},
                                                     {Vec2(20.0, 0.0), Vec2(0.4, -8.0), 10.0}};
  const auto groups = CombineParallelObstacles(near_parallel, {7.5, 0.5});
  ASSERT_EQ(groups.size(), 1u);
  EXPECT_NEAR((groups[0].obstacle.velocity - Vec2(0.2, -8.0)).norm(), 0.0, 1e-12);
}

TEST(Combine, GroupingIsTransitive) {
  // a–b and b–c are closer than 2 r_a + r_i + r_j = 19, a–c is not: all
  // three form one group.
  const Vec2 v(3.0, 1.0);
  const std::vector<MovingObstacle> chain = {{Vec2(0.0, 0.0), v, 2.0},
                                             {Vec2(18.0, 0.0), v, 2.0},
                                             {Vec2(36.0, 0.0), v, 2.0},
                                             {Vec2(0.0, 100.0), v, 2.0}};
  const auto groups = CombineParallelObstacles(chain, {7.5, 0.5});
  ASSERT_EQ(groups.size(), 2u);
  EXPECT_EQ(groups[0].members, (std::vector<int>{0, 1, 2}));
  EXPECT_EQ(groups[1].members, (std::vector<int>{3}));
  EXPECT_EQ(groups[1].obstacle.position, Vec2(0.0, 100.0));
}

// The grouping by definition, O(n²): connected components of "parallel and
// closer than 2 r_a + r_i + r_j", each listed by ascending member index.
std::vector<std::vector<int>> BruteForceGroups(const std::vector<MovingObstacle>& o, double r_a,
                                               double tolerance) {
  const int n = static_cast<int>(o.size());
  std::vector<int> group(n, -1);
  std::vector<std::vector<int>> groups;
  for (int seed = 0; seed < n; ++seed) {
    if (group[seed] >= 0) continue;
    const int g = static_cast<int>(groups.size());
    groups.emplace_back();
    std::vector<int> stack = {seed};
    group[seed] = g;
    while (!stack.empty()) {
      const int i = stack.back();
      stack.pop_back();
      groups[g].push_back(i);
      for (int j = 0; j < n; ++j) {
        if (group[j] >= 0) continue;
        const bool parallel = (o[i].velocity - o[j].velocity).norm() <= tolerance;
        const bool close =
            (o[i].position - o[j].position).norm() < 2 * r_a + o[i].radius_m + o[j].radius_m;
        if (parallel && close) {
          group[j] = g;
          stack.push_back(j);
        }
      }
    }
    std::sort(groups[g].begin(), groups[g].end());
  }
  return groups;
}

TEST(Combine, GridGroupingEqualsBruteForceOnRandomSets) {
  std::mt19937 rng(99);
  for (int trial = 0; trial < 20; ++trial) {
    const int n = 40 + 60 * trial;  // above the grid threshold
    std::uniform_real_distribution<double> pos(-50.0 * std::sqrt(n), 50.0 * std::sqrt(n));
    std::uniform_real_distribution<double> radius(0.5, 15.0);
    std::uniform_int_distribution<int> flock(0, 3);  // a few shared velocities: many parallel pairs
    std::vector<MovingObstacle> obstacles;
    for (int i = 0; i < n; ++i) {
      const Vec2 v =
          flock(rng) == 0 ? Vec2(pos(rng) / 50.0, pos(rng) / 50.0) : Vec2(3.0 * flock(rng), -2.0);
      obstacles.push_back(
          {Vec2(pos(rng), pos(rng)), v + Vec2(0.1 * (trial % 3), 0.0), radius(rng)});
    }
    const auto groups = CombineParallelObstacles(obstacles, {7.5, 0.5});
    const auto expected = BruteForceGroups(obstacles, 7.5, 0.5);
    ASSERT_EQ(groups.size(), expected.size()) << "trial " << trial;
    for (std::size_t g = 0; g < groups.size(); ++g)
      EXPECT_EQ(groups[g].members, expected[g]) << "trial " << trial;
    // The allocation-free form gives the same obstacles, reusing its buffers.
    CombineWorkspace ws;
    std::vector<MovingObstacle> lean;
    for (int repeat = 0; repeat < 2; ++repeat) {
      CombineParallelObstacles(obstacles, {7.5, 0.5}, ws, lean);
      ASSERT_EQ(lean.size(), groups.size());
      for (std::size_t g = 0; g < groups.size(); ++g) {
        EXPECT_EQ(lean[g].position, groups[g].obstacle.position);
        EXPECT_EQ(lean[g].radius_m, groups[g].obstacle.radius_m);
        EXPECT_EQ(lean[g].velocity, groups[g].obstacle.velocity);
      }
    }
    // (flocks of 100 and more: too many pairs near in velocity, the
    // position grid was built too)
    if (n >= 400) {
      EXPECT_GT(ws.grid.size(), 0u) << "trial " << trial;
    }
  }
}

// Traffic of every heading over 4 km (agent_bench's: few pairs near in
// velocity, more near in position), with a twin 20 m off and nearly parallel
// after every `every`-th of the n.
std::vector<MovingObstacle> TrafficWithTwins(int n, int every, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> pos(-2000.0, 2000.0), vel(-15.0, 15.0), off(-4.0, 4.0);
  std::uniform_real_distribution<double> radius(0.5, 20.0), dv(-0.3, 0.3);
  std::vector<MovingObstacle> out;
  for (int i = 0; i < n; ++i) {
    out.push_back({Vec2(pos(rng), pos(rng)), Vec2(vel(rng), vel(rng)), radius(rng)});
    if (i % every == 0) {
      const MovingObstacle& a = out.back();
      out.push_back(
          {a.position + Vec2(off(rng), 20.0), a.velocity + Vec2(dv(rng), dv(rng)), radius(rng)});
    }
  }
  return out;
}

TEST(Combine, GroupingThroughTheVelocityGridEqualsBruteForce) {
  // Given traffic of every heading, with a twin for every tenth
  std::vector<MovingObstacle> obstacles = TrafficWithTwins(1000, 10, 7);
  CombineWorkspace ws;
  std::vector<int> labels;
  LabelParallelGroups(obstacles, {7.5, 0.5}, ws, labels);
  // (the velocity grid is the one searched: it has few pairs to try, so few
  // that the position grid is not even built)
  ASSERT_GT(ws.velocity_grid.size(), 0u);
  ASSERT_LT(ws.velocity_grid.NearPairCount(), 8 * obstacles.size());
  ASSERT_EQ(ws.grid.size(), 0u);
  // Then the groups are those of trying every pair, twins included
  const auto groups = CombineParallelObstacles(obstacles, {7.5, 0.5});
  const auto expected = BruteForceGroups(obstacles, 7.5, 0.5);
  ASSERT_EQ(groups.size(), expected.size());
  ASSERT_LT(expected.size(), obstacles.size() - 50);  // most twins are grouped
  for (std::size_t g = 0; g < groups.size(); ++g) EXPECT_EQ(groups[g].members, expected[g]);
}

TEST(Combine, ManyPairsNearInVelocityButMoreInPositionGroupAsBruteForce) {
  // Given 500 obstacles packed within 60 m (every pair near in position) in
  // twenty streams of nearly one velocity each (more than 8 pairs per
  // obstacle near in velocity, far fewer than in position)
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> pos(-30.0, 30.0), dv(-0.15, 0.15), radius(0.5, 3.0);
  std::uniform_int_distribution<int> stream(0, 19);
  std::vector<MovingObstacle> obstacles;
  for (int i = 0; i < 500; ++i) {
    const int s = stream(rng);
    obstacles.push_back({Vec2(pos(rng), pos(rng)),
                         Vec2(3.0 * (s % 5) + dv(rng), 3.0 * (s / 5) + dv(rng)), radius(rng)});
  }
  CombineWorkspace ws;
  std::vector<int> labels;
  LabelParallelGroups(obstacles, {7.5, 0.5}, ws, labels);
  // (both grids were built: the velocity pairs are over the budget, and
  // still the fewer)
  ASSERT_GT(ws.velocity_grid.NearPairCount(), 8 * obstacles.size());
  ASSERT_LT(ws.velocity_grid.NearPairCount(), ws.grid.NearPairCount());
  // Then the groups are those of trying every pair: the streams, a few
  // split where their members are too sparse to chain
  const auto groups = CombineParallelObstacles(obstacles, {7.5, 0.5});
  const auto expected = BruteForceGroups(obstacles, 7.5, 0.5);
  ASSERT_EQ(groups.size(), expected.size());
  EXPECT_LT(groups.size(), 50U);
  for (std::size_t g = 0; g < groups.size(); ++g) EXPECT_EQ(groups[g].members, expected[g]);
}

TEST(Combine, AWorkspaceReusedAcrossCallsGroupsAsBruteForceEachTime) {
  // Given the velocity-grid traffic of above, grouped again and again with
  // one workspace as a control loop does: positions moved (velocities the
  // same: the parallel pairs are reused), then one velocity changed, the
  // tolerance changed, and an obstacle fewer
  std::vector<MovingObstacle> obstacles = TrafficWithTwins(600, 5, 5);
  CombineWorkspace ws;
  std::vector<MovingObstacle> out;
  auto expect_brute_force = [&](const std::vector<MovingObstacle>& set, double tolerance,
                                const char* when) {
    CombineParallelObstacles(set, {7.5, tolerance}, ws, out);
    const auto expected = BruteForceGroups(set, 7.5, tolerance);
    ASSERT_EQ(out.size(), expected.size()) << when;
    for (std::size_t g = 0; g < expected.size(); ++g) {
      EXPECT_EQ(ws.group_size[g], static_cast<int>(expected[g].size())) << when << " group " << g;
    }
    std::vector<int> labels;
    LabelParallelGroups(set, {7.5, tolerance}, ws, labels);
    for (std::size_t g = 0; g < expected.size(); ++g) {
      for (int m : expected[g])
        EXPECT_EQ(labels[static_cast<std::size_t>(m)], static_cast<int>(g)) << when;
    }
  };
  expect_brute_force(obstacles, 0.5, "first");
  ASSERT_TRUE(ws.parallel_pairs_are_all);
  // The twins drift apart by 20 m a call and their partners' positions
  // change: the same velocities, other links.
  for (int call = 0; call < 3; ++call) {
    for (std::size_t k = 0; k < obstacles.size(); ++k) {
      obstacles[k].position += Vec2(0.0, (k % 2 == 0 ? 10.0 : -10.0));
    }
    expect_brute_force(obstacles, 0.5, "moved");
  }
  // Two obstacles of unrelated headings (not a twin pair): one turns
  // parallel to the other, beside it.
  obstacles[2].velocity = obstacles[40].velocity;
  obstacles[2].position = obstacles[40].position + Vec2(3.0, 0.0);
  expect_brute_force(obstacles, 0.5, "a velocity changed");
  expect_brute_force(obstacles, 2.0, "a wider tolerance");
  obstacles.pop_back();
  expect_brute_force(obstacles, 2.0, "an obstacle fewer");
}

// Brute force for the enclosing circle: the radius needed around centre c is
// f(c) = max_i (‖c − c_i‖ + r_i), a convex function, so nested ternary
// searches over x and y find its minimum to any precision.
double RadiusNeeded(const std::vector<Circle>& circles, const Vec2& c) {
  double f = 0.0;
  for (const Circle& circle : circles)
    f = std::max(f, (c - circle.centre).norm() + circle.radius_m);
  return f;
}

template <typename F>
double TernaryMinimum(double lo, double hi, F f) {
  for (int i = 0; i < 100; ++i) {
    const double m1 = lo + (hi - lo) / 3.0, m2 = hi - (hi - lo) / 3.0;
    if (f(m1) < f(m2))
      hi = m2;
    else
      lo = m1;
  }
  return f(0.5 * (lo + hi));
}

double BruteForceEnclosingRadius(const std::vector<Circle>& circles) {
  return TernaryMinimum(-200.0, 200.0, [&](double x) {
    return TernaryMinimum(-200.0, 200.0,
                          [&](double y) { return RadiusNeeded(circles, Vec2(x, y)); });
  });
}

TEST(SmallestEnclosingCircle, MatchesBruteForceOnRandomSets) {
  std::mt19937 rng(12345);
  std::uniform_real_distribution<double> position(-50.0, 50.0);
  std::uniform_real_distribution<double> radius(0.0, 20.0);
  for (int trial = 0; trial < 150; ++trial) {
    const int n = 1 + trial % 12;
    std::vector<Circle> circles;
    for (int i = 0; i < n; ++i)
      circles.push_back({Vec2(position(rng), position(rng)), radius(rng)});
    if (trial % 10 == 0) circles.push_back({circles[0].centre, circles[0].radius_m});  // duplicate
    const Circle c = SmallestEnclosingCircle(circles);
    for (const Circle& member : circles) {
      EXPECT_LE((member.centre - c.centre).norm() + member.radius_m, c.radius_m + 1e-6)
          << "trial " << trial;
    }
    EXPECT_NEAR(c.radius_m, BruteForceEnclosingRadius(circles), 1e-6) << "trial " << trial;
  }
}

TEST(SmallestEnclosingCircle, HandlesNestedAndSingleCircles) {
  EXPECT_EQ(SmallestEnclosingCircle({}).radius_m, 0.0);
  const std::vector<Circle> nested = {{Vec2(1.0, 1.0), 2.0}, {Vec2(0.0, 0.0), 10.0}};
  const Circle c = SmallestEnclosingCircle(nested);
  EXPECT_EQ(c.centre, Vec2(0.0, 0.0));
  EXPECT_EQ(c.radius_m, 10.0);
  const std::vector<Circle> collinear = {
      {Vec2(0.0, 0.0), 1.0}, {Vec2(5.0, 0.0), 1.0}, {Vec2(10.0, 0.0), 1.0}};
  EXPECT_NEAR(SmallestEnclosingCircle(collinear).radius_m, 6.0, 1e-9);
}

}  // namespace
}  // namespace wellclear::avoidance
