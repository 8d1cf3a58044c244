// wellclear-monitor: conflicts, alerts, a live dashboard and metrics.
#include <optional>

#include "conflict_monitor_app.hpp"

#include "wellclear/service/service_main.hpp"

int main(int argc, char** argv) {
  namespace cm = wellclear::conflict_monitor;
  std::optional<unsigned> http_port;
  std::optional<wellclear::SectorBlock> shard;
  wellclear::service::ConfigService<cm::MonitorOptions> s(
      "wellclear-monitor", "conflicts between vehicles and tracks, alerts, live dashboard",
      "monitor");
  s.add_flags = [&](CLI::App& app) {
    app.add_option("--http-port", http_port,
                   "dashboard TCP port, 0 = any free one (overrides the file)")
        ->check(CLI::Range(0, 65535));
    wellclear::service::AddShardFlag(app, shard,
                                     "publishes the pairs whose first member is in the block");
  };
  s.load = [&](const std::string& path, std::vector<std::string>&) {
    return wellclear::service::RequireSectorsForShard(cm::LoadMonitorConfig(path), path, shard);
  };
  s.override = [&](cm::MonitorOptions& o) {
    o.http_port = http_port.value_or(o.http_port);
    if (shard) o.shard = shard;
  };
  return wellclear::service::ServiceMain<cm::ConflictMonitorApp>(argc, argv, s);
}
