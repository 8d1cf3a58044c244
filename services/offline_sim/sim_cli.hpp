#pragma once

// wellclear-sim's command line: subcommands run, vehicles, batch and fit-gain, and the
// dispatch to their commands (main.cpp parses and calls RunCommand).

#include <CLI/CLI.hpp>
#include <iosfwd>
#include <string>

#include "batch_app.hpp"
#include "gain_fit_app.hpp"
#include "sim_app.hpp"

namespace wellclear::sim_app {

struct CommandLine {
  RunOptions run;
  std::string list_path;  ///< vehicles SCENARIO
  bool missions = false;  ///< vehicles --missions
  BatchOptions batch;
  GainFitOptions fit;
  CLI::App* vehicles_command = nullptr;
  CLI::App* fit_command = nullptr;
  CLI::App* batch_command = nullptr;
};

/// Declares the subcommands on `app` (exactly one required).
void DefineCommandLine(CLI::App& app, CommandLine& line);

/// Runs the parsed subcommand; returns the exit code.
int RunCommand(const CommandLine& line, std::ostream& out, std::ostream& err);

}  // namespace wellclear::sim_app
