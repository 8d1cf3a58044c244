// One conflict-monitor cycle (Monitor::Evaluate: staleness, propagation,
// pair search, hysteresis, lifecycle) with 1,000 / 10,000 / 20,000 objects at
// a bounded density — half vehicles, half tracks, 100 objects per km², up to
// 15 m/s — with the grid and with brute force over all pairs.
#include <benchmark/benchmark.h>
#include <cmath>
#include <random>
#include <string>

#include "../monitor/test_objects.hpp"

#include "wellclear/monitor/monitor.hpp"

namespace wellclear::monitor {
namespace {

constexpr StampNs kNow = 1'800'000'000'000'000'000;
constexpr double kObjectsPerKm2 = 100.0;
constexpr double kMaxSpeed = 15.0;

Monitor Loaded(std::size_t n, PairSearch search) {
  MonitorConfig config;
  config.search = search;
  Monitor m(config);
  std::mt19937_64 rng(42);
  const double side = std::sqrt(static_cast<double>(n) / kObjectsPerKm2) * 1000.0;
  std::uniform_real_distribution<double> pos(-side / 2, side / 2), unit(0.0, 1.0);
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2 p(pos(rng), pos(rng));
    const double heading = 2 * M_PI * unit(rng), speed = kMaxSpeed * unit(rng);
    const Vec2 v(speed * std::cos(heading), speed * std::sin(heading));
    if (i % 2 == 0) {
      m.OnVehicleState(fixtures::MakeVehicleState("uav" + std::to_string(i), p, v, kNow));
    } else {
      m.OnTrack(fixtures::MakeConfirmedTrack("trk" + std::to_string(i), p, v, kNow, 10));
    }
  }
  return m;
}

void Cycle(benchmark::State& state, PairSearch search) {
  const auto n = static_cast<std::size_t>(state.range(0));
  Monitor m = Loaded(n, search);
  CycleReport r = m.Evaluate(kNow);  // the encounters begin; later cycles are steady
  for (auto _ : state) {
    r = m.Evaluate(kNow);
    benchmark::DoNotOptimize(r);
  }
  state.counters["pairs_checked"] = static_cast<double>(r.pairs_checked);
  state.counters["alerts"] = static_cast<double>(m.ActiveEncounters().size());
  state.counters["reach_m"] = r.reach_m;
}

void BM_MonitorCycleGrid(benchmark::State& state) { Cycle(state, PairSearch::kGrid); }
void BM_MonitorCycleBruteForce(benchmark::State& state) { Cycle(state, PairSearch::kBruteForce); }

BENCHMARK(BM_MonitorCycleGrid)->Arg(1000)->Arg(10000)->Arg(20000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_MonitorCycleBruteForce)
    ->Arg(1000)
    ->Arg(10000)
    ->Arg(20000)
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace wellclear::monitor

BENCHMARK_MAIN();
