#include "wellclear/avoidance/vehicle_model.hpp"

#include <cmath>

namespace wellclear::avoidance {

ExactStep ExactStepFor(double gain_l, double step_s) {
  const double rise = -std::expm1(-gain_l * step_s);
  return {step_s, std::exp(-gain_l * step_s), rise / gain_l};
}

}  // namespace wellclear::avoidance
