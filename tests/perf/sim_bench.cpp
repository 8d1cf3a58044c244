// The offline simulator on the paper's super conflict (41 vehicles, 300 s at
// 0.01 s: 30,000 control steps). Reports agent-steps per second (counter
// "agent_steps", per second) and the wall time of one whole run.
// Run: build/release/bin/sim_bench
#include <benchmark/benchmark.h>
#include <string>

#include "wellclear/config/scenario_file.hpp"
#include "wellclear/sim/simulator.hpp"

namespace {

wellclear::sim::Scenario SuperConflict() {
  const auto loaded = wellclear::config::LoadScenarioFile(
      std::string(WELLCLEAR_SOURCE_DIR) + "/deploy/scenarios/paper_super_conflict.textproto");
  if (!loaded) throw std::runtime_error(loaded.error().message);
  return loaded.value().scenario;
}

void BM_SuperConflict(benchmark::State& state) {
  const wellclear::sim::Scenario scenario = SuperConflict();
  wellclear::sim::Summary summary;
  long steps = 0;
  for (auto _ : state) {
    wellclear::sim::Simulator sim(scenario);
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
BENCHMARK(BM_SuperConflict)->Unit(benchmark::kMillisecond)->MinTime(2.0);

}  // namespace

BENCHMARK_MAIN();
