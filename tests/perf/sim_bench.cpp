// The offline simulator, grid neighbour search against brute force over
// every pair (range(1): 1 grid, 0 brute force). BM_SuperConflict runs the
// paper's super conflict (41 vehicles, 300 s at 0.01 s: 30,000 control
// steps) whole; BM_GeneratedStep times single control steps of a generated
// airspace (wellclear-sim run --generate) of N vehicles, one per hectare
// (side 100 sqrt(N) m), and 1 obstacle per 10 vehicles. Both report
// agent-steps per second of CPU time (counter "agent_steps");
// BM_GeneratedStepThreads the same steps on 1 and 2 threads, per second of
// wall time.
// Run: build/release/bin/sim_bench
#include <benchmark/benchmark.h>
#include <cmath>
#include <memory>
#include <string>

#include "sim_app.hpp"

#include "wellclear/config/scenario_file.hpp"
#include "wellclear/sim/simulator.hpp"

namespace {

using wellclear::sim::NeighbourSearch;

wellclear::sim::Scenario SuperConflict() {
  const auto loaded = wellclear::config::LoadScenarioFile(
      std::string(WELLCLEAR_SOURCE_DIR) + "/deploy/scenarios/paper_super_conflict.textproto");
  if (!loaded) throw std::runtime_error(loaded.error().message);
  return loaded.value().scenario;
}

NeighbourSearch SearchOf(const benchmark::State& state) {
  return state.range(1) != 0 ? NeighbourSearch::kGrid : NeighbourSearch::kBruteForce;
}

void BM_SuperConflict(benchmark::State& state) {
  const wellclear::sim::Scenario scenario = SuperConflict();
  wellclear::sim::Summary summary;
  long steps = 0;
  for (auto _ : state) {
    wellclear::sim::Simulator sim(scenario, SearchOf(state));
    while (!sim.done()) sim.Step();
    steps += sim.total_steps();
    summary = sim.summary();
    benchmark::DoNotOptimize(summary);
  }
  state.counters["agent_steps"] =
      benchmark::Counter(static_cast<double>(steps) * static_cast<double>(scenario.vehicles.size()),
                         benchmark::Counter::kIsRate);
  state.counters["conflicts"] = summary.conflicts;
}
BENCHMARK(BM_SuperConflict)
    ->ArgsProduct({{41}, {1, 0}})
    ->ArgNames({"vehicles", "grid"})
    ->Unit(benchmark::kMillisecond);

// Single control steps of the generated airspace of `vehicles` on `threads`.
void GeneratedSteps(benchmark::State& state, int vehicles, NeighbourSearch search, int threads) {
  wellclear::sim_app::GenerateSpec spec;
  spec.vehicles = vehicles;
  spec.area_m = 100.0 * std::sqrt(static_cast<double>(spec.vehicles));
  spec.obstacles = spec.vehicles / 10;
  spec.seed = 1;
  const wellclear::sim::Scenario scenario = wellclear::sim_app::GenerateScenario(spec);
  auto sim = std::make_unique<wellclear::sim::Simulator>(scenario, search, threads);
  long steps = 0;
  for (auto _ : state) {
    if (sim->done()) {
      state.PauseTiming();
      sim = std::make_unique<wellclear::sim::Simulator>(scenario, search, threads);
      state.ResumeTiming();
    }
    sim->Step();
    ++steps;
  }
  state.counters["agent_steps"] = benchmark::Counter(
      static_cast<double>(steps) * static_cast<double>(spec.vehicles), benchmark::Counter::kIsRate);
}

void BM_GeneratedStep(benchmark::State& state) {
  GeneratedSteps(state, static_cast<int>(state.range(0)), SearchOf(state), 1);
}
BENCHMARK(BM_GeneratedStep)
    ->ArgsProduct({{1000, 10000}, {1, 0}})
    ->ArgNames({"vehicles", "grid"})
    ->Unit(benchmark::kMillisecond);

// The same on `threads` (a Simulator's WorkerPool): wall time, so the rate
// is what the threads give together; the CPU time of the whole process
// beside it.
void BM_GeneratedStepThreads(benchmark::State& state) {
  GeneratedSteps(state, static_cast<int>(state.range(0)), NeighbourSearch::kGrid,
                 static_cast<int>(state.range(1)));
}
BENCHMARK(BM_GeneratedStepThreads)
    ->ArgsProduct({{1000, 10000}, {1, 2}})
    ->ArgNames({"vehicles", "threads"})
    ->UseRealTime()
    ->MeasureProcessCPUTime()
    ->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
