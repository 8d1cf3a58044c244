#pragma once

// The JSON documents of the monitor's HTTP API (the dashboard contract):
// snapshot, encounters, lifecycle events, errors. Messages are printed as
// `wellclear-topic echo` prints them (bus::ToJson); levels by IDL name.

#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "dashboard_state.hpp"

#include "wellclear/core/messages.hpp"
#include "wellclear/monitor/monitor.hpp"

namespace wellclear::conflict_monitor {

/// One service heard on wellclear/status.
struct Peer {
  std::string service_id;
  std::string kind;
  ServiceState state = ServiceState::kStarting;
  bool alive = false;  ///< heard within the peer timeout and not STOPPING
};

/// Everything a snapshot shows besides the monitor's own state.
struct SnapshotInputs {
  StampNs stamp_ns = 0;
  const monitor::Monitor* monitor = nullptr;
  const std::map<std::string, Mission>* missions = nullptr;  ///< by vehicle
  const std::vector<monitor::Encounter>* recent = nullptr;   ///< newest first
  std::optional<double> min_distance_m;                      ///< this cycle
  std::optional<double> min_clearance_m;
  std::vector<Peer> peers;
  /// Operators' acknowledgements of active alerts, by pair.
  const std::map<std::pair<std::string, std::string>, Acknowledgement>* acks = nullptr;
};

/// A level's IDL name ("CONFLICT").
std::string LevelName(AlertLevel level);

/// ConflictAlert + begin_ns, worst_level, min_distance_m (+ end_ns once ended).
nlohmann::ordered_json EncounterJson(const monitor::Encounter& encounter);

/// {"event", "stamp_ns", "alert", "begin_ns", "worst_level", "min_distance_m"}.
nlohmann::ordered_json EventJson(const monitor::AlertEvent& event);

/// The /api/snapshot document.
nlohmann::ordered_json SnapshotJson(const SnapshotInputs& in);

}  // namespace wellclear::conflict_monitor
