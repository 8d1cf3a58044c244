#pragma once

// wellclear-sim batch: the Monte Carlo safety assessment of the paper's law
// against the traditional barrier (libs/sim batch.hpp), with a progress bar
// and a table of 95% intervals. main.cpp only parses flags.

#include <iosfwd>
#include <nlohmann/json.hpp>
#include <optional>
#include <span>
#include <string>

#include "wellclear/sim/batch.hpp"

namespace wellclear::sim_app {

struct BatchOptions {
  std::uint64_t encounters = 1000;
  std::uint64_t seed = 1;
  double latency_ms = 0.0;
  double noise_m = 0.0;
  bool compensate_latency = false;
  int threads = 0;  ///< 0: every core (std::thread::hardware_concurrency)
  std::optional<std::string> json_path;
};

/// The batch's settings from the command line (DESIGN.md §4 law defaults).
sim::BatchSettings BatchSettingsFor(const BatchOptions& options);

/// Runs the batch: a progress bar on `log` (redrawn at most every 0.2 s),
/// the table to `out`, the JSON to `json_path`. 0, or 1 if the JSON cannot
/// be written.
int BatchCommand(const BatchOptions& options, std::ostream& out, std::ostream& log);

/// The settings and every group's figures, as `--json` writes them.
nlohmann::ordered_json BatchJson(const sim::BatchSettings& settings,
                                 std::span<const sim::GroupFigures> groups, double wall_time_s);

/// The table `out` gets: one row per group and law (Markdown).
std::string BatchTable(std::span<const sim::GroupFigures> groups);

}  // namespace wellclear::sim_app
