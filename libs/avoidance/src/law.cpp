#include "wellclear/avoidance/law.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "wellclear/avoidance/functions.hpp"

namespace wellclear::avoidance {
namespace {

std::string Describe(const char* name, double value) {
  std::ostringstream out;
  out << name << " = " << value;
  return out.str();
}

// Denominator of eq. (17), g(d) = (1 + ε) d − R s(d/R, ε_s), and its
// derivative. Below the first knot s(x) = x, so g = ε d exactly: written that
// way it avoids the cancellation of (1 + ε) d − d deep inside the safety area.
struct Denominator {
  double value;
  double derivative;
};

Denominator BarrierDenominator(double d, double inner, const LawParams& law) {
  const double x = d / inner;
  if (x <= SmoothSatKnotsFor(law.epsilon_s).x1) return {law.epsilon * d, law.epsilon};
  return {(1.0 + law.epsilon) * d - inner * SmoothSat(x, law.epsilon_s),
          (1.0 + law.epsilon) - SmoothSatDerivative(x, law.epsilon_s)};
}

bool PreconditionsHold(const VehicleParams& v, const LawParams& law) {
  return v.max_speed_mps > 0.0 && v.gain_l > 0.0 && v.safety_radius_m > 0.0 && law.gamma > 1.0 &&
         law.gamma * v.safety_radius_m < v.avoidance_radius_m && law.epsilon > 0.0 &&
         law.epsilon_s > 0.0 && law.epsilon_s <= kMaxEpsilonS && law.k1 > 0.0 && law.k2 > 0.0;
}

}  // namespace

bool IsLawParameter(std::string_view name) {
  return name == "k1" || name == "k2" || name == "epsilon" || name == "epsilon_s" ||
         name == "gamma";
}

Validation Validate(const LawParams& law, const VehicleParams& vehicle,
                    double largest_obstacle_radius_m) {
  Validation result;
  auto require = [&](bool ok, std::string message) {
    // Every message starts with the parameter it is about ("gamma = 0.9: ...").
    if (!ok) result.errors.push_back({message.substr(0, message.find(' ')), std::move(message)});
  };
  // Written as !(x > 0) style checks so NaN fails every one of them.
  require(law.k1 > 0.0, Describe("k1", law.k1) + ": must be > 0");
  require(law.k2 > 0.0, Describe("k2", law.k2) + ": must be > 0");
  require(law.epsilon > 0.0, Describe("epsilon", law.epsilon) + ": must be > 0");
  require(law.epsilon_s > 0.0 && law.epsilon_s <= kMaxEpsilonS,
          Describe("epsilon_s", law.epsilon_s) + ": must be in (0, " +
              std::to_string(kMaxEpsilonS) + "] (tan67.5°/(tan67.5° sin45° − 1))");
  require(law.gamma > 1.0, Describe("gamma", law.gamma) + ": must be > 1");
  require(vehicle.max_speed_mps > 0.0,
          Describe("max_speed_mps", vehicle.max_speed_mps) + ": must be > 0");
  require(vehicle.gain_l > 0.0, Describe("gain_l", vehicle.gain_l) + ": must be > 0");
  require(vehicle.safety_radius_m > 0.0,
          Describe("safety_radius_m", vehicle.safety_radius_m) + ": must be > 0");
  if (law.gamma > 1.0 && vehicle.safety_radius_m > 0.0) {
    std::ostringstream out;
    out << "avoidance_radius_m = " << vehicle.avoidance_radius_m
        << ": must be > gamma * safety_radius_m = " << law.gamma << " * " << vehicle.safety_radius_m
        << " = " << law.gamma * vehicle.safety_radius_m;
    require(law.gamma * vehicle.safety_radius_m < vehicle.avoidance_radius_m, out.str());
  }
  if (result.ok()) {
    const double inner = law.gamma * vehicle.safety_radius_m + largest_obstacle_radius_m;
    const double push = law.k2 / (law.epsilon * inner * inner);
    if (push < 10.0 * vehicle.max_speed_mps) {
      std::ostringstream out;
      out << "epsilon = " << law.epsilon
          << " is large: the push at the safety area edge, k2/(eps R^2) = " << push
          << " m/s with R = gamma r_s + r_k = " << inner
          << " m, is below 10 v_m = " << 10.0 * vehicle.max_speed_mps
          << " m/s: inside the safety area the push may not dominate the attraction";
      result.warnings.push_back({"epsilon", out.str()});
    }
  }
  return result;
}

double Barrier(double distance_m, const BarrierRange& range, const LawParams& law) {
  if (distance_m <= 0.0) return std::numeric_limits<double>::infinity();
  if (distance_m >= range.outer_m) return 0.0;
  const double sigma = Bump(distance_m, range.inner_m, range.outer_m);
  return law.k2 * sigma / BarrierDenominator(distance_m, range.inner_m, law).value;
}

double BarrierDerivative(double distance_m, const BarrierRange& range, const LawParams& law) {
  if (distance_m >= range.outer_m) return 0.0;
  const double d = std::max(distance_m, kMinDistance_m);
  const double sigma = Bump(d, range.inner_m, range.outer_m);
  const double sigma_prime = BumpDerivative(d, range.inner_m, range.outer_m);
  const Denominator g = BarrierDenominator(d, range.inner_m, law);
  return law.k2 * (sigma_prime * g.value - sigma * g.derivative) / (g.value * g.value);
}

double RepulsionGain(double distance_m, const BarrierRange& range, const LawParams& law) {
  if (distance_m >= range.outer_m) return 0.0;
  const double d = std::max(distance_m, kMinDistance_m);
  return -BarrierDerivative(d, range, law) / d;
}

void ComputeCommand(const Vec2& filtered_position, const Vec2& waypoint,
                    std::span<const FilteredObstacle> obstacles, const VehicleParams& vehicle,
                    const LawParams& law, CommandResult& out) {
  if (!PreconditionsHold(vehicle, law)) {
    const Validation v = Validate(law, vehicle);
    throw std::invalid_argument("ComputeCommand: " + (v.errors.empty()
                                                          ? std::string("invalid parameters")
                                                          : v.errors.front().message));
  }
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

CommandResult ComputeCommand(const Vec2& filtered_position, const Vec2& waypoint,
                             std::span<const FilteredObstacle> obstacles,
                             const VehicleParams& vehicle, const LawParams& law) {
  CommandResult out;
  ComputeCommand(filtered_position, waypoint, obstacles, vehicle, law, out);
  return out;
}

}  // namespace wellclear::avoidance
