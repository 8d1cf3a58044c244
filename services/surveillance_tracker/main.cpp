// wellclear-tracker: plots and vehicle states in, tracks out.
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <exception>
#include <iostream>
#include <optional>

#include "surveillance_tracker_app.hpp"

int main(int argc, char** argv) {
  CLI::App app{"wellclear-tracker: sensor plots and vehicle states in, tracks out"};
  std::string config_path;
  std::string log_level = "info";
  app.add_option("--config", config_path, "tracker configuration (Protobuf text)")->required();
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

  auto log = spdlog::stderr_color_mt("wellclear-tracker");
  log->set_level(spdlog::level::from_str(log_level));
  spdlog::set_default_logger(log);
  try {
    auto options = wellclear::surveillance::LoadTrackerConfig(config_path);
    if (!options) {
      std::cerr << options.error().message << "\n";
      return 1;
    }
    if (domain) options.value().domain_id = *domain;
    return wellclear::surveillance::SurveillanceTrackerApp(std::move(options).value(), log).Run();
  } catch (const std::exception& e) {
    log->error("{}", e.what());
    return 1;
  }
}
