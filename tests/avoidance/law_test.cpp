// Properties 4, 5 and 9 of the foundation issue: the barrier V of paper
// eq. (17), its repulsion gain a = −(∂V/∂d)/d (eq. 21), and the parameter
// constraints of DESIGN.md §4.
#include "wellclear/avoidance/law.hpp"

#include <algorithm>
#include <cmath>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <limits>
#include <vector>

#include "wellclear/avoidance/functions.hpp"

namespace wellclear::avoidance {
namespace {

using ::testing::HasSubstr;

struct Case {
  VehicleParams vehicle;
  LawParams law;
  double obstacle_radius_m;
};

// The paper's vehicles (§V-A) with several obstacle sizes and law variants.
std::vector<Case> Cases() {
  const VehicleParams paper{6.0, 5.0, 5.0, 7.5};
  const VehicleParams super_conflict{5.0, 5.0, 15.0, 22.5};
  LawParams wide_eps_s;
  wide_eps_s.epsilon_s = 0.5;
  LawParams large_gamma;
  large_gamma.gamma = 1.4;
  LawParams soft;
  soft.epsilon = 1e-2;
  soft.k2 = 3.0;
  return {{paper, {}, 10.0},          {paper, {}, 0.0},          {super_conflict, {}, 15.0},
          {paper, wide_eps_s, 10.0},  {paper, large_gamma, 2.0}, {paper, soft, 40.0},
          {super_conflict, soft, 0.5}};
}

std::vector<double> Distances(const BarrierRange& range) {
  std::vector<double> out;
  for (double d = 1e-9; d < 1e-3; d *= 1.5) out.push_back(d);  // d → 0⁺
  const int n = 20000;
  for (int i = 1; i <= n; ++i) out.push_back(1.5 * range.outer_m * i / n);
  std::sort(out.begin(), out.end());
  return out;
}

// 4. V is non-increasing in d; V = 0 and a = 0 for d ≥ r_a + r_k; a ≥ 0,
//    finite and not NaN everywhere, including inside the safety area and as
//    d → 0⁺.
TEST(Barrier, NonIncreasingVanishesOutsideAndGainIsFiniteNonNegative) {
  for (const Case& c : Cases()) {
    const BarrierRange range = BarrierRangeFor(c.vehicle, c.law, c.obstacle_radius_m);
    double previous = std::numeric_limits<double>::infinity();
    for (double d : Distances(range)) {
      const double v = Barrier(d, range, c.law);
      const double a = RepulsionGain(d, range, c.law);
      EXPECT_FALSE(std::isnan(v)) << "d = " << d;
      EXPECT_LE(v, previous) << "d = " << d;
      EXPECT_TRUE(std::isfinite(a)) << "d = " << d;
      EXPECT_GE(a, 0.0) << "d = " << d;
      EXPECT_LE(BarrierDerivative(d, range, c.law), 0.0) << "d = " << d;
      if (d >= range.outer_m) {
        EXPECT_EQ(v, 0.0) << "d = " << d;
        EXPECT_EQ(a, 0.0) << "d = " << d;
      } else {
        EXPECT_GT(v, 0.0) << "d = " << d;  // Property (ii): V = 0 only outside
      }
      previous = v;
    }
    EXPECT_TRUE(std::isfinite(RepulsionGain(0.0, range, c.law)));
  }
}

// Property (iii): inside the safety area V ≈ k2/(ε d), so a ≈ k2/(ε d³)
// (Remark 5).
TEST(Barrier, InsideTheSafetyAreaTheGainIsK2OverEpsilonDCubed) {
  for (const Case& c : Cases()) {
    const BarrierRange range = BarrierRangeFor(c.vehicle, c.law, c.obstacle_radius_m);
    const double x1 = SmoothSatKnotsFor(c.law.epsilon_s).x1;
    for (double d : {1e-3, 0.1, 0.5 * x1 * range.inner_m, 0.99 * x1 * range.inner_m}) {
      const double expected = c.law.k2 / (c.law.epsilon * d * d * d);
      EXPECT_NEAR(RepulsionGain(d, range, c.law), expected, 1e-9 * expected) << "d = " << d;
    }
  }
}

// 5. The analytic a matches −(dV/dd)/d by central differences.
TEST(Barrier, AnalyticGainMatchesCentralDifferences) {
  for (const Case& c : Cases()) {
    const BarrierRange range = BarrierRangeFor(c.vehicle, c.law, c.obstacle_radius_m);
    const SmoothSatKnots knots = SmoothSatKnotsFor(c.law.epsilon_s);
    const std::vector<double> kinks = {range.inner_m * knots.x1, range.inner_m * knots.x2,
                                       range.inner_m, range.outer_m};
    for (double d : Distances(range)) {
      if (d < 1e-3 || d >= range.outer_m) continue;
      const double h = 1e-6 * d;
      bool near_kink = false;
      for (double k : kinks) near_kink = near_kink || std::abs(d - k) < 20.0 * h;
      if (near_kink) continue;  // C¹ only there: differences see the kink
      const double numeric =
          -(Barrier(d + h, range, c.law) - Barrier(d - h, range, c.law)) / (2.0 * h) / d;
      const double analytic = RepulsionGain(d, range, c.law);
      EXPECT_NEAR(analytic, numeric, 1e-5 * std::abs(numeric) + 1e-9) << "d = " << d;
    }
  }
}

// 9. Every parameter constraint is rejected with its message.
struct Violation {
  const char* what;
  LawParams law;
  VehicleParams vehicle;
  const char* message;
};

TEST(Validate, RejectsEachViolatedConstraintNamingParameterAndValue) {
  const VehicleParams good{6.0, 5.0, 5.0, 7.5};
  auto law_with = [](auto edit) {
    LawParams p;
    edit(p);
    return p;
  };
  auto vehicle_with = [&](auto edit) {
    VehicleParams v = good;
    edit(v);
    return v;
  };
  const std::vector<Violation> violations = {
      {"gamma = 1", law_with([](LawParams& p) { p.gamma = 1.0; }), good, "gamma = 1: must be > 1"},
      {"gamma r_s >= r_a",
       {},
       vehicle_with([](VehicleParams& v) { v.avoidance_radius_m = 5.5; }),
       "avoidance_radius_m = 5.5: must be > gamma * safety_radius_m = 1.2 * 5 = 6"},
      {"epsilon = 0", law_with([](LawParams& p) { p.epsilon = 0.0; }), good,
       "epsilon = 0: must be > 0"},
      {"epsilon < 0", law_with([](LawParams& p) { p.epsilon = -1e-3; }), good,
       "epsilon = -0.001: must be > 0"},
      {"epsilon_s = 0", law_with([](LawParams& p) { p.epsilon_s = 0.0; }), good,
       "epsilon_s = 0: must be in (0, 3.41421"},
      {"epsilon_s too large", law_with([](LawParams& p) { p.epsilon_s = 3.5; }), good,
       "epsilon_s = 3.5: must be in (0, 3.41421"},
      {"v_m = 0",
       {},
       vehicle_with([](VehicleParams& v) { v.max_speed_mps = 0.0; }),
       "max_speed_mps = 0: must be > 0"},
      {"l < 0",
       {},
       vehicle_with([](VehicleParams& v) { v.gain_l = -5.0; }),
       "gain_l = -5: must be > 0"},
      {"k1 = 0", law_with([](LawParams& p) { p.k1 = 0.0; }), good, "k1 = 0: must be > 0"},
      {"k2 NaN", law_with([](LawParams& p) { p.k2 = std::nan(""); }), good,
       "k2 = nan: must be > 0"},
      {"r_s = 0",
       {},
       vehicle_with([](VehicleParams& v) { v.safety_radius_m = 0.0; }),
       "safety_radius_m = 0: must be > 0"},
  };
  for (const Violation& v : violations) {
    const Validation result = Validate(v.law, v.vehicle);
    ASSERT_EQ(result.errors.size(), 1u) << v.what;
    EXPECT_THAT(result.errors.front().message, HasSubstr(v.message)) << v.what;
    EXPECT_EQ(result.errors.front().field,
              std::string(v.message).substr(0, std::string(v.message).find(' ')));
    EXPECT_THROW(ComputeCommand(Vec2::Zero(), Vec2::Zero(), {}, v.vehicle, v.law),
                 std::invalid_argument)
        << v.what;
  }
  EXPECT_TRUE(Validate({}, good).ok());
  // Small obstacles: k2/(eps R^2) = 1e4/6^2 = 278 m/s > 10 v_m, no warning.
  EXPECT_TRUE(Validate({}, good, 0.0).warnings.empty());
}

// Infinity is not a gain, speed or radius (issue 17: every check of
// wellclear/core/checks.hpp rejects it); `> 0` alone used to let it through.
TEST(Validate, RejectsInfinityInEveryPositiveParameter) {
  const double inf = std::numeric_limits<double>::infinity();
  const VehicleParams good{6.0, 5.0, 5.0, 7.5};
  LawParams k1_inf;
  k1_inf.k1 = inf;
  VehicleParams v_m_inf = good;
  v_m_inf.max_speed_mps = inf;
  VehicleParams r_a_inf = good;
  r_a_inf.avoidance_radius_m = inf;
  EXPECT_EQ(Validate(k1_inf, good).errors.at(0).message, "k1 = inf: must be > 0");
  EXPECT_EQ(Validate({}, v_m_inf).errors.at(0).message, "max_speed_mps = inf: must be > 0");
  EXPECT_EQ(Validate({}, r_a_inf).errors.at(0).field, "avoidance_radius_m");
}

// The ε warning of DESIGN.md §4: with ε = 1e-2 and r_k = 40 m the push at
// the safety-area edge cannot dominate v_m.
TEST(Validate, WarnsWhenEpsilonIsTooLargeForTheObstacles) {
  LawParams law;
  law.epsilon = 1e-2;
  const Validation result = Validate(law, {6.0, 5.0, 5.0, 7.5}, 40.0);
  EXPECT_TRUE(result.ok());
  ASSERT_EQ(result.warnings.size(), 1u);
  EXPECT_THAT(result.warnings.front().message, HasSubstr("epsilon = 0.01 is large"));
  EXPECT_EQ(result.warnings.front().field, "epsilon");
  EXPECT_TRUE(IsLawParameter("epsilon"));
  EXPECT_FALSE(IsLawParameter("gain_l"));
}

}  // namespace
}  // namespace wellclear::avoidance
