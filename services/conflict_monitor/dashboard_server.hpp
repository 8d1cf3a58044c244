#pragma once

// The monitor's routes on a web::HttpServer: the embedded dashboard,
// /api/config, /api/snapshot, /api/stream (Server-Sent Events), /api/alerts,
// /api/history (+ .csv), POST /api/ack, /metrics; documents come from a
// DashboardState and the AlertHistory.

#include <map>
#include <string>

#include "alert_history.hpp"
#include "dashboard_state.hpp"
#include "monitor_config.hpp"
#include "replay_session.hpp"

#include "wellclear/core/result.hpp"
#include "wellclear/web/http_server.hpp"

namespace wellclear::conflict_monitor {

/// The `since` of an /api/alerts query (0 when absent). Any other
/// parameter, a repeated one, or a value that is not a non-negative integer
/// is an Error whose message names it.
Result<StampNs> ParseAlertsQuery(const std::multimap<std::string, std::string>& params);

/// GET /api/config: what the page needs of the configuration —
/// {"origin": {"latitude_deg", "longitude_deg", "height_m"} or null,
///  "tiles_url": "" or the template, "history": whether there is one,
///  "token_required": whether /api/history needs a bearer token}.
/// With a replay, also "replay": its state (replay_session.hpp).
std::string DashboardConfigJson(const MonitorOptions& options, const ReplaySession* replay);

/// An acknowledgement's parameters: first, second (the pair, either
/// order), by (who: 1 to 64 printable characters), all required.
struct AckRequest {
  std::string first;
  std::string second;
  std::string by;
};
Result<AckRequest> ParseAckQuery(const web::QueryParams& params);

/// Registers the dashboard's routes; `state`, `history` (null: the monitor
/// keeps none) and `replay` (null: live; else GET and POST /api/replay)
/// must outlive `server`; options.stream_rate_hz paces /api/stream,
/// options.http_token guards /api/history, /api/ack and POST /api/replay.
void ServeDashboard(web::HttpServer& server, DashboardState& state, const MonitorOptions& options,
                    AlertHistory* history, ReplaySession* replay);

}  // namespace wellclear::conflict_monitor
