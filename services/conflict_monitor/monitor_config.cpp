#include "monitor_config.hpp"

#include <cctype>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <utility>

#include "wellclear/config/origin.hpp"
#include "wellclear/config/sectors.hpp"
#include "wellclear/config/text_proto.hpp"
#include "wellclear/core/checks.hpp"
#include "wellclear/monitor.pb.h"

namespace wellclear::conflict_monitor {

namespace {

// The token in `path`: its first line, trimmed; an empty one is an error.
Result<std::string> ReadToken(const std::string& path) {
  std::ifstream in(path);
  if (!in) return Error{"cannot read " + path + ": " + std::strerror(errno)};
  std::string token;
  std::getline(in, token);
  const auto space = [](unsigned char c) { return std::isspace(c) != 0; };
  while (!token.empty() && space(static_cast<unsigned char>(token.back()))) token.pop_back();
  while (!token.empty() && space(static_cast<unsigned char>(token.front()))) token.erase(0, 1);
  if (token.empty()) return Error{path + ": the first line (the token) is empty"};
  return token;
}

static_assert(config::MonitorConfigFile::DO365B == static_cast<int>(WellClearProfile::kDo365b) &&
              config::MonitorConfigFile::ASTM_F3442 ==
                  static_cast<int>(WellClearProfile::kAstmF3442));

// The file's fields (unset: the defaults) and their checks.
Result<MonitorOptions> ReadMonitorConfig(const config::MonitorConfigFile& proto,
                                         config::FileIssues& issues) {
  MonitorOptions out;
  monitor::MonitorConfig& m = out.monitor;
  if (proto.has_service_id()) out.service_id = proto.service_id();
  if (proto.has_cycle_rate_hz()) out.cycle_rate_hz = proto.cycle_rate_hz();
  if (proto.has_vehicle_radius_m()) m.vehicle_radius_m = proto.vehicle_radius_m();
  if (proto.has_look_ahead_s()) m.look_ahead_s = proto.look_ahead_s();
  if (proto.has_hysteresis_margin_m()) m.hysteresis_margin_m = proto.hysteresis_margin_m();
  if (proto.has_hysteresis_hold_s()) m.hysteresis_hold_s = proto.hysteresis_hold_s();
  if (proto.has_hysteresis_time_s()) m.hysteresis_time_s = proto.hysteresis_time_s();
  if (proto.has_staleness_s()) m.staleness_s = proto.staleness_s();
  // The file's enumerators are the IDL's, in the same order.
  if (proto.has_manned_profile())
    m.manned_profile = static_cast<WellClearProfile>(proto.manned_profile());
  if (proto.has_http()) {
    if (proto.http().has_host()) out.http_host = proto.http().host();
    if (proto.http().has_port()) out.http_port = proto.http().port();
    if (proto.http().has_token_file()) {
      Result<std::string> token = ReadToken(proto.http().token_file());
      if (token) {
        out.http_token = std::move(token).value();
      } else {
        issues.Add({{"http"}, {"token_file"}}, "http.token_file: " + token.error().message);
      }
    }
  }
  if (proto.has_history()) {
    const config::MonitorHistoryConfig& h = proto.history();
    if (h.has_path()) out.history.path = h.path();
    if (h.has_retention_s()) out.history.retention_s = h.retention_s();
    if (h.has_max_events()) out.history.max_events = h.max_events();
    issues.Add(CheckPositive("history.retention_s", out.history.retention_s),
               {{"history"}, {"retention_s"}});
    if (out.history.max_events == 0)
      issues.Add({{"history"}, {"max_events"}}, "history.max_events: must be ≥ 1");
  }
  if (proto.has_dashboard()) {
    const config::MonitorDashboardConfig& d = proto.dashboard();
    if (d.has_origin()) {
      out.dashboard.origin = config::ToGeodetic(d.origin());
      issues.AddUnder({{"dashboard"}, {"origin"}}, config::CheckOrigin(d.origin()));
    }
    if (d.has_tiles_url()) out.dashboard.tiles_url = d.tiles_url();
    if (!out.dashboard.tiles_url.empty() && !d.has_origin()) {
      issues.Add({{"dashboard"}, {"tiles_url"}},
                 "dashboard.tiles_url: needs dashboard.origin (where the tiles go)");
    }
  }
  if (proto.has_stream_rate_hz()) out.stream_rate_hz = proto.stream_rate_hz();
  if (proto.has_recent_encounters()) out.recent_encounters = proto.recent_encounters();
  if (proto.has_event_history()) out.event_history = proto.event_history();
  if (proto.has_alert_refresh_s()) out.alert_refresh_s = proto.alert_refresh_s();
  if (proto.has_peer_timeout_s()) out.peer_timeout_s = proto.peer_timeout_s();
  if (proto.has_domain_id()) out.domain_id = proto.domain_id();

  out.sectors = config::ReadSectors(proto, issues);
  issues.Add(CheckNotEmpty("service_id", out.service_id));
  issues.Add(CheckPositive("cycle_rate_hz", out.cycle_rate_hz));
  issues.Add(CheckPositive("stream_rate_hz", out.stream_rate_hz));
  issues.Add(CheckPositive("alert_refresh_s", out.alert_refresh_s));
  issues.Add(CheckPositive("peer_timeout_s", out.peer_timeout_s));
  issues.Add(CheckNotEmpty("http.host", out.http_host), {{"http"}, {"host"}});
  if (out.http_port > 65535) {
    issues.Add({{"http"}, {"port"}},
               "http.port = " + std::to_string(out.http_port) + ": must be at most 65535");
  }
  if (out.recent_encounters == 0)
    issues.Add({{"recent_encounters"}}, "recent_encounters: must be ≥ 1");
  if (out.event_history == 0) issues.Add({{"event_history"}}, "event_history: must be ≥ 1");
  issues.AddUnder({}, monitor::CheckMonitorConfig(m));
  return out;
}

}  // namespace

Result<MonitorOptions> ParseMonitorConfig(const std::string& text, const std::string& source) {
  return config::ParseConfig<config::MonitorConfigFile>(text, source, ReadMonitorConfig);
}

Result<MonitorOptions> LoadMonitorConfig(const std::string& path) {
  return config::LoadConfigFile(path, ParseMonitorConfig);
}

}  // namespace wellclear::conflict_monitor
