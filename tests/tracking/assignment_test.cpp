// The sparse assignment solver against brute force over every assignment,
// and GNN association split into clusters against the whole problem.
#include "wellclear/tracking/assignment.hpp"

#include <algorithm>
#include <functional>
#include <gtest/gtest.h>
#include <limits>
#include <random>
#include <vector>

namespace wellclear::tracking {
namespace {

constexpr double kForbidden = std::numeric_limits<double>::infinity();

// Minimum over every partial injective map rows → columns ∪ {miss}.
double BruteForceOptimum(const std::vector<std::vector<double>>& cost, int cols, double miss_cost) {
  const auto rows = static_cast<int>(cost.size());
  std::vector<char> used(static_cast<std::size_t>(cols), 0);
  double best = kForbidden;
  std::function<void(int, double)> recurse = [&](int row, double so_far) {
    if (row == rows) {
      best = std::min(best, so_far);
      return;
    }
    recurse(row + 1, so_far + miss_cost);
    for (int c = 0; c < cols; ++c) {
      const double w = cost[static_cast<std::size_t>(row)][static_cast<std::size_t>(c)];
      if (used[static_cast<std::size_t>(c)] || w == kForbidden) continue;
      used[static_cast<std::size_t>(c)] = 1;
      recurse(row + 1, so_far + w);
      used[static_cast<std::size_t>(c)] = 0;
    }
  };
  recurse(0, 0.0);
  return best;
}

void ExpectValid(const std::vector<int>& chosen, const std::vector<std::vector<double>>& cost,
                 int cols) {
  std::vector<char> used(static_cast<std::size_t>(cols), 0);
  for (std::size_t r = 0; r < chosen.size(); ++r) {
    const int c = chosen[r];
    if (c < 0) continue;
    ASSERT_LT(c, cols);
    EXPECT_FALSE(used[static_cast<std::size_t>(c)]) << "column " << c << " used twice";
    used[static_cast<std::size_t>(c)] = 1;
    EXPECT_NE(cost[r][static_cast<std::size_t>(c)], kForbidden) << "forbidden pair chosen";
  }
}

// Given random cost matrices up to 6 × 7 with about a third of the entries
// forbidden, costs of either sign and both a small miss cost (misses pay)
// and a large one (as many pairs as possible): the solver's total equals the
// brute-force optimum.
TEST(Assignment, OptimalOnSmallRandomCasesAgainstBruteForce) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> weight(-3.0, 10.0);
  for (int trial = 0; trial < 3000; ++trial) {
    const int rows = 1 + static_cast<int>(rng() % 6);
    const int cols = 1 + static_cast<int>(rng() % 7);
    const double miss_cost = trial % 2 == 0 ? 4.0 : 1e3;
    std::vector<std::vector<double>> cost(static_cast<std::size_t>(rows),
                                          std::vector<double>(static_cast<std::size_t>(cols)));
    std::vector<AssignmentEdge> edges;
    for (int r = 0; r < rows; ++r) {
      for (int c = 0; c < cols; ++c) {
        double& w = cost[static_cast<std::size_t>(r)][static_cast<std::size_t>(c)];
        w = rng() % 3 == 0 ? kForbidden : weight(rng);
        if (w != kForbidden) edges.push_back({r, c, w});
      }
    }
    std::shuffle(edges.begin(), edges.end(), rng);
    const std::vector<int> chosen = SolveSparseAssignment(rows, cols, edges, miss_cost);
    ASSERT_EQ(chosen.size(), static_cast<std::size_t>(rows));
    ExpectValid(chosen, cost, cols);
    EXPECT_NEAR(AssignmentCost(chosen, edges, miss_cost), BruteForceOptimum(cost, cols, miss_cost),
                1e-9)
        << "trial " << trial << " (" << rows << " x " << cols << ")";
  }
}

// Where greedy nearest neighbour fails: track 0 is nearest to plot 0, but
// taking that leaves track 1 with nothing; the optimum gives track 0 plot 1.
TEST(Assignment, BeatsGreedyNearestNeighbour) {
  const std::vector<AssignmentEdge> edges = {{0, 0, 1.0}, {0, 1, 2.0}, {1, 0, 1.5}};
  const std::vector<int> chosen = SolveSparseAssignment(2, 2, edges, 9.0);
  EXPECT_EQ(chosen, (std::vector<int>{1, 0}));
}

TEST(Assignment, DuplicateEdgesCountTheCheaperOne) {
  const std::vector<AssignmentEdge> edges = {{0, 0, 5.0}, {0, 0, 1.0}};
  const std::vector<int> chosen = SolveSparseAssignment(1, 1, edges, 9.0);
  EXPECT_EQ(chosen, (std::vector<int>{0}));
  EXPECT_EQ(AssignmentCost(chosen, edges, 9.0), 1.0);
}

TEST(Assignment, EmptyAndOutOfRangeInputs) {
  EXPECT_TRUE(SolveSparseAssignment(0, 3, {}, 1.0).empty());
  EXPECT_EQ(SolveSparseAssignment(2, 0, {}, 1.0), (std::vector<int>{-1, -1}));
  const std::vector<AssignmentEdge> bad = {{0, 5, 1.0}};
  EXPECT_THROW(SolveSparseAssignment(1, 2, bad, 1.0), std::invalid_argument);
}

// GNN over random sparse gating graphs (many small components and a few
// large ones): splitting into components loses nothing — the total equals
// one solve of the whole problem — and every chosen pair is a gated one.
TEST(Association, ClustersGiveTheSameTotalAsOneWholeSolve) {
  std::mt19937_64 rng(99);
  std::uniform_real_distribution<double> d2(0.0, 9.21);
  for (int trial = 0; trial < 200; ++trial) {
    const int tracks = 1 + static_cast<int>(rng() % 60);
    const int plots = 1 + static_cast<int>(rng() % 60);
    std::vector<GatedPair> pairs;
    const int n_pairs = static_cast<int>(rng() % 100);
    for (int k = 0; k < n_pairs; ++k) {
      const int t = static_cast<int>(rng() % static_cast<unsigned>(tracks));
      const int p = static_cast<int>(rng() % static_cast<unsigned>(plots));
      const bool duplicate = std::any_of(pairs.begin(), pairs.end(), [&](const GatedPair& q) {
        return q.track == t && q.plot == p;
      });
      if (!duplicate) pairs.push_back({t, p, d2(rng)});
    }
    std::sort(pairs.begin(), pairs.end(), [](const GatedPair& a, const GatedPair& b) {
      return a.track != b.track ? a.track < b.track : a.plot < b.plot;
    });
    const Association a = AssociateGlobalNearestNeighbour(tracks, plots, pairs, 9.21);

    std::vector<AssignmentEdge> edges;
    edges.reserve(pairs.size());
    for (const GatedPair& p : pairs) edges.push_back({p.track, p.plot, p.distance2});
    const std::vector<int> whole = SolveSparseAssignment(tracks, plots, edges, 9.21);
    EXPECT_NEAR(AssignmentCost(a.plot_of_track, edges, 9.21), AssignmentCost(whole, edges, 9.21),
                1e-9);
    for (int t = 0; t < tracks; ++t) {
      const int p = a.plot_of_track[static_cast<std::size_t>(t)];
      if (p < 0) continue;
      EXPECT_EQ(a.track_of_plot[static_cast<std::size_t>(p)], t);
    }
    EXPECT_EQ(a.clusters > 0, !pairs.empty());
  }
}

// Two far-apart groups are two clusters; within each the optimum is taken.
TEST(Association, IndependentGroupsAreSeparateClusters) {
  const std::vector<GatedPair> pairs = {{0, 0, 1.0}, {0, 1, 2.0}, {1, 0, 1.5}, {2, 2, 0.5}};
  const Association a = AssociateGlobalNearestNeighbour(3, 3, pairs, 9.21);
  EXPECT_EQ(a.clusters, 2);
  EXPECT_EQ(a.largest_cluster, 4);
  EXPECT_EQ(a.plot_of_track, (std::vector<int>{1, 0, 2}));
  EXPECT_EQ(a.track_of_plot, (std::vector<int>{1, 0, 2}));
}

// Two tracks and two plots nearly equidistant: swapping costs less than the
// margin more, so both plots are flagged; far apart, neither is. A single
// track choosing between two plots is not a track-to-track ambiguity.
TEST(Association, FlagsAssignmentsThatAnotherTrackCouldTakeAtAlmostTheSameCost) {
  const std::vector<GatedPair> close = {{0, 0, 1.0}, {0, 1, 2.0}, {1, 0, 2.0}, {1, 1, 1.5}};
  const Association a = AssociateGlobalNearestNeighbour(2, 2, close, 9.21, 4.0);
  EXPECT_EQ(a.plot_of_track, (std::vector<int>{0, 1}));
  EXPECT_EQ(a.ambiguous_plot, (std::vector<char>{1, 1}));  // swap costs 4.0 − 2.5 = 1.5 more

  const std::vector<GatedPair> apart = {{0, 0, 0.2}, {0, 1, 7.0}, {1, 0, 8.0}, {1, 1, 0.3}};
  const Association b = AssociateGlobalNearestNeighbour(2, 2, apart, 9.21, 4.0);
  EXPECT_EQ(b.ambiguous_plot, (std::vector<char>{0, 0}));  // swap costs 14.5 more

  const std::vector<GatedPair> clutter = {{0, 0, 1.0}, {0, 1, 1.2}};
  const Association c = AssociateGlobalNearestNeighbour(1, 2, clutter, 9.21, 4.0);
  EXPECT_EQ(c.ambiguous_plot, (std::vector<char>{0, 0}));

  const Association off = AssociateGlobalNearestNeighbour(2, 2, close, 9.21, 0.0);
  EXPECT_EQ(off.ambiguous_plot, (std::vector<char>{0, 0}));
}

}  // namespace
}  // namespace wellclear::tracking
