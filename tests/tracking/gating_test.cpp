// Mahalanobis gating at the χ² boundary, and the grid search against brute
// force.
#include "wellclear/tracking/gating.hpp"

#include <cmath>
#include <gtest/gtest.h>
#include <random>
#include <vector>

#include "wellclear/tracking/kalman.hpp"

namespace wellclear::tracking {
namespace {

std::vector<GatedPair> BruteForce(const std::vector<GaussianPoint>& tracks,
                                  const std::vector<GaussianPoint>& plots, double gate) {
  std::vector<GatedPair> out;
  for (std::size_t i = 0; i < tracks.size(); ++i) {
    for (std::size_t j = 0; j < plots.size(); ++j) {
      const double d2 = MahalanobisSquared(plots[j].position - tracks[i].position,
                                           tracks[i].covariance + plots[j].covariance);
      if (d2 <= gate) out.push_back({static_cast<int>(i), static_cast<int>(j), d2});
    }
  }
  return out;
}

TEST(Gating, TheNinetyNinePercentQuantilesAreTheChiSquareOnes) {
  // χ²₂ has CDF 1 − e^{−g/2}: g = −2 ln 0.01.
  EXPECT_NEAR(kGate99Percent2Dof, -2.0 * std::log(0.01), 1e-4);
  // χ²₄: CDF 1 − e^{−g/2}(1 + g/2).
  const double g = kGate99Percent4Dof;
  EXPECT_NEAR(1.0 - std::exp(-g / 2.0) * (1.0 + g / 2.0), 0.99, 1e-6);
}

// Given a track with P = 3 I and plots with R = I, S = 4 I and d² = ‖ν‖²/4:
// a plot at √(4 g) · (1 ∓ 1e-9) along a diagonal is just inside / outside.
TEST(Gating, AcceptsJustInsideAndRejectsJustOutsideTheChiSquareGate) {
  const double g = kGate99Percent2Dof;
  const Vec2 direction = Vec2(1.0, 1.0).normalized();
  const double boundary = std::sqrt(4.0 * g);
  const std::vector<GaussianPoint> tracks = {{Vec2(100.0, -50.0), 3.0 * Mat2::Identity()}};
  const std::vector<GaussianPoint> plots = {
      {tracks[0].position + direction * boundary * (1.0 - 1e-9), Mat2::Identity()},
      {tracks[0].position + direction * boundary * (1.0 + 1e-9), Mat2::Identity()},
      {tracks[0].position - direction * boundary * (1.0 - 1e-9), Mat2::Identity()}};
  const std::vector<GatedPair> pairs = FindGatedPairs(tracks, plots, g);
  ASSERT_EQ(pairs.size(), 2U);
  EXPECT_EQ(pairs[0].plot, 0);
  EXPECT_EQ(pairs[1].plot, 2);
  EXPECT_NEAR(pairs[0].distance2, g, 1e-6);
}

// The gate is an ellipse, not a circle: with P elongated along x, a plot
// 10 m east passes and one 10 m north does not.
TEST(Gating, TheGateFollowsTheCovarianceShape) {
  const std::vector<GaussianPoint> tracks = {{Vec2::Zero(), Mat2{{30.0, 0.0}, {0.0, 1.0}}}};
  const std::vector<GaussianPoint> plots = {{Vec2(10.0, 0.0), Mat2::Identity()},
                                            {Vec2(0.0, 10.0), Mat2::Identity()}};
  const std::vector<GatedPair> pairs = FindGatedPairs(tracks, plots, kGate99Percent2Dof);
  ASSERT_EQ(pairs.size(), 1U);
  EXPECT_EQ(pairs[0].plot, 0);
  EXPECT_NEAR(pairs[0].distance2, 100.0 / 31.0, 1e-12);
}

Mat2 RandomCovariance(std::mt19937_64& rng, double min_sigma, double max_sigma) {
  std::uniform_real_distribution<double> sigma(min_sigma, max_sigma);
  std::uniform_real_distribution<double> angle(0.0, 3.14159);
  const double a = angle(rng);
  Eigen::Matrix2d rotation;
  rotation << std::cos(a), -std::sin(a), std::sin(a), std::cos(a);
  const double s1 = sigma(rng);
  const double s2 = sigma(rng);
  return rotation * Eigen::Vector2d(s1 * s1, s2 * s2).asDiagonal() * rotation.transpose();
}

// Random sets with clusters, rotated covariances of very different sizes (a
// few huge ones take the all-plots path), negative coordinates, and several
// cell sizes: the grid finds exactly the brute-force pairs with the same d².
TEST(Gating, GridSearchReturnsTheBruteForcePairsOnRandomSets) {
  std::mt19937_64 rng(20240607);
  for (int trial = 0; trial < 60; ++trial) {
    std::uniform_real_distribution<double> coordinate(-500.0, 500.0);
    std::normal_distribution<double> jitter(0.0, 8.0);
    std::vector<Vec2> centres;
    centres.reserve(6);
    for (int c = 0; c < 6; ++c) centres.emplace_back(coordinate(rng), coordinate(rng));
    auto near_a_centre = [&] {
      const Vec2& c = centres[static_cast<std::size_t>(rng() % centres.size())];
      return Vec2(c.x() + jitter(rng), c.y() + jitter(rng));
    };
    std::vector<GaussianPoint> tracks;
    const int n_tracks = 1 + static_cast<int>(rng() % 80);
    for (int i = 0; i < n_tracks; ++i) {
      const bool huge = rng() % 20 == 0;
      tracks.push_back({near_a_centre(), RandomCovariance(rng, 0.5, huge ? 200.0 : 6.0)});
    }
    std::vector<GaussianPoint> plots;
    const int n_plots = 1 + static_cast<int>(rng() % 120);
    for (int j = 0; j < n_plots; ++j) {
      const Vec2 p = rng() % 4 == 0 ? Vec2(coordinate(rng), coordinate(rng)) : near_a_centre();
      plots.push_back({p, RandomCovariance(rng, 0.5, 4.0)});
    }
    const std::vector<GatedPair> expected = BruteForce(tracks, plots, kGate99Percent2Dof);
    for (const double cell : {0.0, 0.7, 5.0, 40.0, 5000.0}) {
      const std::vector<GatedPair> found =
          FindGatedPairs(tracks, plots, kGate99Percent2Dof, {cell});
      ASSERT_EQ(found.size(), expected.size()) << "trial " << trial << " cell " << cell;
      for (std::size_t k = 0; k < found.size(); ++k) {
        EXPECT_EQ(found[k].track, expected[k].track);
        EXPECT_EQ(found[k].plot, expected[k].plot);
        EXPECT_DOUBLE_EQ(found[k].distance2, expected[k].distance2);
      }
    }
  }
}

TEST(Gating, NoTracksOrNoPlotsGiveNoPairs) {
  const std::vector<GaussianPoint> one = {{Vec2::Zero(), Mat2::Identity()}};
  EXPECT_TRUE(FindGatedPairs({}, one, 9.0).empty());
  EXPECT_TRUE(FindGatedPairs(one, {}, 9.0).empty());
}

}  // namespace
}  // namespace wellclear::tracking
