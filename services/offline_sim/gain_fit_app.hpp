#pragma once

// wellclear-sim fit-gain: the model's gain l fitted to a vehicle's log of
// commanded and measured velocity (libs/avoidance gain_fit.hpp), for the
// agent's `gain_l` when it flies a real autopilot (docs/vehicles.md).

#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include "wellclear/avoidance/gain_fit.hpp"
#include "wellclear/core/result.hpp"

namespace wellclear::sim_app {

struct GainFitOptions {
  std::string log_path;
  std::optional<std::string> mode;  ///< keep only the rows of this mode
  double max_delay_ms = 300.0;
  std::optional<std::string> json_path;
};

/// The samples of a log: CSV with a header naming the columns t (s),
/// cmd_vx, cmd_vy, vx, vy (m/s; any order, other columns ignored; an
/// optional `mode`), or JSON lines with those keys. Rows of another mode
/// than `mode` (when given) are skipped. An Error names the line.
Result<std::vector<avoidance::VelocitySample>> ReadVelocityLog(
    const std::string& path, const std::optional<std::string>& mode);

/// Reads, fits without and with a delay, prints the result (and the line
/// for the agent's config) to `out`; 0, or 1 with the reason on `err`.
int GainFitCommand(const GainFitOptions& options, std::ostream& out, std::ostream& err);

}  // namespace wellclear::sim_app
