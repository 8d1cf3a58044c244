// Property 8 of the foundation issue (paper Proposition 1) and the exact
// discretisation of DESIGN.md §4.
#include "wellclear/avoidance/vehicle_model.hpp"

#include <cmath>
#include <gtest/gtest.h>
#include <numbers>
#include <random>

#include "wellclear/avoidance/functions.hpp"

namespace wellclear::avoidance {
namespace {

// 8. Proposition 1: from ‖v(0)‖ ≤ v_m, the model driven by saturated
//    commands keeps ‖v‖ ≤ v_m — for any command sequence, any step.
TEST(VehicleModel, SaturatedCommandsKeepSpeedWithinTheLimit) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (double v_m : {1.0, 6.0, 10.0}) {
    for (double l : {0.5, 5.0, 50.0}) {
      for (double h : {0.001, 0.01, 0.1, 1.0}) {
        const double angle = std::numbers::pi * unit(rng);
        Kinematics state{Vec2(0.0, 0.0), v_m * Vec2(std::cos(angle), std::sin(angle))};
        for (int step = 0; step < 2000; ++step) {
          const Vec2 raw = 100.0 * Vec2(unit(rng), unit(rng));  // wild, unsaturated
          state = StepExact(state, Sat(raw, v_m), l, h);
          ASSERT_LE(state.velocity.norm(), v_m * (1.0 + 1e-12))
              << "v_m " << v_m << " l " << l << " h " << h << " step " << step;
        }
      }
    }
  }
}

// The step is the exact solution: composing many small steps equals one
// large step, and it agrees with the closed form p(t), v(t).
TEST(VehicleModel, ExactStepComposesAndMatchesTheClosedForm) {
  const Kinematics start{Vec2(1.0, -2.0), Vec2(3.0, 4.0)};
  const Vec2 command(-5.0, 1.0);
  const double l = 5.0, t = 0.7;
  Kinematics many = start;
  for (int i = 0; i < 700; ++i) many = StepExact(many, command, l, t / 700);
  const Kinematics one = StepExact(start, command, l, t);
  EXPECT_NEAR((many.position - one.position).norm(), 0.0, 1e-12);
  EXPECT_NEAR((many.velocity - one.velocity).norm(), 0.0, 1e-12);
  const Vec2 v_t = command + (start.velocity - command) * std::exp(-l * t);
  const Vec2 p_t =
      start.position + command * t + (start.velocity - command) * (1.0 - std::exp(-l * t)) / l;
  EXPECT_NEAR((one.velocity - v_t).norm(), 0.0, 1e-12);
  EXPECT_NEAR((one.position - p_t).norm(), 0.0, 1e-12);
  // ξ' = v_c (paper eq. 6): the filtered position moves exactly with the command.
  const Vec2 xi_start = FilteredPosition(start.position, start.velocity, l);
  const Vec2 xi_end = FilteredPosition(one.position, one.velocity, l);
  EXPECT_NEAR((xi_end - xi_start - command * t).norm(), 0.0, 1e-12);
}

}  // namespace
}  // namespace wellclear::avoidance
