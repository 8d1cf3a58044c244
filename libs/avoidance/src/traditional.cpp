#include "wellclear/avoidance/traditional.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "wellclear/avoidance/functions.hpp"

namespace wellclear::avoidance {
namespace {

// d − R kept kMinDistance_m away from 0 (on the side d is on), so the
// singular gain stays finite and the command saturates at v_m instead.
double OffsetFromSingularity(double d, double inner) {
  const double offset = d - inner;
  if (std::abs(offset) >= kMinDistance_m) return offset;
  return offset < 0.0 ? -kMinDistance_m : kMinDistance_m;
}

// The parameters the traditional command uses (it has no ε or ε_s).
bool PreconditionsHold(const VehicleParams& v, const LawParams& law) {
  return v.max_speed_mps > 0.0 && v.safety_radius_m > 0.0 && law.gamma > 1.0 &&
         law.gamma * v.safety_radius_m < v.avoidance_radius_m && law.k1 > 0.0 && law.k2 > 0.0;
}

}  // namespace

double TraditionalBarrier(double distance_m, const BarrierRange& range, const LawParams& law) {
  if (distance_m >= range.outer_m) return 0.0;
  if (distance_m == range.inner_m) return std::numeric_limits<double>::infinity();
  return law.k2 * Bump(distance_m, range.inner_m, range.outer_m) / (distance_m - range.inner_m);
}

double TraditionalRepulsionGain(double distance_m, const BarrierRange& range,
                                const LawParams& law) {
  if (distance_m >= range.outer_m) return 0.0;
  const double d = std::max(distance_m, kMinDistance_m);
  const double offset = OffsetFromSingularity(d, range.inner_m);
  const double sigma = Bump(d, range.inner_m, range.outer_m);
  const double sigma_prime = BumpDerivative(d, range.inner_m, range.outer_m);
  // −∂V/∂d = k2 (σ − σ' (d − R)) / (d − R)²; σ' ≤ 0 above R, so both terms push.
  return law.k2 * (sigma - sigma_prime * offset) / (offset * offset * d);
}

void ComputeTraditionalCommand(const Vec2& position, const Vec2& waypoint,
                               std::span<const Circle> obstacles, const VehicleParams& vehicle,
                               const LawParams& law, CommandResult& out) {
  if (!PreconditionsHold(vehicle, law)) {
    const Validation v = Validate(law, vehicle);
    throw std::invalid_argument(
        "ComputeTraditionalCommand: " +
        (v.errors.empty() ? std::string("invalid parameters") : v.errors.front().message));
  }
  const double v_m = vehicle.max_speed_mps;
  out.attraction = Sat(law.k1 * (position - waypoint), v_m);
  out.repulsion = Vec2::Zero();
  out.terms.resize(obstacles.size());
  out.active_count = 0;
  out.nearest_index = -1;
  out.nearest_clearance_m = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < obstacles.size(); ++k) {
    const Vec2 offset = position - obstacles[k].centre;
    const double d = offset.norm();
    const BarrierRange range = BarrierRangeFor(vehicle, law, obstacles[k].radius_m);
    ObstacleTerm& term = out.terms[k];
    term.distance_m = d;
    term.clearance_m = d - obstacles[k].radius_m;
    if (term.clearance_m < out.nearest_clearance_m) {
      out.nearest_clearance_m = term.clearance_m;
      out.nearest_index = static_cast<int>(k);
    }
    term.active = d < range.outer_m;
    term.gain = term.active ? TraditionalRepulsionGain(d, range, law) : 0.0;
    if (!term.active) continue;
    out.repulsion += term.gain * offset;
    ++out.active_count;
  }
  out.command = -Sat(out.attraction - out.repulsion, v_m);
}

}  // namespace wellclear::avoidance
