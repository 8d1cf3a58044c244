#pragma once

// Shared by the monitor's integration tests: real wellclear-monitor, agent,
// traffic and tracker processes on the loopback configuration, the
// monitor's HTTP API read with cpp-httplib, and DDS observers.

#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "../bus/loopback_env.hpp"
#include "../integration/fixtures.hpp"
#include "../integration/subprocess.hpp"
#include "../integration/temp_dir.hpp"

#include "wellclear/bus/participant.hpp"
#include "wellclear/bus/reader.hpp"

// After Eigen (through the bus headers): httplib.h brings <resolv.h>, whose
// `_res` macro breaks Eigen's headers when they come later.
#include <httplib.h>

namespace wellclear::monitor::testing {

using namespace std::chrono_literals;
namespace fs = std::filesystem;
using bus::testing::Domain;
using integration::Logs;
using integration::PollUntil;
using integration::Subprocess;
using integration::TempDir;

/// The agent of the paper's converging scenario; it waits (IDLE) until it
/// hears the tracker, so it starts the encounter as in the paper. With
/// avoidance it inflates track radii by 1 σ of their position (κ = 1): on
/// σ = 2 m radar tracks the paper's 1.3 m margin over r_s is otherwise
/// within the noise of what the monitor sees.
inline std::string AgentConfig(bool avoidance) {
  return integration::AgentConfigText(
      integration::ConvergingAgent(),
      std::string("require_surveillance: true\n") +
          (avoidance ? "uncertainty_kappa: 1\n" : "avoidance_enabled: false\n"));
}

/// The converging scenario under one σ = 2 m radar.
inline std::string TrafficConfig() {
  return integration::ConvergingTrafficConfig(WELLCLEAR_SOURCE_DIR);
}

inline std::string TrackerConfig() {
  return std::string(WELLCLEAR_SOURCE_DIR) + "/deploy/configs/tracker.textproto";
}

/// A running wellclear-monitor on a free port.
struct MonitorProcess {
  std::unique_ptr<Subprocess> process;
  int port = 0;
};

/// Starts the monitor with the shipped config (or `config`) on this test's
/// domain and an OS-chosen port, and waits for its "dashboard:" line.
inline std::optional<MonitorProcess> StartMonitor(
    std::vector<std::string> extra = {},
    const std::string& config = std::string(WELLCLEAR_SOURCE_DIR) +
                                "/deploy/configs/monitor.textproto") {
  std::vector<std::string> argv = {WELLCLEAR_MONITOR_EXE, "--config", config, "--domain", Domain(),
                                   "--http-port",         "0"};
  argv.insert(argv.end(), extra.begin(), extra.end());
  MonitorProcess m{std::make_unique<Subprocess>(argv), 0};
  const std::string marker = "dashboard: http://127.0.0.1:";
  if (!m.process->WaitForStderr(marker, 20s)) return std::nullopt;
  const std::string& err = m.process->err();
  m.port = std::stoi(err.substr(err.find(marker) + marker.size()));
  return m;
}

/// One HTTP GET on 127.0.0.1.
struct HttpReply {
  int status = -1;  ///< -1: no answer
  std::string body;
  std::string content_type;
};

inline HttpReply Get(int port, const std::string& path) {
  httplib::Client client("127.0.0.1", port);
  client.set_connection_timeout(2, 0);
  client.set_read_timeout(5, 0);
  const httplib::Result r = client.Get(path);
  if (!r) return {};
  return {r->status, r->body, r->get_header_value("Content-Type")};
}

/// The document at `path`, null when there is no answer or it is not a
/// JSON object (an object is what every /api path serves).
inline nlohmann::json GetJson(int port, const std::string& path) {
  const HttpReply r = Get(port, path);
  if (r.status != 200) return nlohmann::json();
  nlohmann::json j = nlohmann::json::parse(r.body, nullptr, false);
  if (!j.is_object()) {
    std::cerr << "GET " << path << " on port " << port
              << ": not a JSON object: " << r.body.substr(0, 500) << "\n";
    return nlohmann::json();
  }
  return j;
}

/// Vehicle states and tracks as they go over the bus: what the monitor sees.
class Observer {
 public:
  Observer()
      : participant_(bus::testing::TestDomain()), states_(participant_), tracks_(participant_) {}

  void Poll() {
    Drain(states_, [&](VehicleState& s) { states[s.vehicle_id].push_back(s); });
    Drain(tracks_, [&](Track& t) { tracks[t.track_id].push_back(t); });
  }

  std::map<std::string, std::vector<VehicleState>> states;
  std::map<std::string, std::vector<Track>> tracks;

 private:
  template <typename T, typename F>
  static void Drain(bus::Reader<T>& reader, F&& f) {
    (void)reader.TakeAll([&](T&& m) { f(m); });
  }
  bus::Participant participant_;
  bus::Reader<VehicleState> states_;
  bus::Reader<Track> tracks_;
};

}  // namespace wellclear::monitor::testing
