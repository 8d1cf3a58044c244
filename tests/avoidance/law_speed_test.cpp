// The fused command loop of law.cpp computes what the law computed before it
// (law_reference.hpp): command, repulsion and every obstacle's term within
// 1e-12 relative, over random obstacles in every regime of the barrier —
// outside the avoidance area, in the bump, on the arc of s, deep in the
// safety area and at the distance floor — and for several parameter sets.
#include <algorithm>
#include <cmath>
#include <gtest/gtest.h>
#include <random>
#include <vector>

#include "law_reference.hpp"

namespace wellclear::avoidance {
namespace {

constexpr double kRelative = 1e-12;

void ExpectClose(double fast, double reference, const char* what, int trial) {
  EXPECT_NEAR(fast, reference, kRelative * std::max(1.0, std::abs(reference)))
      << what << ", trial " << trial;
}

struct Case {
  VehicleParams vehicle;
  LawParams law;
};

std::vector<Case> Cases() {
  LawParams soft;
  soft.epsilon = 1e-2;
  soft.epsilon_s = 0.5;
  soft.gamma = 1.05;
  soft.k2 = 3.0;
  return {{{6.0, 5.0, 5.0, 7.5}, LawParams{}},
          {{5.0, 5.0, 15.0, 22.5}, LawParams{}},
          {{12.0, 2.0, 3.0, 30.0}, soft}};
}

TEST(LawSpeed, FusedLoopEqualsTheReferenceInEveryRegime) {
  std::mt19937_64 rng(11);
  int trial = 0;
  for (const Case& c : Cases()) {
    const double reach = c.vehicle.avoidance_radius_m + 12.0;
    std::uniform_real_distribution<double> radius(0.0, 10.0), unit(0.0, 1.0), angle(0.0, 6.3);
    for (int n : {1, 3, 10, 100}) {
      for (int repeat = 0; repeat < 50; ++repeat, ++trial) {
        // Given obstacles at distances spread from 0 to beyond r_a + r_k,
        // some exactly on the vehicle and some a hair off it
        const Vec2 xi(unit(rng) * 100.0, unit(rng) * 100.0);
        std::vector<FilteredObstacle> obstacles;
        for (int k = 0; k < n; ++k) {
          const double pick = unit(rng);
          const double d = pick < 0.05   ? 0.0
                           : pick < 0.1  ? 1e-9 * unit(rng)
                           : pick < 0.55 ? reach * unit(rng)
                                         : reach * (1.0 + 3.0 * unit(rng));
          const double a = angle(rng);
          obstacles.push_back({xi + d * Vec2(std::cos(a), std::sin(a)), radius(rng)});
        }
        const Vec2 waypoint(unit(rng) * 500.0, unit(rng) * 500.0);
        // When both compute the command
        CommandResult fast, reference;
        ComputeCommand(xi, waypoint, obstacles, c.vehicle, c.law, fast);
        reference::ComputeCommand(xi, waypoint, obstacles, c.vehicle, c.law, reference);
        // Then they agree
        ExpectClose(fast.command.x(), reference.command.x(), "command x", trial);
        ExpectClose(fast.command.y(), reference.command.y(), "command y", trial);
        EXPECT_EQ(fast.attraction, reference.attraction);
        EXPECT_EQ(fast.active_count, reference.active_count);
        EXPECT_EQ(fast.nearest_index, reference.nearest_index);
        EXPECT_EQ(fast.nearest_clearance_m, reference.nearest_clearance_m);
        ASSERT_EQ(fast.terms.size(), reference.terms.size());
        // The repulsion sums gains up to ~1e12 (deep inside): relative to
        // the largest term.
        double largest = 1.0;
        for (const ObstacleTerm& t : reference.terms) {
          largest = std::max(largest, t.gain * t.distance_m);
        }
        EXPECT_NEAR(fast.repulsion.x(), reference.repulsion.x(), kRelative * largest);
        EXPECT_NEAR(fast.repulsion.y(), reference.repulsion.y(), kRelative * largest);
        for (std::size_t k = 0; k < fast.terms.size(); ++k) {
          EXPECT_EQ(fast.terms[k].active, reference.terms[k].active);
          EXPECT_EQ(fast.terms[k].distance_m, reference.terms[k].distance_m);
          ExpectClose(fast.terms[k].gain, reference.terms[k].gain, "gain", trial);
        }
        if (::testing::Test::HasFailure()) return;
      }
    }
  }
}

}  // namespace
}  // namespace wellclear::avoidance
