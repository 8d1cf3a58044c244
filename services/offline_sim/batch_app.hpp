#pragma once

// wellclear-sim batch: the Monte Carlo safety assessment of the paper's law
// against its extensions, the traditional barrier and a velocity obstacle
// (libs/sim batch.hpp), with a progress bar and a table of 95% intervals.
// main.cpp only parses flags.

#include <iosfwd>
#include <nlohmann/json.hpp>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "wellclear/sim/batch.hpp"

namespace wellclear::sim_app {

struct BatchOptions {
  std::uint64_t encounters = 1000;
  std::uint64_t seed = 1;
  std::string kind = "crossing";  ///< crossing | overtaking
  std::vector<std::string> laws{"paper", "extended", "traditional", "vo"};
  double latency_ms = 0.0;
  double noise_m = 0.0;
  bool compensate_latency = false;
  std::string sensor = "raw";  ///< raw | tracked
  double radar_period_ms = 100.0;
  double radar_sigma_m = 2.0;
  double radar_pd = 1.0;
  double radar_latency_ms = 100.0;
  // The extended law (docs/safety.md); defaults are the recommended ones.
  double kappa = 2.0;
  double latency_margin_ms = 0.0;
  double closing_tau_s = 0.0;
  double look_ahead_s = 0.0;
  double vo_filter_s = 10.0;
  double vo_filter_speed_ratio = 0.0;
  double overtaking_gain = 0.5;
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
