// wellclear-agent: one vehicle flying its route with the avoidance law.
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <exception>
#include <iostream>
#include <optional>

#include "vehicle_agent_app.hpp"

int main(int argc, char** argv) {
  CLI::App app{
      "wellclear-agent: one vehicle that flies its route and avoids what it is told about"};
  std::string config_path;
  std::string log_level = "info";
  wellclear::agent::AgentOverrides overrides;
  app.add_option("--config", config_path, "agent configuration (Protobuf text)")->required();
  app.add_option("--id", overrides.id, "vehicle id (overrides the file)");
  app.add_option("--scenario", overrides.scenario,
                 "take start, route and vehicle parameters of --id from this scenario file");
  app.add_option("--start", overrides.start, "initial position X,Y in metres (overrides the file)");
  app.add_option("--route", overrides.route,
                 "waypoints X,Y;X,Y;... in metres (overrides the file)");
  std::optional<unsigned> domain;
  app.add_option("--domain", domain, "DDS domain id (overrides the file)")
      ->check(CLI::Range(0, 230));
  app.add_option("--log-level", log_level, "trace, debug, info, warn, error")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error"}));
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help prints and exits 0; a usage error prints why and exits 2.
    return app.exit(e) == 0 ? 0 : 2;
  }

  auto log = spdlog::stderr_color_mt("wellclear-agent");
  log->set_level(spdlog::level::from_str(log_level));
  spdlog::set_default_logger(log);
  try {
    std::vector<std::string> warnings;
    auto options = wellclear::agent::LoadAgentConfig(config_path, overrides, &warnings);
    if (!options) {
      std::cerr << options.error().message << "\n";
      return 1;
    }
    for (const std::string& w : warnings) log->warn("{}", w);
    if (domain) options.value().domain_id = *domain;
    return wellclear::agent::VehicleAgentApp(std::move(options).value(), log).Run();
  } catch (const std::exception& e) {
    log->error("{}", e.what());
    return 1;
  }
}
