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
    app.add_option_function<std::string>(
           "--sectors",
           [&](const std::string& text) {
             const wellclear::Result<wellclear::SectorBlock> b = wellclear::ParseSectorBlock(text);
             if (!b) throw CLI::ValidationError("--sectors", b.error().message);
             shard = b.value();
           },
           "run as a shard owning the cells i0..i1 x j0..j1 (\"i0:i1,j0:j1\"); needs the "
           "config's sectors block")
        ->type_name("BLOCK");
  };
  s.load = [&](const std::string& path,
               std::vector<std::string>&) -> wellclear::Result<cm::MonitorOptions> {
    wellclear::Result<cm::MonitorOptions> o = cm::LoadMonitorConfig(path);
    if (o && shard && !o.value().sectors) {
      return wellclear::Error{path + ": --sectors needs a sectors { side_m: ... } block here"};
    }
    return o;
  };
  s.override = [&](cm::MonitorOptions& o) {
    o.http_port = http_port.value_or(o.http_port);
    if (shard) o.shard = shard;
  };
  return wellclear::service::ServiceMain<cm::ConflictMonitorApp>(argc, argv, s);
}
