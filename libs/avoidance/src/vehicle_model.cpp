#include "wellclear/avoidance/vehicle_model.hpp"

#include <cmath>

namespace wellclear::avoidance {

Kinematics StepExact(const Kinematics& state, const Vec2& command, double gain_l, double step_s) {
  const double decay = std::exp(-gain_l * step_s);
  // (1 − e^{−lh}) computed with expm1 so tiny steps keep their precision.
  const double rise = -std::expm1(-gain_l * step_s);
  const Vec2 lag = state.velocity - command;
  return {state.position + command * step_s + lag * (rise / gain_l), command + lag * decay};
}

}  // namespace wellclear::avoidance
