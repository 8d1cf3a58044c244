#pragma once

// Shared by the paper and golden tests: run a shipped scenario file.

#include <gtest/gtest.h>
#include <string>

#include "wellclear/config/scenario_file.hpp"
#include "wellclear/sim/simulator.hpp"

namespace wellclear::sim {

inline std::string ScenarioPath(const std::string& name) {
  return std::string(WELLCLEAR_SOURCE_DIR) + "/deploy/scenarios/" + name + ".textproto";
}

/// Loads deploy/scenarios/NAME.textproto (failing the test on an error) and
/// runs it to its end.
inline Summary RunShippedScenario(const std::string& name) {
  const Result<config::LoadedScenario> loaded = config::LoadScenarioFile(ScenarioPath(name));
  if (!loaded) {
    ADD_FAILURE() << loaded.error().message;
    return {};
  }
  return Run(loaded.value().scenario);
}

}  // namespace wellclear::sim
