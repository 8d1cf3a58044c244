#pragma once

// Command-line pieces shared by wellclear-record and wellclear-replay.

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "record_app.hpp"
#include "replay_app.hpp"

namespace wellclear::recorder {

/// Adds `--topics a,b,...`, checked against the seven short names.
void AddTopicsOption(CLI::App& app, std::vector<std::string>& topics, const std::string& what);

/// wellclear-record's flags into `options` and `log_level`; --origin is
/// checked (and stored) when the command line is parsed.
void DefineRecordCommandLine(CLI::App& app, RecordOptions& options, std::string& log_level);

/// --print: wellclear-replay prints JSON lines instead of publishing;
/// --info: what the file holds.
struct ReplayCommandLine {
  ReplayOptions options;
  bool print = false;
  bool info = false;
  std::string log_level = "info";
  double sector_reach_m = SectorSettings{}.reach_m;  ///< --sector-reach, into options.sectors
};

/// wellclear-replay's flags into `line`.
void DefineReplayCommandLine(CLI::App& app, ReplayCommandLine& line);

/// "host H, pid P: ARGV0 ARG1 ..." for a recording's header.
std::string DescribeInvocation(int argc, const char* const* argv);

}  // namespace wellclear::recorder
