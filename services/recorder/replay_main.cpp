// wellclear-replay: a recording back onto the bus, or printed as JSON lines.
#include <iostream>

#include "cli.hpp"
#include "replay_app.hpp"

#include "wellclear/service/service_main.hpp"

int main(int argc, char** argv) {
  namespace rec = wellclear::recorder;
  namespace svc = wellclear::service;
  CLI::App app{
      "wellclear-replay: republishes a recording made by wellclear-record on its topics, with "
      "the recorded timing scaled by --rate (Cyclone DDS reads its configuration from "
      "CYCLONEDDS_URI). Time stamps inside the samples are kept as recorded unless --restamp. "
      "--print writes one JSON line per entry instead, --info what the file holds, both "
      "without DDS."};
  rec::ReplayCommandLine line;
  rec::DefineReplayCommandLine(app, line);
  if (const auto code = svc::ParseOrExit(app, argc, argv, "wellclear-replay")) return *code;
  if (line.options.sectors) line.options.sectors->reach_m = line.sector_reach_m;
  return svc::RunWithLogger("wellclear-replay", line.log_level, [&](const auto& log) {
    const rec::ReplayOptions& o = line.options;
    if (line.info) return svc::ExitCodeOf(rec::PrintInfo(o, std::cout), *log);
    return svc::ExitCodeOf(
        line.print ? rec::PrintRecording(o, std::cout, *log) : rec::RunReplay(o, *log), *log);
  });
}
