// libs/core PointGrid: each search gives what brute force over every point
// gives, on random clouds of several densities, with negative coordinates
// and with cells grown because the points are spread out.
#include "wellclear/core/point_grid.hpp"

#include <algorithm>
#include <cmath>
#include <gtest/gtest.h>
#include <limits>
#include <random>
#include <set>
#include <utility>
#include <vector>

namespace wellclear {
namespace {

std::vector<Vec2> Cloud(int n, double half_side_m, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> coordinate(-half_side_m, half_side_m);
  std::vector<Vec2> out;
  for (int i = 0; i < n; ++i) out.push_back(Vec2(coordinate(rng), coordinate(rng)));
  // Some points on top of each other and on cell edges.
  if (n > 3) {
    out[1] = out[0];
    out[2] = Vec2(0.0, -half_side_m);
  }
  return out;
}

struct Case {
  int points;
  double half_side_m;
  double cell_m;
};

const Case kCases[] = {{1, 10.0, 5.0}, {50, 100.0, 10.0}, {400, 200.0, 7.0}, {300, 50'000.0, 20.0}};

TEST(PointGrid, NearPairsAreEveryPairCloserThanACellOnce) {
  for (const Case& c : kCases) {
    const std::vector<Vec2> points = Cloud(c.points, c.half_side_m, 5);
    PointGrid grid;
    grid.Build(points, c.cell_m);
    ASSERT_GE(grid.cell_m(), c.cell_m);
    std::set<std::pair<std::uint32_t, std::uint32_t>> seen;
    grid.ForEachNearPair([&](std::uint32_t i, std::uint32_t j) {
      ASSERT_NE(i, j);
      EXPECT_TRUE(seen.insert({std::min(i, j), std::max(i, j)}).second) << "pair twice";
    });
    int close = 0;
    for (std::uint32_t i = 0; i < points.size(); ++i) {
      for (std::uint32_t j = i + 1; j < points.size(); ++j) {
        if ((points[i] - points[j]).norm() < grid.cell_m()) {
          ++close;
          EXPECT_EQ(seen.count({i, j}), 1U) << i << ", " << j;
        }
      }
    }
    if (c.points == 400) {
      EXPECT_GT(close, 100);  // the dense cloud has many close pairs
    }
  }
}

TEST(PointGrid, NearPairsWithinABudgetAreAllOrStopBeforeTheBudgetIsPassed) {
  const std::vector<Vec2> points = Cloud(400, 200.0, 5);
  PointGrid grid;
  grid.Build(points, 7.0);
  using Pairs = std::set<std::pair<std::uint32_t, std::uint32_t>>;
  Pairs all;
  grid.ForEachNearPair([&](std::uint32_t i, std::uint32_t j) {
    all.insert({std::min(i, j), std::max(i, j)});
  });
  ASSERT_EQ(all.size(), grid.NearPairCount());
  ASSERT_GT(all.size(), 100U);
  for (const std::size_t budget :
       {all.size(), all.size() + 1, all.size() - 1, all.size() / 2, std::size_t{0}}) {
    Pairs seen;
    std::size_t visits = 0;
    const bool whole = grid.ForEachNearPairWithin(budget, [&](std::uint32_t i, std::uint32_t j) {
      ++visits;
      seen.insert({std::min(i, j), std::max(i, j)});
    });
    // Within the budget: every pair once; past it: false, having visited
    // pairs of the whole once each and no more than the budget.
    EXPECT_EQ(whole, budget >= all.size()) << budget;
    EXPECT_EQ(visits, seen.size()) << budget;
    EXPECT_LE(visits, budget);
    EXPECT_TRUE(std::includes(all.begin(), all.end(), seen.begin(), seen.end())) << budget;
    if (whole) {
      EXPECT_EQ(seen, all);
    }
  }
}

TEST(PointGrid, CandidatesHoldEveryPointWithinTheRadius) {
  for (const Case& c : kCases) {
    const std::vector<Vec2> points = Cloud(c.points, c.half_side_m, 6);
    PointGrid grid;
    grid.Build(points, c.cell_m);
    const std::vector<Vec2> queries = Cloud(40, 1.2 * c.half_side_m, 7);
    for (const Vec2& q : queries) {
      for (const double radius : {0.5 * c.cell_m, 3.0 * c.cell_m}) {
        std::set<std::uint32_t> candidates;
        grid.ForEachCandidate(q, radius, [&](std::uint32_t k) {
          EXPECT_TRUE(candidates.insert(k).second) << "candidate twice";
        });
        for (std::uint32_t k = 0; k < points.size(); ++k) {
          if ((points[k] - q).norm() <= radius) {
            EXPECT_EQ(candidates.count(k), 1U);
          }
        }
      }
    }
  }
}

TEST(PointGrid, WithinIsEveryPointWithinTheRadiusAndNoneFurther) {
  for (const Case& c : kCases) {
    const std::vector<Vec2> points = Cloud(c.points, c.half_side_m, 10);
    PointGrid grid;
    grid.Build(points, c.cell_m);
    for (const Vec2& q : Cloud(40, 1.2 * c.half_side_m, 11)) {
      for (const double radius : {0.0, 0.5 * c.cell_m, 3.0 * c.cell_m, 4.0 * c.half_side_m}) {
        std::vector<std::uint32_t> out(grid.size());
        const std::size_t n = grid.CollectWithin(q, radius, out.data());
        std::set<std::uint32_t> within;
        for (std::size_t m = 0; m < n; ++m) {
          const std::uint32_t k = out[m];
          EXPECT_TRUE(within.insert(k).second) << "point twice";
          EXPECT_LE((points[k] - q).norm(), radius * (1.0 + 1e-8) + 1e-8 * grid.cell_m());
        }
        for (std::uint32_t k = 0; k < points.size(); ++k) {
          if ((points[k] - q).norm() <= radius) {
            EXPECT_EQ(within.count(k), 1U) << k;
          }
        }
      }
    }
  }
}

TEST(PointGrid, RingsFindTheNearestPoint) {
  for (const Case& c : kCases) {
    const std::vector<Vec2> points = Cloud(c.points, c.half_side_m, 8);
    PointGrid grid;
    grid.Build(points, c.cell_m);
    for (const Vec2& q : Cloud(40, 1.5 * c.half_side_m, 9)) {
      double nearest = std::numeric_limits<double>::infinity();
      grid.ForEachByRing(
          q,
          [&](std::uint32_t k, const Vec2& point) {
            EXPECT_EQ(point, points[k]);
            nearest = std::min(nearest, (points[k] - q).norm());
          },
          [&](double bound) { return bound >= nearest; });
      double expected = std::numeric_limits<double>::infinity();
      for (const Vec2& p : points) expected = std::min(expected, (p - q).norm());
      EXPECT_EQ(nearest, expected);
    }
  }
}

TEST(PointGrid, EmptyAndBadInput) {
  PointGrid grid;
  grid.Build({}, 1.0);
  int visits = 0;
  grid.ForEachNearPair([&](std::uint32_t, std::uint32_t) { ++visits; });
  grid.ForEachCandidate(Vec2::Zero(), 10.0, [&](std::uint32_t) { ++visits; });
  EXPECT_EQ(visits, 0);
  const std::vector<Vec2> bad{Vec2(0.0, std::numeric_limits<double>::quiet_NaN())};
  EXPECT_THROW(grid.Build(bad, 1.0), std::invalid_argument);
  EXPECT_THROW(grid.Build({}, 0.0), std::invalid_argument);
}

}  // namespace
}  // namespace wellclear
