#pragma once

// The monitor's HTTP server (cpp-httplib, its own threads): the embedded
// dashboard, /api/snapshot, /api/stream (Server-Sent Events), /api/alerts,
// /metrics; anything else 404. Documents come from a DashboardState.

#include <spdlog/logger.h>

#include <map>
#include <memory>
#include <string>
#include <thread>

#include "dashboard_state.hpp"

#include "wellclear/core/result.hpp"

namespace httplib {
class Server;
}  // namespace httplib

namespace wellclear::conflict_monitor {

/// The `since` of an /api/alerts query (0 when absent). Any other
/// parameter, a repeated one, or a value that is not a non-negative integer
/// is an Error whose message names it.
Result<StampNs> ParseAlertsQuery(const std::multimap<std::string, std::string>& params);

class HttpServer {
 public:
  /// `state` must outlive the server; `stream_rate_hz` paces /api/stream.
  HttpServer(DashboardState& state, double stream_rate_hz, std::shared_ptr<spdlog::logger> log);
  /// Stops (when running) and joins.
  ~HttpServer();
  HttpServer(const HttpServer&) = delete;
  HttpServer& operator=(const HttpServer&) = delete;

  /// Binds `host`:`port` (0 = any free port); returns the port bound.
  Result<int> Bind(const std::string& host, int port);
  /// Serves on its own threads until Stop().
  void Start();
  /// Ends open streams, stops serving, joins. Idempotent.
  void Stop();

 private:
  DashboardState& state_;
  std::unique_ptr<httplib::Server> server_;
  std::thread thread_;
  std::shared_ptr<spdlog::logger> log_;
};

}  // namespace wellclear::conflict_monitor
