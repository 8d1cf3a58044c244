#pragma once

// Shared by the fault tests (issue 10, label `faults`): real wellclear
// processes on the loopback configuration (or its lossy variant), started
// and killed by the test, observed over DDS and through the monitor's HTTP
// API (tests/monitor/monitor_processes.hpp: StartMonitor, Get, GetJson,
// PollUntil; tests/integration/fixtures.hpp: AgentSpec).

#include <algorithm>
#include <csignal>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "../monitor/monitor_processes.hpp"

#include "wellclear/bus/writer.hpp"

namespace wellclear::faults {

// The monitor tests' processes and HTTP helpers, with what they use
// (Domain, Logs, Subprocess, TempDir, fs, the chrono literals).
using namespace monitor::testing;
using integration::AgentSpec;
using integration::Completed;
using integration::RunToCompletion;

/// Seconds between two wall-clock stamps.
inline double SecondsBetween(StampNs from, StampNs to) { return NsToSeconds(to - from); }

/// Seconds of the steady clock since `from`.
inline double SecondsSince(std::chrono::steady_clock::time_point from) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - from).count();
}

/// Writes the agent's config into `dir` and starts it, waiting for the
/// tracker's heartbeat before it flies; `start` overrides the configured
/// start (a restarted process resumes from where the vehicle is).
inline std::unique_ptr<Subprocess> StartAgent(const TempDir& dir, const AgentSpec& spec,
                                              std::optional<Vec2> start = std::nullopt) {
  const std::string config = integration::AgentConfigText(spec, "require_surveillance: true\n");
  std::vector<std::string> argv = {WELLCLEAR_AGENT_EXE, "--config",
                                   dir.File(spec.id + ".textproto", config).string(), "--domain",
                                   Domain()};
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
class BusLog : public integration::BusObserver {
 public:
  BusLog()
      : BusObserver(20ms),
        participant_(bus::testing::TestDomain()),
        states_(participant_),
        statuses_(participant_),
        conflicts_(participant_),
        tracks_(participant_),
        missions_(participant_) {}

  /// Takes what arrived.
  void Poll() override {
    (void)states_.TakeAll([&](VehicleState&& s) { states[s.vehicle_id].push_back(std::move(s)); });
    (void)statuses_.TakeAll([&](ServiceStatus&& s) {
      last_heard_ns[s.kind] = s.stamp_ns;
      status[s.service_id] = std::move(s);
    });
    (void)conflicts_.TakeAll([&](ConflictAlert&& a) { conflicts.push_back(std::move(a)); });
    (void)tracks_.TakeAll([&](Track&& t) { tracks.push_back(std::move(t)); });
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
    return integration::Counter(status, service, name);
  }
  /// Whether this log's conflict reader and a service's conflict writer (the
  /// monitor's) have matched each other, at both ends: under loss one end of
  /// discovery can lag the other by seconds.
  [[nodiscard]] bool ConflictsMatched() const {
    if (conflicts_.matched_writers() < 1) return false;
    return std::any_of(status.begin(), status.end(), [](const auto& kv) {
      return integration::Counter(kv.second, "conflict.matched_readers") >= 1;
    });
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
/// nothing when it is not in the snapshot. `list` is the snapshot's array
/// and `key` the field that names its entries.
inline std::optional<bool> SnapshotAlive(int port, const char* list, const char* key,
                                         const std::string& id) {
  const nlohmann::json s = GetJson(port, "/api/snapshot");
  if (!s.is_object()) return std::nullopt;
  for (const nlohmann::json& entry : s[list]) {
    if (entry.value(key, "") == id) return entry.value("alive", false);
  }
  return std::nullopt;
}
inline std::optional<bool> PeerAlive(int port, const std::string& service_id) {
  return SnapshotAlive(port, "peers", "service_id", service_id);
}
inline std::optional<bool> VehicleAlive(int port, const std::string& vehicle_id) {
  return SnapshotAlive(port, "vehicles", "vehicle_id", vehicle_id);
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
