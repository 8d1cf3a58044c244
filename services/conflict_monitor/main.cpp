// wellclear-monitor: conflicts between vehicles and tracks, alerts, a live
// dashboard and metrics.
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <exception>
#include <iostream>
#include <optional>

#include "conflict_monitor_app.hpp"

int main(int argc, char** argv) {
  CLI::App app{"wellclear-monitor: conflicts between vehicles and tracks, alerts, live dashboard"};
  std::string config_path;
  std::string log_level = "info";
  app.add_option("--config", config_path, "monitor configuration (Protobuf text)")->required();
  std::optional<unsigned> domain;
  app.add_option("--domain", domain, "DDS domain id (overrides the file)")
      ->check(CLI::Range(0, 230));
  std::optional<unsigned> http_port;
  app.add_option("--http-port", http_port,
                 "dashboard TCP port, 0 = any free one (overrides the file)")
      ->check(CLI::Range(0, 65535));
  app.add_option("--log-level", log_level, "trace, debug, info, warn, error")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error"}));
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help prints and exits 0; a usage error prints why and exits 2.
    return app.exit(e) == 0 ? 0 : 2;
  }

  auto log = spdlog::stderr_color_mt("wellclear-monitor");
  log->set_level(spdlog::level::from_str(log_level));
  spdlog::set_default_logger(log);
  try {
    auto options = wellclear::conflict_monitor::LoadMonitorConfig(config_path);
    if (!options) {
      std::cerr << options.error().message << "\n";
      return 1;
    }
    if (domain) options.value().domain_id = *domain;
    if (http_port) options.value().http_port = *http_port;
    return wellclear::conflict_monitor::ConflictMonitorApp(std::move(options).value(), log).Run();
  } catch (const std::exception& e) {
    log->error("{}", e.what());
    return 1;
  }
}
