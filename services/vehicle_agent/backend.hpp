#pragma once

// Where the agent's commands go and its state comes from. SIMULATED
// integrates the model; a real autopilot bridge (velocity setpoints in,
// position/velocity out — PX4 offboard, DJI OSDK) implements the same two
// calls, and the control loop does not change.

#include <memory>
#include <string>

#include "wellclear/avoidance/vehicle_model.hpp"
#include "wellclear/core/time.hpp"

namespace wellclear::agent {

class VehicleBackend {
 public:
  virtual ~VehicleBackend() = default;
  /// The vehicle's position and velocity at `now_ns` (local frame).
  virtual avoidance::Kinematics Read(StampNs now_ns) = 0;
  /// A velocity setpoint v_c from `now_ns` on.
  virtual void Command(const Vec2& velocity_command, StampNs now_ns) = 0;
  [[nodiscard]] virtual std::string name() const = 0;
};

/// The model of DESIGN.md §4 on wall-clock time: between calls the last
/// command is held and the state advanced with the exact discretisation.
class SimulatedBackend final : public VehicleBackend {
 public:
  SimulatedBackend(avoidance::Kinematics initial, double gain_l, StampNs start_ns);
  avoidance::Kinematics Read(StampNs now_ns) override;
  void Command(const Vec2& velocity_command, StampNs now_ns) override;
  [[nodiscard]] std::string name() const override { return "SIMULATED"; }

 private:
  void AdvanceTo(StampNs now_ns);

  avoidance::Kinematics state_;
  Vec2 command_ = Vec2::Zero();
  double gain_l_;
  StampNs time_ns_;
};

}  // namespace wellclear::agent
