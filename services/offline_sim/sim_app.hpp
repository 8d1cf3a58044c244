#pragma once

// wellclear-sim: runs a scenario file offline and writes what a reader of the
// paper looks at (summary JSON, CSV, SVG figures). main.cpp only parses flags.

#include <iosfwd>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "wellclear/core/result.hpp"
#include "wellclear/sim/simulator.hpp"

namespace wellclear::sim_app {

struct RunOptions {
  std::string scenario_path;  ///< empty with `generate`
  /// `--generate`: a dense random airspace instead of a file (GenerateSpec).
  std::optional<std::string> generate;
  std::optional<std::string> summary_json_path;
  std::optional<std::string> csv_path;
  std::optional<std::string> trajectory_svg_path;
  std::optional<std::string> distance_svg_path;
  /// `--threads`: the step in that many parts at once (the same results on
  /// any number, bit for bit); 0 = every core.
  int threads = 1;
};

/// Loads, runs and writes the requested outputs. Prints warnings and a
/// progress line per quarter on long runs to `log`, the summary to `out`.
/// Returns the process exit code: 0 done, 1 bad scenario or unwritable output.
int RunScenarioCommand(const RunOptions& options, std::ostream& out, std::ostream& log);

/// What `--generate` makes: N vehicles with random start and goal in a
/// square of side `area_m` centred on the origin, the paper's super-conflict
/// parameters (v_m = 5 m/s, l = 5, r_s = 15 m, r_a = 22.5 m), and M
/// constant-velocity obstacles (r = 5 m, 1-8 m/s, random heading) in the
/// same square. Deterministic for a seed.
struct GenerateSpec {
  int vehicles = 0;
  double area_m = 0.0;
  unsigned seed = 1;
  int obstacles = 0;
  double duration_s = 60.0;
};

/// Parses "vehicles=N,area=A[,seed=S][,obstacles=M][,duration=D]" (N ≥ 1,
/// A > 0 in metres, M ≥ 0, D > 0 in seconds); the error names the key.
Result<GenerateSpec> ParseGenerateSpec(const std::string& text);

/// The scenario of `spec`, named "generated_N_A_S".
sim::Scenario GenerateScenario(const GenerateSpec& spec);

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
