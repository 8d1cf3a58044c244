#include "wellclear/sim/batch.hpp"

#include <algorithm>
#include <atomic>
#include <exception>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>

namespace wellclear::sim {
namespace {

template <typename InGroup>
LawFigures Figures(std::span<const EncounterResult> results, const InGroup& in_group, LawKind law) {
  std::uint64_t trials = 0, separation = 0, collision = 0, arrival = 0, timely = 0;
  std::vector<double> lengthening;
  for (const EncounterResult& r : results) {
    if (!in_group(r)) continue;
    const EncounterOutcome& o = r.of(law);
    ++trials;
    separation += o.loss_of_separation ? 1 : 0;
    collision += o.collision ? 1 : 0;
    if (o.arrived) {
      ++arrival;
      timely += o.arrival_time_s <= 2.0 * o.straight_time_s ? 1 : 0;
      lengthening.push_back(o.path_length_m / o.straight_distance_m - 1.0);
    }
  }
  return {WilsonInterval(separation, trials), WilsonInterval(collision, trials),
          WilsonInterval(arrival, trials), WilsonInterval(timely, trials),
          MeanInterval(lengthening)};
}

}  // namespace

std::vector<EncounterResult> RunBatch(const BatchSettings& settings,
                                      const std::function<void(std::uint64_t done)>& on_progress) {
  if (settings.threads < 1) throw std::invalid_argument("RunBatch: threads must be >= 1");
  std::vector<EncounterResult> results(settings.encounters);
  std::atomic<std::uint64_t> next{0};
  std::atomic<bool> failed{false};
  std::mutex mutex;  // guards done, error and on_progress
  std::uint64_t done = 0;
  std::exception_ptr error;

  auto work = [&] {
    for (std::uint64_t i = next++; i < settings.encounters && !failed; i = next++) {
      try {
        const Encounter e = Generate(settings.kind, settings.seed, i);
        EncounterResult& r = results[i];
        r.index = i;
        r.kind = e.kind;
        r.obstacles_faster = e.obstacles_faster;
        r.obstacle_count = static_cast<int>(e.obstacles.size());
        for (const LawKind law : settings.laws) {
          r.outcomes[static_cast<std::size_t>(law)] = RunEncounter(e, law, settings.encounter);
        }
      } catch (...) {
        const std::lock_guard lock(mutex);
        if (!error) error = std::current_exception();
        failed = true;
        return;
      }
      const std::lock_guard lock(mutex);
      ++done;
      if (on_progress) on_progress(done);
    }
  };
  std::vector<std::thread> workers;
  for (int t = 1; t < settings.threads; ++t) workers.emplace_back(work);
  work();
  for (std::thread& w : workers) w.join();
  if (error) std::rethrow_exception(error);
  return results;
}

const LawFigures& GroupFigures::of(LawKind law) const {
  for (const auto& [kind, figures] : laws) {
    if (kind == law) return figures;
  }
  throw std::invalid_argument("GroupFigures: law " + std::string(LawName(law)) + " not flown");
}

std::vector<GroupFigures> Summarise(std::span<const EncounterResult> results,
                                    std::span<const LawKind> laws) {
  std::vector<GroupFigures> out;
  auto group = [&](const char* name, const auto& in_group) {
    GroupFigures g;
    g.group = name;
    for (const LawKind law : laws) g.laws.emplace_back(law, Figures(results, in_group, law));
    g.encounters = 0;
    for (const EncounterResult& r : results) g.encounters += in_group(r) ? 1 : 0;
    out.push_back(std::move(g));
  };
  group("all", [](const EncounterResult&) { return true; });
  const bool crossing = std::any_of(results.begin(), results.end(), [](const EncounterResult& r) {
    return r.kind == EncounterKind::kCrossing;
  });
  if (!crossing) return out;
  group("v_o < v_m", [](const EncounterResult& r) { return !r.obstacles_faster; });
  group("v_o >= v_m", [](const EncounterResult& r) { return r.obstacles_faster; });
  group("v_o < v_m, 1 obstacle",
        [](const EncounterResult& r) { return !r.obstacles_faster && r.obstacle_count == 1; });
  return out;
}

}  // namespace wellclear::sim
