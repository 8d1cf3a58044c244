// Properties 1–3 of the foundation issue: sat, the bump σ and the smooth
// saturation s, each checked on dense grids of inputs.
#include "wellclear/avoidance/functions.hpp"

#include <algorithm>
#include <cmath>
#include <gtest/gtest.h>
#include <numbers>
#include <vector>

namespace wellclear::avoidance {
namespace {

std::vector<double> Grid(double lo, double hi, int n) {
  std::vector<double> out;
  for (int i = 0; i <= n; ++i) out.push_back(lo + (hi - lo) * i / n);
  return out;
}

// 1. sat keeps direction, never exceeds the limit, is the identity inside it.
TEST(Sat, KeepsDirectionBoundsMagnitudeAndIsIdentityInside) {
  for (double limit : {0.1, 1.0, 6.0, 42.0}) {
    for (double angle : Grid(0.0, 2.0 * std::numbers::pi, 72)) {
      for (double magnitude : Grid(0.0, 5.0 * limit, 200)) {
        const Vec2 v = magnitude * Vec2(std::cos(angle), std::sin(angle));
        const Vec2 s = Sat(v, limit);
        EXPECT_LE(s.norm(), limit * (1.0 + 1e-12));
        if (v.squaredNorm() <= limit * limit) {
          EXPECT_EQ(s, v);
        } else {
          // Same direction: parallel (zero cross product) and not reversed.
          EXPECT_NEAR(v.x() * s.y() - v.y() * s.x(), 0.0, 1e-9 * magnitude * limit);
          EXPECT_GT(v.dot(s), 0.0);
          EXPECT_NEAR(s.norm(), limit, 1e-12 * limit);
        }
      }
    }
  }
}

struct BumpCase {
  double d1, d2;
};

// 2. σ is 1 up to d1, 0 from d2, continuous with continuous derivative at
//    both ends, non-increasing.
TEST(Bump, IsOneThenZeroSmoothAtBothEndsAndNonIncreasing) {
  for (BumpCase c :
       {BumpCase{6.0, 7.5}, BumpCase{16.0, 17.5}, BumpCase{0.5, 40.0}, BumpCase{28.0, 32.5}}) {
    const double span = c.d2 - c.d1;
    for (double x : Grid(c.d1 - 2.0 * span, c.d1, 100)) EXPECT_EQ(Bump(x, c.d1, c.d2), 1.0);
    for (double x : Grid(c.d2, c.d2 + 2.0 * span, 100)) EXPECT_EQ(Bump(x, c.d1, c.d2), 0.0);
    // The cubic meets both ends with value and slope: the deviation just
    // inside shrinks as δ² (value) and δ (slope).
    for (double frac : {1e-3, 1e-5, 1e-7}) {
      const double delta = frac * span;
      EXPECT_NEAR(Bump(c.d1 + delta, c.d1, c.d2), 1.0, 4.0 * frac * frac);
      EXPECT_NEAR(Bump(c.d2 - delta, c.d1, c.d2), 0.0, 4.0 * frac * frac);
      EXPECT_NEAR(BumpDerivative(c.d1 + delta, c.d1, c.d2), 0.0, 7.0 * frac / span);
      EXPECT_NEAR(BumpDerivative(c.d2 - delta, c.d1, c.d2), 0.0, 7.0 * frac / span);
    }
    double previous = 1.0;
    for (double x : Grid(c.d1, c.d2, 5000)) {
      const double value = Bump(x, c.d1, c.d2);
      EXPECT_LE(value, previous + 1e-15);
      EXPECT_LE(BumpDerivative(x, c.d1, c.d2), 1e-15);
      previous = value;
    }
    // The evaluated form is the paper's cubic A x³ + B x² + C x + D.
    const BumpCubic k = BumpCoefficients(c.d1, c.d2);
    for (double x : Grid(c.d1, c.d2, 200)) {
      EXPECT_NEAR(Bump(x, c.d1, c.d2), ((k.a * x + k.b) * x + k.c) * x + k.d, 1e-9);
      EXPECT_NEAR(BumpDerivative(x, c.d1, c.d2), (3.0 * k.a * x + 2.0 * k.b) * x + k.c,
                  1e-9 / span);
    }
    // The printed derivative is the derivative of the printed cubic.
    for (double x : Grid(c.d1 + 0.01 * span, c.d2 - 0.01 * span, 200)) {
      const double h = 1e-6 * span;
      const double numeric = (Bump(x + h, c.d1, c.d2) - Bump(x - h, c.d1, c.d2)) / (2.0 * h);
      EXPECT_NEAR(BumpDerivative(x, c.d1, c.d2), numeric, 1e-6 / span + 1e-6 * std::abs(numeric));
    }
  }
}

double SupDeviationFromMin(double epsilon_s) {
  double sup = 0.0;
  for (double x : Grid(0.0, 3.0, 300000)) {
    sup = std::max(sup, std::min(x, 1.0) - SmoothSat(x, epsilon_s));
  }
  return sup;
}

// 3. s is continuous with continuous derivative at x1 and x2,
//    s(x) ≤ min(x, 1), |s'| ≤ 1, and sup|min(x,1) − s| shrinks with ε_s.
TEST(SmoothSat, IsC1BelowMinWithBoundedSlopeAndConvergesToMin) {
  for (double eps : {0.001, 0.01, 0.1, 0.5, 1.0, kMaxEpsilonS}) {
    const SmoothSatKnots k = SmoothSatKnotsFor(eps);
    ASSERT_GE(k.x1, -1e-12) << "eps_s = " << eps;
    for (double delta : {1e-6, 1e-9}) {
      const double h = delta * eps;
      // Values agree from both sides of each knot.
      EXPECT_NEAR(SmoothSat(k.x1 - h, eps), SmoothSat(k.x1 + h, eps), 3.0 * h);
      EXPECT_NEAR(SmoothSat(k.x2 - h, eps), SmoothSat(k.x2 + h, eps), 3.0 * h);
      // Slopes agree: 1 on both sides of x1, 0 on both sides of x2.
      EXPECT_NEAR(SmoothSatDerivative(k.x1 + h, eps), 1.0, 1e-3);
      EXPECT_EQ(SmoothSatDerivative(k.x1 - h, eps), 1.0);
      EXPECT_NEAR(SmoothSatDerivative(k.x2 - h, eps), 0.0, 1e-3);
      EXPECT_EQ(SmoothSatDerivative(k.x2 + h, eps), 0.0);
    }
    for (double x : Grid(0.0, 4.0, 40000)) {
      const double s = SmoothSat(x, eps);
      EXPECT_LE(s, std::min(x, 1.0) + 1e-15) << "x = " << x << ", eps_s = " << eps;
      EXPECT_LE(std::abs(SmoothSatDerivative(x, eps)), 1.0 + 1e-12);
    }
  }
  double previous = SupDeviationFromMin(1.0);
  for (double eps : {0.5, 0.1, 0.01, 0.001}) {
    const double sup = SupDeviationFromMin(eps);
    EXPECT_LT(sup, previous) << "eps_s = " << eps;
    EXPECT_LT(sup, eps) << "eps_s = " << eps;
    previous = sup;
  }
}

TEST(FilteredPosition, IsPositionPlusVelocityOverL) {
  EXPECT_EQ(FilteredPosition(Vec2(1.0, 2.0), Vec2(5.0, -10.0), 5.0), Vec2(2.0, 0.0));
}

}  // namespace
}  // namespace wellclear::avoidance
