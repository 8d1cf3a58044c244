#pragma once

// Shared by the fault tests (issue 10, label `faults`): real wellclear
// processes on the loopback configuration (or its lossy variant), started
// and killed by the test, observed over DDS and through the monitor's HTTP
// API (tests/monitor/monitor_processes.hpp: StartMonitor, Get, GetJson,
// PollUntil).

#include <csignal>
#include <map>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "../monitor/monitor_processes.hpp"

#include "wellclear/bus/writer.hpp"

namespace wellclear::faults {

using namespace std::chrono_literals;
namespace fs = std::filesystem;
using bus::testing::Domain;
using integration::Completed;
using integration::Logs;
using integration::RunToCompletion;
using integration::Subprocess;
using integration::TempDir;
using monitor::testing::Get;
using monitor::testing::GetJson;
using monitor::testing::HttpReply;
using monitor::testing::MonitorProcess;
using monitor::testing::PollUntil;
using monitor::testing::StartMonitor;

/// Seconds between two wall-clock stamps.
inline double SecondsBetween(StampNs from, StampNs to) { return NsToSeconds(to - from); }

/// One agent of a fault test: paper parameters (v_m 6 m/s, l 5, r_s 5 m,
/// r_a 7.5 m), waiting for the tracker's heartbeat before it flies.
struct AgentSpec {
  std::string id;
  Vec2 start;
  std::vector<Vec2> route;  ///< empty: IDLE until a Mission arrives
};

/// Writes the agent's config into `dir` and starts it; `start` overrides the
/// configured start (a restarted process resumes from where the vehicle is).
inline std::unique_ptr<Subprocess> StartAgent(const TempDir& dir, const AgentSpec& spec,
                                              std::optional<Vec2> start = std::nullopt) {
  std::ostringstream config;
  config << "id: \"" << spec.id << "\"\n"
         << "position { x: " << spec.start.x() << " y: " << spec.start.y() << " }\n";
  for (const Vec2& w : spec.route) config << "route { x: " << w.x() << " y: " << w.y() << " }\n";
  config << "max_speed_mps: 6\ngain_l: 5\nsafety_radius_m: 5\navoidance_radius_m: 7.5\n"
         << "require_surveillance: true\n";
  std::vector<std::string> argv = {WELLCLEAR_AGENT_EXE, "--config",
                                   dir.File(spec.id + ".textproto", config.str()).string(),
                                   "--domain", Domain()};
  if (start) {
    argv.push_back("--start");
    argv.push_back(std::to_string(start->x()) + "," + std::to_string(start->y()));
  }
  return std::make_unique<Subprocess>(argv);
}

/// A traffic config on a scenario of one obstacle that moves slowly far from
/// the agents' routes (so every alert a test sees is one the truth would
/// not justify), under one σ = 2 m radar that does not see the vehicles
/// (`sees_vehicles: false`, as the demo: no own-echo tracks).
inline std::string FarObstacleTraffic(const TempDir& dir) {
  const std::filesystem::path scenario = dir.File("far.textproto", R"(name: "far obstacle"
duration_s: 600
obstacles {
  id: "balloon"
  radius_m: 10
  kind: "balloon"
  constant_velocity { position { x: -100 y: 200 } velocity { x: 1 y: 0 } }
}
)");
  return "scenario: \"" + scenario.string() +
         "\"\nseed: 3\n"
         "radars { sensor_id: \"radar1\" site { x: 0 y: 0 } range_m: 2000 update_period_s: 0.1\n"
         "  position_sigma_m: 2 detection_probability: 0.9 false_plots_per_scan: 0\n"
         "  latency_s: 0.05 sees_vehicles: false }\n";
}

/// Everything the test hears: vehicle states per vehicle, service statuses
/// (the newest per service, and when the newest of each kind arrived),
/// conflict alerts and tracks in arrival order.
class BusLog {
 public:
  BusLog()
      : participant_(bus::testing::TestDomain()),
        states_(participant_),
        statuses_(participant_),
        conflicts_(participant_),
        tracks_(participant_),
        missions_(participant_) {}

  /// Takes what arrived.
  void Poll() {
    (void)states_.TakeAll([&](VehicleState&& s) { states[s.vehicle_id].push_back(std::move(s)); });
    (void)statuses_.TakeAll([&](ServiceStatus&& s) {
      last_heard_ns[s.kind] = s.stamp_ns;
      status[s.service_id] = std::move(s);
    });
    (void)conflicts_.TakeAll([&](ConflictAlert&& a) { conflicts.push_back(std::move(a)); });
    (void)tracks_.TakeAll([&](Track&& t) { tracks.push_back(std::move(t)); });
  }
  /// Polls every 10 ms until `done()` or the timeout; returns whether it held.
  bool RunUntil(std::chrono::milliseconds timeout, const std::function<bool()>& done) {
    return PollUntil(timeout, [&] {
      Poll();
      return done();
    });
  }
  [[nodiscard]] std::optional<VehicleState> Latest(const std::string& id) const {
    const auto it = states.find(id);
    if (it == states.end() || it->second.empty()) return std::nullopt;
    return it->second.back();
  }
  [[nodiscard]] bool InMode(const std::string& id, VehicleMode mode) const {
    const auto s = Latest(id);
    return s && s->mode == mode;
  }
  /// The first state of `id` in `mode` stamped at or after `after_ns`.
  [[nodiscard]] std::optional<VehicleState> FirstIn(const std::string& id, VehicleMode mode,
                                                    StampNs after_ns) const {
    const auto it = states.find(id);
    if (it == states.end()) return std::nullopt;
    for (const VehicleState& s : it->second) {
      if (s.mode == mode && s.stamp_ns >= after_ns) return s;
    }
    return std::nullopt;
  }
  /// A counter of a service's newest status; -1 when not (yet) there.
  [[nodiscard]] std::int64_t Counter(const std::string& service, const std::string& name) const {
    const auto it = status.find(service);
    if (it == status.end()) return -1;
    for (const StatusCounter& c : it->second.counters) {
      if (c.name == name) return c.value;
    }
    return -1;
  }
  /// Publishes missions (reliable, transient local: the writer lives as
  /// long as this log, so agents started later still get them).
  bus::Writer<Mission>& missions() { return missions_; }

  std::map<std::string, std::vector<VehicleState>> states;
  std::map<std::string, ServiceStatus> status;
  std::map<std::string, StampNs> last_heard_ns;  ///< per kind: stamp of its newest status
  std::vector<ConflictAlert> conflicts;
  std::vector<Track> tracks;

 private:
  bus::Participant participant_;
  bus::Reader<VehicleState> states_;
  bus::Reader<ServiceStatus> statuses_;
  bus::Reader<ConflictAlert> conflicts_;
  bus::Reader<Track> tracks_;
  bus::Writer<Mission> missions_;
};

/// The monitor's view of one peer (by kind) or vehicle: its `alive` flag,
/// nothing when it is not in the snapshot.
inline std::optional<bool> PeerAlive(int port, const std::string& service_id) {
  const nlohmann::json s = GetJson(port, "/api/snapshot");
  if (!s.is_object()) return std::nullopt;
  for (const nlohmann::json& p : s["peers"]) {
    if (p.value("service_id", "") == service_id) return p.value("alive", false);
  }
  return std::nullopt;
}
inline std::optional<bool> VehicleAlive(int port, const std::string& vehicle_id) {
  const nlohmann::json s = GetJson(port, "/api/snapshot");
  if (!s.is_object()) return std::nullopt;
  for (const nlohmann::json& v : s["vehicles"]) {
    if (v.value("vehicle_id", "") == vehicle_id) return v.value("alive", false);
  }
  return std::nullopt;
}

/// The value of one sample of the monitor's /metrics (name and labels, as
/// `name{label="v"}`); -1 if absent.
inline double Metric(int port, const std::string& sample) {
  const std::string text = Get(port, "/metrics").body;
  const std::size_t at = text.find("\n" + sample + " ");
  return at == std::string::npos ? -1 : std::stod(text.substr(at + sample.size() + 2));
}

/// Every alert of the monitor's history (/api/alerts) above ADVISORY that
/// involves `id`, as "EVENT LEVEL first/second" lines.
inline std::vector<std::string> SevereAlertsOf(int port, const std::string& id) {
  std::vector<std::string> out;
  const nlohmann::json history = GetJson(port, "/api/alerts?since=0");
  for (const nlohmann::json& e : history["events"]) {
    const nlohmann::json& a = e["alert"];
    const std::string level = a.value("level", "");
    if ((a.value("first_id", "") == id || a.value("second_id", "") == id) &&
        (level == "WARNING" || level == "CONFLICT" || level == "COLLISION")) {
      out.push_back(e.value("event", "") + " " + level + " " + a.value("first_id", "") + "/" +
                    a.value("second_id", ""));
    }
  }
  return out;
}

/// Stops every process with SIGTERM and expects each to exit 0 (none
/// crashed on the way).
inline void StopAll(const std::vector<Subprocess*>& processes) {
  for (Subprocess* p : processes) p->Signal(SIGTERM);
  for (Subprocess* p : processes) EXPECT_EQ(p->Wait(15s), 0) << Logs(*p);
}

}  // namespace wellclear::faults
