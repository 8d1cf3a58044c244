#pragma once

// wellclear-monitor's configuration file (idl/proto/wellclear/monitor.proto),
// validated with file, line and field.

#include <cstdint>
#include <optional>
#include <string>

#include "wellclear/core/result.hpp"
#include "wellclear/core/sectors.hpp"
#include "wellclear/geo/local_frame.hpp"
#include "wellclear/monitor/monitor.hpp"

namespace wellclear::conflict_monitor {

/// The alert history's database (alert_history.hpp).
struct HistoryOptions {
  std::string path = "wellclear-alerts.sqlite";  ///< "" = no history
  double retention_s = 30.0 * 86400.0;
  std::uint64_t max_events = 10'000'000;
};

/// What the dashboard's map shows beside the traffic.
struct DashboardOptions {
  std::optional<geo::Geodetic> origin;
  std::string tiles_url;  ///< "" = no tiles
};

struct MonitorOptions {
  std::string service_id = "monitor";
  double cycle_rate_hz = 20.0;
  monitor::MonitorConfig monitor;
  std::string http_host = "127.0.0.1";
  std::uint32_t http_port = 8080;  ///< 0 = any free port
  /// The bearer token /api/history and acknowledgements need ("" = none),
  /// read from http.token_file at load.
  std::string http_token;
  HistoryOptions history;
  DashboardOptions dashboard;
  /// A recording to serve with a timeline instead of the live bus
  /// (--replay; replay_session.hpp); "" = live.
  std::string replay_path;
  double stream_rate_hz = 5.0;
  std::uint32_t recent_encounters = 50;
  std::uint32_t event_history = 10000;
  double alert_refresh_s = 1.0;
  double peer_timeout_s = 2.0;
  std::uint32_t domain_id = 0;
  /// Airspace sectors: tracks and vehicle states from every cell.
  std::optional<SectorSettings> sectors;
  /// A shard (`--sectors i0:i1,j0:j1`, needs `sectors`): reads this block
  /// and one ring of cells, publishes the pairs whose first member is in
  /// the block (wellclear/monitor/shard.hpp).
  std::optional<SectorBlock> shard;
};

/// Loads and validates the file; every problem at once, one
/// "FILE:LINE: FIELD: message" per line.
Result<MonitorOptions> LoadMonitorConfig(const std::string& path);

/// The same for text in memory; `source` names it in messages.
Result<MonitorOptions> ParseMonitorConfig(const std::string& text, const std::string& source);

}  // namespace wellclear::conflict_monitor
