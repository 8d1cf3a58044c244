// wellclear-monitor: conflicts, alerts, a live dashboard and metrics.
#include "conflict_monitor_app.hpp"

#include "wellclear/service/service_main.hpp"

int main(int argc, char** argv) {
  namespace cm = wellclear::conflict_monitor;
  cm::MonitorFlags flags;
  wellclear::service::ConfigService<cm::MonitorOptions> s(
      "wellclear-monitor", "conflicts between vehicles and tracks, alerts, live dashboard",
      "monitor");
  s.add_flags = [&](CLI::App& app) { flags.Add(app); };
  s.load = [&](const std::string& path, std::vector<std::string>&) {
    return wellclear::service::RequireSectorsForShard(cm::LoadMonitorConfig(path), path,
                                                      flags.shard);
  };
  s.override = [&](cm::MonitorOptions& o) { flags.Apply(o); };
  return wellclear::service::ServiceMain<cm::ConflictMonitorApp>(argc, argv, s);
}
