#pragma once

// The multicopter model of paper eq. (1) at altitude hold:
// p' = v, v' = −l (v − v_c).

#include "wellclear/core/vec2.hpp"

namespace wellclear::avoidance {

struct Kinematics {
  Vec2 position = Vec2::Zero();  ///< p, m
  Vec2 velocity = Vec2::Zero();  ///< v, m/s
};

/// Exact solution of eq. (1) for a command v_c held over a step of h seconds
/// (DESIGN.md §4): v(t+h) = v_c + (v − v_c) e^{−lh},
/// p(t+h) = p + v_c h + (v − v_c)(1 − e^{−lh})/l.
/// Preconditions: l > 0, h ≥ 0.
Kinematics StepExact(const Kinematics& state, const Vec2& command, double gain_l, double step_s);

}  // namespace wellclear::avoidance
