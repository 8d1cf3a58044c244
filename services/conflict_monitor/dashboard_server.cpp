#include "dashboard_server.hpp"

#include <charconv>
#include <chrono>
#include <cmath>
#include <nlohmann/json.hpp>

#include "web_assets.hpp"

namespace wellclear::conflict_monitor {

Result<StampNs> ParseAlertsQuery(const std::multimap<std::string, std::string>& params) {
  StampNs since = 0;
  bool seen = false;
  for (const auto& [name, value] : params) {
    if (name != "since") return Error{"unknown parameter '" + name + "' (allowed: since)"};
    if (seen) return Error{"since: given more than once"};
    seen = true;
    const char* end = value.data() + value.size();
    const auto [ptr, ec] = std::from_chars(value.data(), end, since);
    if (value.empty() || ec != std::errc() || ptr != end || since < 0) {
      return Error{"since: expected an integer number of nanoseconds, got \"" + value + "\""};
    }
  }
  return since;
}

std::string DashboardConfigJson(const MonitorOptions& options) {
  nlohmann::ordered_json j;
  const DashboardOptions& d = options.dashboard;
  if (d.origin) {
    j["origin"] = {{"latitude_deg", d.origin->latitude_deg},
                   {"longitude_deg", d.origin->longitude_deg},
                   {"height_m", d.origin->height_m}};
  } else {
    j["origin"] = nullptr;
  }
  j["tiles_url"] = d.tiles_url;
  j["history"] = !options.history.path.empty();
  j["token_required"] = !options.http_token.empty();
  return j.dump();
}

void ServeDashboard(web::HttpServer& server, DashboardState& state, const MonitorOptions& options) {
  const double stream_rate_hz = options.stream_rate_hz;
  server.ServeAssets(WebAssets());
  server.ServeJson("/api/config", [config = DashboardConfigJson(options)] { return config; });
  server.ServeJson("/api/snapshot", [&state] { return state.Snapshot(); });
  server.ServeJsonQuery(
      "/api/alerts",
      [&state](const web::QueryParams& params) -> Result<std::string> {
        const Result<StampNs> since = ParseAlertsQuery(params);
        if (!since) return since.error();
        return state.AlertsSince(since.value());
      },
      [&state] { state.CountBadRequest(); });
  server.ServeText("/metrics", "text/plain; version=0.0.4",
                   [&state] { return state.MetricsText(); });
  server.ServeEvents("/api/stream", std::chrono::nanoseconds(std::llround(1e9 / stream_rate_hz)),
                     [&state] { return state.Snapshot(); });
}

}  // namespace wellclear::conflict_monitor
