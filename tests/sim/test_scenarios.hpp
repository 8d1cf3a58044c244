#pragma once

// Scenarios the simulator's whole-run tests share (neighbour search, sectors).

#include <stdexcept>
#include <string>

#include "sim_app.hpp"

#include "wellclear/config/scenario_file.hpp"
#include "wellclear/sim/scenario.hpp"

namespace wellclear::sim::testing {

/// The paper's 41 vehicles (deploy/scenarios/paper_super_conflict.textproto)
/// for their first 90 s at 20 Hz, to keep a test short: both circles meet in
/// the centre. Throws std::runtime_error when the file does not load.
inline Scenario ShortSuperConflict() {
  const Result<config::LoadedScenario> loaded = config::LoadScenarioFile(
      std::string(WELLCLEAR_SOURCE_DIR) + "/deploy/scenarios/paper_super_conflict.textproto");
  if (!loaded) throw std::runtime_error(loaded.error().message);
  Scenario scenario = loaded.value().scenario;
  scenario.duration_s = 90.0;
  scenario.control_period_s = 0.05;
  return scenario;
}

/// A generated airspace (wellclear-sim's generator, seed 7).
inline Scenario Generated(int vehicles, double area_m, int obstacles, double duration_s) {
  sim_app::GenerateSpec spec;
  spec.vehicles = vehicles;
  spec.area_m = area_m;
  spec.seed = 7;
  spec.obstacles = obstacles;
  spec.duration_s = duration_s;
  return sim_app::GenerateScenario(spec);
}

}  // namespace wellclear::sim::testing
