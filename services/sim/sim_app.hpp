#pragma once

// wellclear-sim: runs a scenario file offline and writes what a reader of the
// paper looks at (summary JSON, CSV, SVG figures). main.cpp only parses flags.

#include <iosfwd>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "wellclear/sim/simulator.hpp"

namespace wellclear::sim_app {

struct RunOptions {
  std::string scenario_path;
  std::optional<std::string> summary_json_path;
  std::optional<std::string> csv_path;
  std::optional<std::string> trajectory_svg_path;
  std::optional<std::string> distance_svg_path;
};

/// Loads, runs and writes the requested outputs. Prints warnings and a
/// progress line per quarter on long runs to `log`, the summary to `out`.
/// Returns the process exit code: 0 done, 1 bad scenario or unwritable output.
int RunScenarioCommand(const RunOptions& options, std::ostream& out, std::ostream& log);

/// `wellclear-sim vehicles`: the scenario's vehicle ids, one per line, to
/// `out` (deploy/demo.sh starts one agent per line); with `missions`, one
/// Mission JSON per line instead (the IDL field names, revision 1), for
/// `wellclear-topic pub mission`. 0, or 1 for a bad file.
int ListVehiclesCommand(const std::string& scenario_path, bool missions, std::ostream& out,
                        std::ostream& log);

/// The summary JSON object, with exactly the keys of the issue, in order.
nlohmann::ordered_json SummaryJson(const sim::Summary& summary);

/// CSV: one row per vehicle per output sample.
std::string CsvHeader();
void AppendCsvRows(const sim::Scenario& scenario, const sim::Snapshot& snapshot, std::string& csv);

}  // namespace wellclear::sim_app
