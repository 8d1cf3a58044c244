#pragma once

// The Monte Carlo safety assessment (wellclear-sim batch): many random
// encounters, each flown with the paper's law, the extended law
// (docs/safety.md), the traditional barrier and a velocity obstacle, in
// parallel, and the figures with their 95% intervals.

#include <array>
#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "wellclear/sim/encounter.hpp"
#include "wellclear/sim/statistics.hpp"

namespace wellclear::sim {

struct BatchSettings {
  std::uint64_t encounters = 0;
  std::uint64_t seed = 0;
  int threads = 1;  ///< ≥ 1; the results do not depend on it
  EncounterKind kind = EncounterKind::kCrossing;
  /// The laws to fly each encounter with (each at most once), in kLawKinds order.
  std::vector<LawKind> laws{kLawKinds.begin(), kLawKinds.end()};
  EncounterSettings encounter;
};

/// One encounter flown with each law of the batch.
struct EncounterResult {
  std::uint64_t index = 0;
  EncounterKind kind = EncounterKind::kCrossing;
  bool obstacles_faster = false;
  int obstacle_count = 0;
  /// Indexed by LawKind; only the batch's laws are flown.
  std::array<EncounterOutcome, kLawKinds.size()> outcomes{};
  [[nodiscard]] const EncounterOutcome& of(LawKind law) const {
    return outcomes[static_cast<std::size_t>(law)];
  }
  [[nodiscard]] const EncounterOutcome& paper() const { return of(LawKind::kPaper); }
  [[nodiscard]] const EncounterOutcome& traditional() const { return of(LawKind::kTraditional); }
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
  /// arrived within 2 × the straight-line time (straight distance / v_m)
  RateEstimate timely_arrival;
  /// path length to arrival / straight distance − 1, over the encounters
  /// this law arrived in.
  MeanEstimate path_lengthening;
};

/// Each law's figures over one group of encounters.
struct GroupFigures {
  std::string group;  ///< "all", "v_o < v_m", "v_o >= v_m", "v_o < v_m, 1 obstacle"
  std::uint64_t encounters = 0;
  /// One per law of the batch, in its order.
  std::vector<std::pair<LawKind, LawFigures>> laws;
  /// The figures of `law`; precondition: it was flown.
  [[nodiscard]] const LawFigures& of(LawKind law) const;
};

/// The figures over all encounters, then (crossing encounters) over those
/// with slower and with faster obstacles, then over those with one slower
/// obstacle (where the paper proves conflict avoidance, Lemma 2), for each
/// of `laws`. Sums are taken in index order, so equal results give
/// bit-identical figures.
std::vector<GroupFigures> Summarise(std::span<const EncounterResult> results,
                                    std::span<const LawKind> laws);

}  // namespace wellclear::sim
