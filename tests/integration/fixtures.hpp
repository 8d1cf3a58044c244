#pragma once

// Shared by the process-level tests (tests/integration, tests/monitor,
// tests/surveillance, tests/faults): waiting on the bus with a deadline, a
// service's status counters, and the config texts they start processes
// with — one agent with the paper's parameters, one transponder aircraft.

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "wellclear/core/messages.hpp"
#include "wellclear/core/time.hpp"
#include "wellclear/core/vec2.hpp"

namespace wellclear::integration {

/// Calls `done` every `period` until it holds or `timeout` passes, and once
/// more at the deadline; returns whether it held.
inline bool PollUntil(std::chrono::milliseconds timeout, const std::function<bool()>& done,
                      std::chrono::milliseconds period = std::chrono::milliseconds(20)) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < deadline) {
    if (done()) return true;
    std::this_thread::sleep_for(period);
  }
  return done();
}

/// What a test hears on the bus, gathered by Poll() (it takes what arrived
/// into the observer's own tables).
class BusObserver {
 public:
  explicit BusObserver(std::chrono::milliseconds poll_period = std::chrono::milliseconds(10))
      : poll_period_(poll_period) {}
  virtual ~BusObserver() = default;
  BusObserver(const BusObserver&) = delete;
  BusObserver& operator=(const BusObserver&) = delete;

  virtual void Poll() = 0;

  /// Polls every poll period until `done()` or the timeout; returns whether
  /// it held.
  bool RunUntil(std::chrono::milliseconds timeout, const std::function<bool()>& done) {
    return PollUntil(
        timeout,
        [&] {
          Poll();
          return done();
        },
        poll_period_);
  }

 private:
  std::chrono::milliseconds poll_period_;
};

/// A vehicle's position at `t`, interpolated between its states (in stamp
/// order); nothing outside them.
inline std::optional<Vec2> PositionAt(const std::vector<VehicleState>& states, StampNs t) {
  const auto after =
      std::lower_bound(states.begin(), states.end(), t,
                       [](const VehicleState& s, StampNs x) { return s.stamp_ns < x; });
  if (after == states.begin() || after == states.end()) return std::nullopt;
  const VehicleState& a = *(after - 1);
  const VehicleState& b = *after;
  const double f =
      NsToSeconds(t - a.stamp_ns) / std::max(1e-9, NsToSeconds(b.stamp_ns - a.stamp_ns));
  return Vec2(a.position + (b.position - a.position) * f);
}

/// The counter `name` of one status sample; -1 when it has none.
inline std::int64_t Counter(const ServiceStatus& status, const std::string& name) {
  for (const StatusCounter& c : status.counters) {
    if (c.name == name) return c.value;
  }
  return -1;
}

/// The counter `name` of the newest status of `service` (statuses by
/// service id); -1 when that service was not (yet) heard.
inline std::int64_t Counter(const std::map<std::string, ServiceStatus>& statuses,
                            const std::string& service, const std::string& name) {
  const auto it = statuses.find(service);
  return it == statuses.end() ? -1 : Counter(it->second, name);
}

/// One vehicle agent of a process test, with the paper's law parameters
/// (l 5, r_s 5 m, r_a 7.5 m) and, unless said, its v_m of 6 m/s.
struct AgentSpec {
  std::string id;
  Vec2 start;
  std::vector<Vec2> route;  ///< empty: IDLE until a Mission arrives
  double max_speed_mps = 6;
};

/// The wellclear-agent config text of `spec`, with `extra` lines after it.
inline std::string AgentConfigText(const AgentSpec& spec, const std::string& extra = "") {
  std::ostringstream config;
  config << "id: \"" << spec.id << "\"\n"
         << "position { x: " << spec.start.x() << " y: " << spec.start.y() << " }\n";
  for (const Vec2& w : spec.route) config << "route { x: " << w.x() << " y: " << w.y() << " }\n";
  config << "max_speed_mps: " << spec.max_speed_mps
         << "\ngain_l: 5\nsafety_radius_m: 5\navoidance_radius_m: 7.5\n"
         << extra;
  return config.str();
}

/// uav1 of the paper's converging scenario
/// (deploy/scenarios/paper_converging.textproto).
inline AgentSpec ConvergingAgent() { return {"uav1", Vec2(-30, 0), {Vec2(30, 0)}}; }

/// A wellclear-traffic config: the paper's converging scenario of the
/// source tree at `source_dir` under one σ = 2 m radar with clutter.
inline std::string ConvergingTrafficConfig(const std::string& source_dir) {
  return "scenario: \"" + source_dir +
         "/deploy/scenarios/paper_converging.textproto\"\n"
         "seed: 6\n"
         "radars { sensor_id: \"radar1\" site { x: 0 y: 0 } range_m: 2000 update_period_s: 0.1\n"
         "  position_sigma_m: 2 detection_probability: 0.9 false_plots_per_scan: 3\n"
         "  latency_s: 0.05 }\n";
}

/// A scenario of one light aircraft with a transponder (4CA2D6, "EIN42",
/// 120 m up) flying east from (-800, 100) at `speed_mps`.
inline std::string OneAircraftScenario(double speed_mps) {
  std::ostringstream scenario;
  scenario << "name: \"one aircraft\"\nduration_s: 600\nobstacles {\n  id: \"cessna\"\n"
           << "  radius_m: 30\n  kind: \"aircraft\"\n"
           << "  constant_velocity { position { x: -800 y: 100 } velocity { x: " << speed_mps
           << " y: 0 } }\n"
           << "  transponder_id: \"4CA2D6\"\n  callsign: \"EIN42\"\n  altitude_m: 120\n}\n";
  return scenario.str();
}

}  // namespace wellclear::integration
