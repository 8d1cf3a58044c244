#include "wellclear/service/service_main.hpp"

#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <exception>

namespace wellclear::service {

void AddDomainFlag(CLI::App& app, std::optional<unsigned>& domain, const std::string& help) {
  app.add_option("--domain", domain, help)->check(CLI::Range(0, 230));
}

void AddShardFlag(CLI::App& app, std::optional<SectorBlock>& shard, const std::string& what) {
  app.add_option_function<std::string>(
         "--sectors",
         [&shard](const std::string& text) {
           const Result<SectorBlock> b = ParseSectorBlock(text);
           if (!b) throw CLI::ValidationError("--sectors", b.error().message);
           shard = b.value();
         },
         "run as a shard owning the cells i0..i1 x j0..j1 (\"i0:i1,j0:j1\"): " + what +
             "; needs the config's sectors block")
      ->type_name("BLOCK");
}

void AddLogLevelFlag(CLI::App& app, std::string& level) {
  app.add_option("--log-level", level, "trace, debug, info, warn, error or off")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error", "off"}))
      ->capture_default_str();
}

int ExitForParseError(const CLI::App& app, const CLI::ParseError& error, std::string_view program,
                      std::ostream& out, std::ostream& err) {
  if (error.get_exit_code() == static_cast<int>(CLI::ExitCodes::Success)) {
    return app.exit(error, out, err);  // --help
  }
  err << program << ": " << error.what() << " (see --help)\n";
  return 2;
}

std::optional<int> ParseOrExit(CLI::App& app, int argc, const char* const* argv,
                               std::string_view program, std::ostream& out, std::ostream& err) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return ExitForParseError(app, e, program, out, err);
  }
  return std::nullopt;
}

std::shared_ptr<spdlog::logger> MakeLogger(const std::string& name, const std::string& level) {
  // A tool's Run may be called more than once in a process (its tests do).
  std::shared_ptr<spdlog::logger> logger = spdlog::get(name);
  if (!logger) logger = spdlog::stderr_color_mt(name);
  logger->set_level(spdlog::level::from_str(level));
  logger->flush_on(spdlog::level::trace);
  spdlog::set_default_logger(logger);
  return logger;
}

int RunGuarded(std::string_view program, spdlog::logger* log, const std::function<int()>& body) {
  try {
    return body();
  } catch (const std::exception& e) {
    if (log != nullptr) {
      log->error("{}", e.what());
    } else {
      std::cerr << program << ": " << e.what() << '\n';
    }
    return 1;
  }
}

int RunWithLogger(std::string_view program, const std::string& level,
                  const std::function<int(const std::shared_ptr<spdlog::logger>&)>& body) {
  return RunGuarded(program, nullptr, [&] {  // e.g. the logger cannot be made
    const std::shared_ptr<spdlog::logger> log = MakeLogger(std::string(program), level);
    return RunGuarded(program, log.get(), [&] { return body(log); });
  });
}

int ExitCodeOf(const Result<void>& result, spdlog::logger& log) {
  if (result) return 0;
  log.error("{}", result.error().message);
  return 1;
}

}  // namespace wellclear::service
