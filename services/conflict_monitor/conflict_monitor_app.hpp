#pragma once

// wellclear-monitor: vehicle states, missions, tracks, truth and service
// statuses in; ConflictAlerts, a live dashboard and metrics out. At the
// cycle rate (monotonic clock) it runs one libs/monitor evaluation, logs
// each alert's begin and end, publishes ConflictAlert on every lifecycle
// event (and refreshes active ones), ends an encounter with level CLEAR
// and disposes it, and hands the snapshot to the HTTP server.

#include <spdlog/logger.h>

#include <memory>
#include <optional>
#include <string>

#include "monitor_config.hpp"

namespace CLI {
class App;
}  // namespace CLI

namespace wellclear::conflict_monitor {

/// wellclear-monitor's own flags, each overriding the file.
struct MonitorFlags {
  std::optional<unsigned> http_port;
  std::optional<std::string> history;
  std::optional<SectorBlock> shard;
  std::string replay;

  void Add(CLI::App& app);
  void Apply(MonitorOptions& options) const;
};

class ConflictMonitorApp {
 public:
  ConflictMonitorApp(MonitorOptions options, std::shared_ptr<spdlog::logger> logger);

  /// Runs until SIGINT or SIGTERM; then ends and disposes its alerts and
  /// returns 0. Returns 1 when the HTTP port cannot be bound; throws
  /// bus::DdsError when DDS cannot start.
  int Run();

 private:
  /// --replay: the recording through the dashboard, no DDS.
  int RunReplay();

  MonitorOptions options_;
  std::shared_ptr<spdlog::logger> log_;
};

}  // namespace wellclear::conflict_monitor
