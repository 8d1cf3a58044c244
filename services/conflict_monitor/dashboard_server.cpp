#include "dashboard_server.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <nlohmann/json.hpp>

#include "snapshot.hpp"
#include "web_assets.hpp"

namespace wellclear::conflict_monitor {

Result<StampNs> ParseAlertsQuery(const std::multimap<std::string, std::string>& params) {
  StampNs since = 0;
  const Result<void> r = web::ForEachParam(
      params, {"since"}, [&](const std::string& name, const std::string& value) -> Result<void> {
        const Result<StampNs> v = web::ParseNanoseconds(name, value);
        if (!v) return v.error();
        since = v.value();
        return {};
      });
  if (!r) return r.error();
  return since;
}

std::string DashboardConfigJson(const MonitorOptions& options, const ReplaySession* replay) {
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
  j["replay"] = replay != nullptr ? ReplayStateJson(replay->state()) : nlohmann::ordered_json();
  return j.dump();
}

Result<AckRequest> ParseAckQuery(const web::QueryParams& params) {
  AckRequest a;
  const Result<void> r =
      web::ForEachParam(params, {"first", "second", "by"},
                        [&](const std::string& name, const std::string& value) -> Result<void> {
                          if (value.empty()) return Error{name + ": empty"};
                          (name == "first" ? a.first : name == "second" ? a.second : a.by) = value;
                          return {};
                        });
  if (!r) return r.error();
  for (const auto& [name, value] :
       {std::pair{"first", &a.first}, {"second", &a.second}, {"by", &a.by}}) {
    if (value->empty()) return Error{std::string(name) + ": missing"};
  }
  const bool printable = std::all_of(a.by.begin(), a.by.end(), [](char c) {
    return static_cast<unsigned char>(c) >= 0x20 && c != 0x7f;
  });
  if (a.by.size() > 64 || !printable) {
    return Error{"by: expected 1 to 64 printable characters"};
  }
  return a;
}

namespace {

// The history routes (the monitor keeps one).
void ServeHistory(web::HttpServer& server, DashboardState& state, AlertHistory& history) {
  auto query = [&history, &state](const web::QueryParams& params,
                                  bool csv) -> Result<web::Document> {
    const Result<HistoryQuery> q = ParseHistoryQuery(params);
    if (!q) return q.error();
    const Result<std::vector<HistoryEvent>> rows = history.Query(q.value());
    if (!rows) return web::Document{web::ErrorJson(rows.error().message), "application/json", 503};
    if (!csv) return web::Document{HistoryJson(rows.value(), q.value())};
    std::vector<HistoryEvent> kept = rows.value();
    if (kept.size() > q.value().limit) kept.resize(q.value().limit);
    return web::Document{HistoryCsv(kept), "text/csv; charset=utf-8"};
  };
  auto bad = [&state] { state.CountBadRequest(); };
  server.ServeQuery(
      "/api/history", false, [query](const web::QueryParams& p) { return query(p, false); }, bad,
      web::Access::kToken);
  server.ServeQuery(
      "/api/history.csv", false, [query](const web::QueryParams& p) { return query(p, true); }, bad,
      web::Access::kToken);
}

}  // namespace

void ServeDashboard(web::HttpServer& server, DashboardState& state, const MonitorOptions& options,
                    AlertHistory* history, ReplaySession* replay) {
  const double stream_rate_hz = options.stream_rate_hz;
  server.RequireToken(options.http_token);
  server.ServeAssets(WebAssets());
  if (history != nullptr) ServeHistory(server, state, *history);
  server.ServeQuery(
      "/api/ack", true,
      [&state, history](const web::QueryParams& params) -> Result<web::Document> {
        const Result<AckRequest> a = ParseAckQuery(params);
        if (!a) return a.error();
        const Result<HistoryEvent> e =
            state.Acknowledge(a.value().first, a.value().second, a.value().by, WallClockNowNs());
        if (!e) return web::Document{web::ErrorJson(e.error().message), "application/json", 404};
        if (history != nullptr) history->Append(e.value());
        nlohmann::ordered_json j;
        j["acknowledged"] = {{"first_id", e.value().first_id},
                             {"second_id", e.value().second_id},
                             {"by", e.value().acknowledged_by},
                             {"stamp_ns", e.value().stamp_ns},
                             {"level", LevelName(e.value().level)}};
        return web::Document{j.dump()};
      },
      [&state] { state.CountBadRequest(); }, web::Access::kToken);
  server.ServeJson("/api/config",
                   [&options, replay] { return DashboardConfigJson(options, replay); });
  if (replay != nullptr) {
    server.ServeJson("/api/replay", [replay] { return ReplayStateJson(replay->state()).dump(); });
    server.ServeQuery(
        "/api/replay", true,
        [replay](const web::QueryParams& params) -> Result<web::Document> {
          const Result<ReplayControl> c = ParseReplayControl(params);
          if (!c) return c.error();
          const Result<ReplayState> s = replay->Apply(c.value());
          if (!s) return web::Document{web::ErrorJson(s.error().message), "application/json", 500};
          return web::Document{ReplayStateJson(s.value()).dump()};
        },
        [&state] { state.CountBadRequest(); }, web::Access::kToken);
  }
  server.ServeJson("/api/snapshot", [&state] { return state.Snapshot(); });
  // The live run's verdict; a replay has none.
  if (replay == nullptr) server.ServeJson("/api/verdict", [&state] { return state.Verdict(); });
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
