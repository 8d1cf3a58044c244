#include "cli.hpp"

#include <unistd.h>

#include <array>
#include <cmath>
#include <memory>

#include "topic_selection.hpp"

#include "wellclear/service/service_main.hpp"

namespace wellclear::recorder {

void AddTopicsOption(CLI::App& app, std::vector<std::string>& topics, const std::string& what) {
  app.add_option("--topics", topics,
                 what + ", comma-separated short names (default all: " + TopicShortNameList() + ")")
      ->delimiter(',')
      ->check(CLI::IsMember(AllTopicShortNames()));
}

void DefineRecordCommandLine(CLI::App& app, RecordOptions& options, std::string& log_level) {
  app.add_option("--out", options.out, "recording file to write (replaced if it exists)")
      ->required();
  AddTopicsOption(app, options.topics, "topics to record");
  app.add_option("--duration", options.duration_s, "stop after S seconds (0 = at SIGINT/SIGTERM)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  app.add_option("--domain", options.domain, "DDS domain id (default: Cyclone's default domain)")
      ->check(CLI::Range(0, 230));
  app.add_flag("--sectors", options.every_sector,
               "also read every airspace sector's partition (services configured with sectors { } "
               "write tracks and vehicle states there); a replay publishes them without sectors");
  app.add_option("--flush-interval", options.flush_interval_s,
                 "seconds between flushes: each closes a compressed chunk, and a killed recorder "
                 "loses at most this much; shorter chunks compress less")
      ->check(CLI::Range(0.01, 60.0))
      ->capture_default_str();
  app.add_option("--compression-level", options.compression_level,
                 "zstd compression level of the recording's chunks: higher is smaller and "
                 "takes more CPU (docs/record-replay.md)")
      ->check(CLI::Range(record::kMinCompressionLevel, record::kMaxCompressionLevel))
      ->capture_default_str();
  auto origin = std::make_shared<std::vector<double>>();
  app.add_option("--origin", *origin,
                 "geodetic origin of the local frame LAT,LON[,HEIGHT] (degrees, metres above the "
                 "WGS-84 ellipsoid), stored in the header")
      ->delimiter(',')
      ->expected(2, 3);
  service::AddLogLevelFlag(app, log_level);
  // Runs inside parse: a bad origin is a usage error like any other.
  app.callback([&options, origin] {
    const std::vector<double>& o = *origin;
    if (o.empty()) return;
    const double height = o.size() == 3 ? o[2] : 0.0;
    if (!(std::abs(o[0]) <= 90) || !(std::abs(o[1]) <= 180) || !std::isfinite(height)) {
      throw CLI::ValidationError("--origin", "latitude must be -90..90, longitude -180..180");
    }
    options.origin = record::GeodeticOrigin{o[0], o[1], height};
  });
}

void DefineReplayCommandLine(CLI::App& app, ReplayCommandLine& line) {
  ReplayOptions& options = line.options;
  app.add_option("file", options.file, "recording file")->required()->check(CLI::ExistingFile);
  AddTopicsOption(app, options.topics, "topics to replay");
  auto* info = app.add_flag("--info", line.info,
                            "print what the file holds (format version, header, entries per "
                            "topic, time span, chunks, compressed and uncompressed bytes, "
                            "truncated or not) and exit; no DDS");
  auto* print = app.add_flag(
      "--print", line.print,
      "print each entry as {\"topic\", \"receive_time_ns\", \"sample\"} JSON (the sample "
      "as wellclear-topic echo prints it) and exit; no DDS");
  auto* rate = app.add_option("--rate", options.rate, "speed factor: 2 = twice as fast")
                   ->check(CLI::PositiveNumber)
                   ->capture_default_str();
  auto* loop = app.add_flag("--loop", options.loop, "start again at the end, until SIGINT/SIGTERM");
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
  auto* sectors = app.add_option_function<double>(
                         "--sectors",
                         [&options](double side_m) {
                           if (!options.sectors) options.sectors.emplace();
                           options.sectors->side_m = side_m;
                         },
                         "publish tracks and vehicle states into airspace sectors of this side, m "
                         "(docs/sectors.md), the cells within --sector-reach of each object")
                      ->check(CLI::PositiveNumber)
                      ->type_name("SIDE");
  app.add_option("--sector-reach", line.sector_reach_m,
                 "with --sectors: how far from an object its cells reach, m")
      ->check(CLI::NonNegativeNumber)
      ->needs(sectors)
      ->capture_default_str();
  print->excludes(rate)->excludes(loop)->excludes(restamp)->excludes(wait)->excludes(domain);
  print->excludes(sectors);
  info->excludes(print)->excludes(rate)->excludes(loop)->excludes(restamp)->excludes(wait);
  info->excludes(domain)->excludes(sectors)->excludes("--topics");
  service::AddLogLevelFlag(app, line.log_level);
}

std::string DescribeInvocation(int argc, const char* const* argv) {
  std::array<char, 256> host{};
  if (::gethostname(host.data(), host.size() - 1) != 0) host[0] = '\0';
  std::string text =
      "host " + std::string(host.data()) + ", pid " + std::to_string(::getpid()) + ":";
  for (int i = 0; i < argc; ++i) text += " " + std::string(argv[i]);
  return text;
}

}  // namespace wellclear::recorder
