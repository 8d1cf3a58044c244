#pragma once

// The parts of a service's main() that every wellclear executable shares:
// the common flags, one logger factory, config load with its warnings, and
// the mapping of usage errors and exceptions to exit codes (STYLE.md habit
// 1: main parses, loads, builds the app, runs it, maps exceptions).
//
// Exit codes: 0 for --help and a clean run, 2 for a usage error (one line
// naming the program and the reason), 1 for a bad config file (the loader's
// "FILE:LINE: field: ..." message on stderr) and for an exception.

#include <spdlog/logger.h>

#include <CLI/CLI.hpp>
#include <functional>
#include <iostream>
#include <memory>
#include <optional>
#include <ostream>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "wellclear/core/result.hpp"
#include "wellclear/core/sectors.hpp"

namespace wellclear::service {

/// Adds `--domain N` (0..230) into `domain`, left empty when not given.
void AddDomainFlag(CLI::App& app, std::optional<unsigned>& domain,
                   const std::string& help = "DDS domain id (overrides the file)");

/// Adds `--sectors BLOCK` ("i0:i1,j0:j1", ParseSectorBlock): the block of
/// airspace cells a shard owns; a block that does not parse is a usage
/// error naming the mistake. `what` says what owning means for the service.
void AddShardFlag(CLI::App& app, std::optional<SectorBlock>& shard, const std::string& what);

/// `loaded`, or when `shard` was asked for and the config at `path` has no
/// sectors block, the error that says so.
template <typename Options>
Result<Options> RequireSectorsForShard(Result<Options> loaded, const std::string& path,
                                       const std::optional<SectorBlock>& shard) {
  if (loaded && shard && !loaded.value().sectors) {
    return Error{path + ": --sectors needs a sectors { side_m: ... } block here"};
  }
  return loaded;
}

/// Adds `--log-level` (trace, debug, info, warn, error or off; default as
/// `level` holds it).
void AddLogLevelFlag(CLI::App& app, std::string& level);

/// Exit code for a command-line error: 0 for --help (printed to `out`), 2
/// otherwise ("PROGRAM: reason (see --help)" on `err`).
int ExitForParseError(const CLI::App& app, const CLI::ParseError& error, std::string_view program,
                      std::ostream& out, std::ostream& err);

/// Parses the command line; returns the exit code when the program must stop
/// (--help, usage error), nothing when it goes on.
std::optional<int> ParseOrExit(CLI::App& app, int argc, const char* const* argv,
                               std::string_view program, std::ostream& out = std::cout,
                               std::ostream& err = std::cerr);

/// The program's one named logger on stderr (made once per name, its level
/// set on every call), also spdlog's default: the bus readers log rejected
/// samples there. Flushes every line, so a killed process loses none.
std::shared_ptr<spdlog::logger> MakeLogger(const std::string& name, const std::string& level);

/// Runs `body`; an exception escaping it is one line on `log` (or
/// "PROGRAM: what" on stderr when there is no logger yet) and exit code 1.
int RunGuarded(std::string_view program, spdlog::logger* log, const std::function<int()>& body);

/// MakeLogger(program, level), then `body(logger)` under RunGuarded: the
/// main() of a tool without a config file, after its flags are parsed.
int RunWithLogger(std::string_view program, const std::string& level,
                  const std::function<int(const std::shared_ptr<spdlog::logger>&)>& body);

/// 0 for success; otherwise the error on `log` and 1.
int ExitCodeOf(const Result<void>& result, spdlog::logger& log);

/// The flags of a service that reads a config file.
struct CommonFlags {
  std::string config_path;
  std::optional<unsigned> domain;
  std::string log_level = "info";
};

/// A service with a config file: what its main() differs in.
template <typename Options>
struct ConfigService {
  ConfigService() = default;
  /// `summary` follows the program's name on --help's first line; `kind`
  /// names the configuration: "tracker" → "tracker configuration (Protobuf text)".
  ConfigService(std::string program_name, const std::string& summary, const std::string& kind)
      : program(std::move(program_name)),
        description(program + ": " + summary),
        config_help(kind + " configuration (Protobuf text)") {}

  std::string program;      ///< "wellclear-monitor": logger name and message prefix
  std::string description;  ///< --help's first line
  std::string config_help;  ///< --config's help, e.g. "monitor configuration (Protobuf text)"
  /// Service-specific flags (overrides of config fields), if any.
  std::function<void(CLI::App&)> add_flags;
  /// The existing Load*Config call: the options or the FILE:LINE error;
  /// warnings are appended to the vector and logged.
  std::function<Result<Options>(const std::string& path, std::vector<std::string>& warnings)> load;
  /// Flags applied after the file (besides --domain, which ServiceMain sets).
  std::function<void(Options&)> override;
  /// Builds the app and runs it; returns the exit code.
  std::function<int(Options, std::shared_ptr<spdlog::logger>)> run;
};

/// ConfigService::load for a loader of the form
/// Load*Config(path, overrides, &warnings); `overrides` is read when the
/// config is loaded, after the flags were parsed into it.
template <typename Loader, typename Overrides>
auto LoadWithOverrides(Loader loader, const Overrides& overrides) {
  return [loader, &overrides](const std::string& path, std::vector<std::string>& warnings) {
    return loader(path, overrides, &warnings);
  };
}

/// ConfigService::run for an app class built from the options and the
/// logger whose Run() returns the exit code.
template <typename App, typename Options>
int RunApp(Options options, std::shared_ptr<spdlog::logger> log) {
  return App(std::move(options), std::move(log)).Run();
}

/// Loads `path` with `load`, printing the error to `err` (nothing when it
/// loaded) and each warning on `log`.
template <typename Options>
std::optional<Options> LoadConfig(const ConfigService<Options>& service, const std::string& path,
                                  spdlog::logger& log, std::ostream& err) {
  std::vector<std::string> warnings;
  Result<Options> loaded = service.load(path, warnings);
  if (!loaded) {
    err << loaded.error().message << "\n";
    return std::nullopt;
  }
  for (const std::string& w : warnings) log.warn("{}", w);
  return std::move(loaded).value();
}

/// The whole main() of a service with a config file: --config (required),
/// --domain, --log-level, --help and the service's own flags; then the
/// logger, the config (exit 1 on its error), the overrides, and the run.
template <typename Options>
int ServiceMain(int argc, const char* const* argv, const ConfigService<Options>& service) {
  CLI::App app{service.description};
  CommonFlags flags;
  app.add_option("--config", flags.config_path, service.config_help)->required();
  if (service.add_flags) service.add_flags(app);
  AddDomainFlag(app, flags.domain);
  AddLogLevelFlag(app, flags.log_level);
  if (const std::optional<int> code = ParseOrExit(app, argc, argv, service.program)) return *code;
  return RunWithLogger(service.program, flags.log_level, [&](const auto& log) {
    std::optional<Options> options = LoadConfig(service, flags.config_path, *log, std::cerr);
    if (!options) return 1;
    if (service.override) service.override(*options);
    if (flags.domain) options->domain_id = *flags.domain;
    return service.run(std::move(*options), log);
  });
}

/// The same for an app class built from the options and the logger whose
/// Run() returns the exit code (RunApp).
template <typename App, typename Options>
int ServiceMain(int argc, const char* const* argv, ConfigService<Options> service) {
  service.run = RunApp<App, Options>;
  return ServiceMain(argc, argv, service);
}

}  // namespace wellclear::service
