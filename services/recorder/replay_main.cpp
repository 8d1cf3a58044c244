// wellclear-replay: a recording back onto the bus, or printed as JSON lines.
#include <CLI/CLI.hpp>
#include <exception>
#include <iostream>
#include <string>

#include "cli.hpp"
#include "replay_app.hpp"

int main(int argc, char** argv) {
  try {
    namespace rec = wellclear::recorder;
    CLI::App app{
        "wellclear-replay: republishes a recording made by wellclear-record on its topics, with "
        "the recorded timing scaled by --rate (Cyclone DDS reads its configuration from "
        "CYCLONEDDS_URI). Time stamps inside the samples are kept as recorded unless --restamp. "
        "--print writes one JSON line per entry instead, without DDS."};
    rec::ReplayOptions options;
    bool print = false;
    std::string log_level = "info";
    app.add_option("file", options.file, "recording file")->required()->check(CLI::ExistingFile);
    rec::AddTopicsOption(app, options.topics, "topics to replay");
    app.add_flag(
        "--print", print,
        "print each entry as {\"topic\", \"receive_time_ns\", \"sample\"} JSON (the sample "
        "as wellclear-topic echo prints it) and exit; no DDS");
    auto* rate = app.add_option("--rate", options.rate, "speed factor: 2 = twice as fast")
                     ->check(CLI::PositiveNumber)
                     ->capture_default_str();
    auto* loop =
        app.add_flag("--loop", options.loop, "start again at the end, until SIGINT/SIGTERM");
    auto* restamp = app.add_flag(
        "--restamp", options.restamp,
        "shift each sample's stamps by (now - its receive time), so that services with staleness "
        "checks (agents, monitor) take replayed samples as fresh");
    auto* wait = app.add_option("--wait-match", options.wait_match_s,
                                "seconds to wait for a reader of every replayed topic first")
                     ->check(CLI::NonNegativeNumber)
                     ->capture_default_str();
    auto* domain =
        app.add_option("--domain", options.domain, "DDS domain id (default: Cyclone's default)")
            ->check(CLI::Range(0, 230));
    app.get_option("--print")
        ->excludes(rate)
        ->excludes(loop)
        ->excludes(restamp)
        ->excludes(wait)
        ->excludes(domain);
    app.add_option("--log-level", log_level, "trace, debug, info, warn, error or off")
        ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error", "off"}))
        ->capture_default_str();
    try {
      app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
      return rec::ExitForParseError(app, e, "wellclear-replay", std::cout, std::cerr);
    }
    const auto log = rec::MakeLogger("wellclear-replay", log_level);
    try {
      const wellclear::Result<void> r =
          print ? rec::PrintRecording(options, std::cout, *log) : rec::RunReplay(options, *log);
      if (!r) {
        log->error("{}", r.error().message);
        return 1;
      }
      return 0;
    } catch (const std::exception& e) {
      log->error("{}", e.what());
      return 1;
    }
  } catch (const std::exception& e) {  // e.g. the logger cannot be made
    std::cerr << "wellclear-replay: " << e.what() << '\n';
    return 1;
  }
}
