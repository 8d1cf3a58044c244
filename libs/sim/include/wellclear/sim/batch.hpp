#pragma once

// The Monte Carlo safety assessment (wellclear-sim batch): many random
// encounters, each flown with the paper's law and with the traditional
// barrier, in parallel, and the figures with their 95% intervals.

#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "wellclear/sim/encounter.hpp"
#include "wellclear/sim/statistics.hpp"

namespace wellclear::sim {

struct BatchSettings {
  std::uint64_t encounters = 0;
  std::uint64_t seed = 0;
  int threads = 1;  ///< ≥ 1; the results do not depend on it
  EncounterSettings encounter;
};

/// One encounter flown both ways.
struct EncounterResult {
  std::uint64_t index = 0;
  bool obstacles_faster = false;
  int obstacle_count = 0;
  EncounterOutcome paper;
  EncounterOutcome traditional;
};

/// Generates and flies encounters 0 .. n−1 of the seed on `threads` threads
/// (std::thread, each taking the next index); result i is encounter i
/// whatever the thread count. `on_progress(done)` is called after each
/// encounter, from the worker threads but never two at once.
/// Preconditions (std::invalid_argument): threads ≥ 1, the encounter
/// settings as RunEncounter needs them. An exception in a worker stops the
/// batch and is rethrown here.
std::vector<EncounterResult> RunBatch(
    const BatchSettings& settings, const std::function<void(std::uint64_t done)>& on_progress = {});

/// The figures of one law over a set of encounters.
struct LawFigures {
  RateEstimate loss_of_separation;  ///< filtered distance ≤ r_s + r_k at some instant
  RateEstimate collision;           ///< true distance < r_k at some instant
  RateEstimate arrival;             ///< reached the waypoint within the time limit
  /// path length to arrival / straight distance − 1, over the encounters
  /// this law arrived in.
  MeanEstimate path_lengthening;
};

/// Both laws' figures over one group of encounters.
struct GroupFigures {
  std::string group;  ///< "all", "v_o < v_m", "v_o >= v_m", "v_o < v_m, 1 obstacle"
  std::uint64_t encounters = 0;
  LawFigures paper;
  LawFigures traditional;
};

/// The figures over all encounters, then over those with slower and with
/// faster obstacles, then over those with one slower obstacle (where the
/// paper proves conflict avoidance, Lemma 2). Sums are taken in index order,
/// so equal results give bit-identical figures.
std::vector<GroupFigures> Summarise(std::span<const EncounterResult> results);

}  // namespace wellclear::sim
