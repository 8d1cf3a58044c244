#pragma once

// Command-line pieces shared by wellclear-record and wellclear-replay.

#include <spdlog/logger.h>

#include <CLI/CLI.hpp>
#include <iosfwd>
#include <memory>
#include <string>
#include <vector>

namespace wellclear::recorder {

/// Adds `--topics a,b,...`, checked against the seven short names.
void AddTopicsOption(CLI::App& app, std::vector<std::string>& topics, const std::string& what);

/// Exit code for a command-line error: 0 for --help (printed to `out`), 2
/// otherwise (one message naming `program` on `err`).
int ExitForParseError(const CLI::App& app, const CLI::ParseError& error, const char* program,
                      std::ostream& out, std::ostream& err);

/// The program's logger on stderr, also made spdlog's default (the bus
/// readers log rejected samples there).
std::shared_ptr<spdlog::logger> MakeLogger(const std::string& name, const std::string& level);

/// "host H, pid P: ARGV0 ARG1 ..." for a recording's header.
std::string DescribeInvocation(int argc, const char* const* argv);

}  // namespace wellclear::recorder
