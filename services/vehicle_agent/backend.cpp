#include "backend.hpp"

namespace wellclear::agent {

SimulatedBackend::SimulatedBackend(avoidance::Kinematics initial, double gain_l, StampNs start_ns)
    : state_(initial), gain_l_(gain_l), time_ns_(start_ns) {}

void SimulatedBackend::AdvanceTo(StampNs now_ns) {
  if (now_ns <= time_ns_) return;  // time never runs backwards for the model
  state_ = avoidance::StepExact(state_, command_, gain_l_, NsToSeconds(now_ns - time_ns_));
  time_ns_ = now_ns;
}

std::optional<avoidance::Kinematics> SimulatedBackend::Read(StampNs now_ns) {
  AdvanceTo(now_ns);
  return state_;
}

void SimulatedBackend::Command(const Vec2& velocity_command, StampNs now_ns) {
  AdvanceTo(now_ns);
  command_ = velocity_command;
}

}  // namespace wellclear::agent
