#pragma once

// Scenario files (idl/proto/wellclear/scenario.proto, text format) into the
// simulator's domain types, with every check of sim::CheckScenario reported
// against the file's lines.

#include <string>
#include <vector>

#include "wellclear/core/result.hpp"
#include "wellclear/sim/scenario.hpp"

namespace wellclear::config {

struct LoadedScenario {
  sim::Scenario scenario;
  std::vector<std::string> warnings;  ///< "FILE:LINE: FIELD: message", not fatal
};

/// Loads a scenario file. Errors (syntax, unknown field, missing required
/// value, violated law constraint, waypoint inside a static obstacle, ...)
/// come back together as one Error, one "FILE:LINE: FIELD: message" per line.
Result<LoadedScenario> LoadScenarioFile(const std::string& path);

/// The same for text already in memory; `source` names it in messages.
Result<LoadedScenario> ParseScenario(const std::string& text, const std::string& source);

}  // namespace wellclear::config
