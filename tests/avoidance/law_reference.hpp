#pragma once

// The velocity command as it was before the fused loop of law.cpp: each
// obstacle's gain from the public RepulsionGain (eq. 21 through
// BarrierDerivative), Eigen vectors throughout. The speed test holds the
// fast ComputeCommand to it, and tests/perf/avoidance_bench.cpp times it as
// the baseline.

#include <limits>
#include <span>

#include "wellclear/avoidance/functions.hpp"
#include "wellclear/avoidance/law.hpp"

namespace wellclear::avoidance::reference {

inline void ComputeCommand(const Vec2& filtered_position, const Vec2& waypoint,
                           std::span<const FilteredObstacle> obstacles,
                           const VehicleParams& vehicle, const LawParams& law, CommandResult& out) {
  const double v_m = vehicle.max_speed_mps;
  out.attraction = Sat(law.k1 * (filtered_position - waypoint), v_m);
  out.repulsion = Vec2::Zero();
  out.terms.resize(obstacles.size());
  out.active_count = 0;
  out.nearest_index = -1;
  out.nearest_clearance_m = std::numeric_limits<double>::infinity();
  const double inner_base = law.gamma * vehicle.safety_radius_m;
  for (std::size_t k = 0; k < obstacles.size(); ++k) {
    const FilteredObstacle& obstacle = obstacles[k];
    const Vec2 offset = filtered_position - obstacle.filtered_position;
    const double d = offset.norm();
    ObstacleTerm& term = out.terms[k];
    term.distance_m = d;
    term.clearance_m = d - obstacle.radius_m;
    if (term.clearance_m < out.nearest_clearance_m) {
      out.nearest_clearance_m = term.clearance_m;
      out.nearest_index = static_cast<int>(k);
    }
    const double outer = vehicle.avoidance_radius_m + obstacle.radius_m;
    term.active = d < outer;
    if (!term.active) {
      term.gain = 0.0;
      continue;
    }
    term.gain = RepulsionGain(d, {inner_base + obstacle.radius_m, outer}, law);
    out.repulsion += term.gain * offset;
    ++out.active_count;
  }
  out.command = -Sat(out.attraction - out.repulsion, v_m);
}

}  // namespace wellclear::avoidance::reference
