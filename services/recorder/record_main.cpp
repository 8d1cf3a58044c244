// wellclear-record: the wellclear topics into a recording file.
#include <CLI/CLI.hpp>
#include <cmath>
#include <exception>
#include <iostream>
#include <string>
#include <vector>

#include "cli.hpp"
#include "record_app.hpp"

int main(int argc, char** argv) {
  try {
    namespace rec = wellclear::recorder;
    CLI::App app{
        "wellclear-record: every valid sample of the chosen wellclear topics, with its receive "
        "time, into a recording file (read it back with wellclear-replay; Cyclone DDS reads its "
        "configuration from CYCLONEDDS_URI). Stops at --duration or SIGINT/SIGTERM; the file is "
        "flushed every 100 ms, so even a killed recorder leaves it readable."};
    rec::RecordOptions options;
    std::vector<double> origin;
    std::string log_level = "info";
    app.add_option("--out", options.out, "recording file to write (replaced if it exists)")
        ->required();
    rec::AddTopicsOption(app, options.topics, "topics to record");
    app.add_option("--duration", options.duration_s, "stop after S seconds (0 = at SIGINT/SIGTERM)")
        ->check(CLI::NonNegativeNumber)
        ->capture_default_str();
    app.add_option("--domain", options.domain, "DDS domain id (default: Cyclone's default domain)")
        ->check(CLI::Range(0, 230));
    app.add_option("--origin", origin,
                   "geodetic origin of the local frame LAT,LON[,HEIGHT] (degrees, metres above the "
                   "WGS-84 ellipsoid), stored in the header")
        ->delimiter(',')
        ->expected(2, 3);
    app.add_option("--log-level", log_level, "trace, debug, info, warn, error or off")
        ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error", "off"}))
        ->capture_default_str();
    try {
      app.parse(argc, argv);
      if (!origin.empty()) {
        const double height = origin.size() == 3 ? origin[2] : 0.0;
        if (!(std::abs(origin[0]) <= 90) || !(std::abs(origin[1]) <= 180) ||
            !std::isfinite(height)) {
          throw CLI::ValidationError("--origin", "latitude must be -90..90, longitude -180..180");
        }
        options.origin = wellclear::record::GeodeticOrigin{origin[0], origin[1], height};
      }
    } catch (const CLI::ParseError& e) {
      return rec::ExitForParseError(app, e, "wellclear-record", std::cout, std::cerr);
    }
    options.description = rec::DescribeInvocation(argc, argv);
    const auto log = rec::MakeLogger("wellclear-record", log_level);
    try {
      if (const wellclear::Result<void> r = rec::RunRecord(options, *log); !r) {
        log->error("{}", r.error().message);
        return 1;
      }
      return 0;
    } catch (const std::exception& e) {
      log->error("{}", e.what());
      return 1;
    }
  } catch (const std::exception& e) {  // e.g. the logger cannot be made
    std::cerr << "wellclear-record: " << e.what() << '\n';
    return 1;
  }
}
