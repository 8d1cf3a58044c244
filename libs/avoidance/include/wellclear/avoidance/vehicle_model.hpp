#pragma once

// The multicopter model of paper eq. (1) at altitude hold:
// p' = v, v' = −l (v − v_c).

#include "wellclear/core/vec2.hpp"

namespace wellclear::avoidance {

struct Kinematics {
  Vec2 position = Vec2::Zero();  ///< p, m
  Vec2 velocity = Vec2::Zero();  ///< v, m/s
};

/// The factors of StepExact for one l and h: a simulator that steps a
/// vehicle many times computes them (two exponentials) once.
struct ExactStep {
  double step_s = 0.0;       ///< h
  double decay = 1.0;        ///< e^{−lh}
  double rise_over_l = 0.0;  ///< (1 − e^{−lh})/l, with expm1 so tiny steps keep their precision
};
/// Preconditions: l > 0, h ≥ 0.
ExactStep ExactStepFor(double gain_l, double step_s);

/// Exact solution of eq. (1) for a command v_c held over a step of h seconds
/// (DESIGN.md §4): v(t+h) = v_c + (v − v_c) e^{−lh},
/// p(t+h) = p + v_c h + (v − v_c)(1 − e^{−lh})/l.
inline Kinematics StepExact(const Kinematics& state, const Vec2& command, const ExactStep& step) {
  const Vec2 lag = state.velocity - command;
  return {state.position + command * step.step_s + lag * step.rise_over_l,
          command + lag * step.decay};
}

/// The same for one step. Preconditions: l > 0, h ≥ 0.
inline Kinematics StepExact(const Kinematics& state, const Vec2& command, double gain_l,
                            double step_s) {
  return StepExact(state, command, ExactStepFor(gain_l, step_s));
}

}  // namespace wellclear::avoidance
