// wellclear-record: the wellclear topics into a recording file.
#include "cli.hpp"
#include "record_app.hpp"

#include "wellclear/service/service_main.hpp"

int main(int argc, char** argv) {
  namespace rec = wellclear::recorder;
  namespace svc = wellclear::service;
  CLI::App app{
      "wellclear-record: every valid sample of the chosen wellclear topics, with its receive "
      "time, into a recording file (read it back with wellclear-replay; Cyclone DDS reads its "
      "configuration from CYCLONEDDS_URI). Stops at --duration or SIGINT/SIGTERM. The file is "
      "written in zstd-compressed chunks, one every --flush-interval, so even a killed recorder "
      "leaves it readable up to its last chunk."};
  rec::RecordOptions options;
  std::string log_level = "info";
  rec::DefineRecordCommandLine(app, options, log_level);
  if (const auto code = svc::ParseOrExit(app, argc, argv, "wellclear-record")) return *code;
  options.description = rec::DescribeInvocation(argc, argv);
  return svc::RunWithLogger("wellclear-record", log_level, [&](const auto& log) {
    return svc::ExitCodeOf(rec::RunRecord(options, *log), *log);
  });
}
