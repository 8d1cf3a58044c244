// The velocity command of paper eq. (20) with N obstacles. Reported as
// time per obstacle (the counter "per_obstacle", seconds, shown with an SI
// prefix: "3n" is 3 ns). BM_Reference* time the law as it was before the
// fused loop (tests/avoidance/law_reference.hpp), the baseline of
// BENCHMARKS.md. Run: build/release/bin/avoidance_bench
#include <benchmark/benchmark.h>
#include <random>
#include <vector>

#include "wellclear/avoidance/law.hpp"

namespace wellclear::avoidance {
namespace reference {
// law_reference_call.cpp: the reference out of line, like the library's.
void ComputeCommandOutOfLine(const Vec2& filtered_position, const Vec2& waypoint,
                             std::span<const FilteredObstacle> obstacles,
                             const VehicleParams& vehicle, const LawParams& law,
                             CommandResult& out);
}  // namespace reference
namespace {

const VehicleParams kVehicle{6.0, 5.0, 5.0, 7.5};

// `spread_m` is the half-width of the square the obstacles are scattered in
// around the vehicle: 1000 m leaves most outside the avoidance area (the
// common case), 15 m puts every one inside (the worst case).
std::vector<FilteredObstacle> Scatter(int n, double spread_m) {
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> pos(-spread_m, spread_m);
  std::uniform_real_distribution<double> radius(0.5, 10.0);
  std::vector<FilteredObstacle> out;
  for (int i = 0; i < n; ++i) out.push_back({Vec2(pos(rng), pos(rng)), radius(rng)});
  return out;
}

using CommandFunction = void (*)(const Vec2&, const Vec2&, std::span<const FilteredObstacle>,
                                 const VehicleParams&, const LawParams&, CommandResult&);

void Run(benchmark::State& state, double spread_m, CommandFunction command) {
  const int n = static_cast<int>(state.range(0));
  const std::vector<FilteredObstacle> obstacles = Scatter(n, spread_m);
  const LawParams law;
  CommandResult out;
  Vec2 xi(0.0, 0.0);
  const Vec2 waypoint(300.0, 200.0);
  for (auto _ : state) {
    // The position is opaque to the optimiser: the attraction term cannot be
    // hoisted out of the loop.
    benchmark::DoNotOptimize(xi);
    command(xi, waypoint, obstacles, kVehicle, law, out);
    benchmark::DoNotOptimize(out.command);
    benchmark::ClobberMemory();
  }
  if (n > 0) {
    state.counters["per_obstacle"] =
        benchmark::Counter(static_cast<double>(n), benchmark::Counter::kIsIterationInvariantRate |
                                                       benchmark::Counter::kInvert);
  }
  state.counters["active"] = out.active_count;
}

// The paper's law (no Motion: every extension off).
void PaperCommand(const Vec2& xi, const Vec2& waypoint, std::span<const FilteredObstacle> obstacles,
                  const VehicleParams& vehicle, const LawParams& law, CommandResult& out) {
  ComputeCommand(xi, waypoint, obstacles, vehicle, law, out);
}

void BM_CommandSparse(benchmark::State& state) { Run(state, 1000.0, PaperCommand); }
void BM_CommandAllActive(benchmark::State& state) { Run(state, 15.0, PaperCommand); }
void BM_ReferenceSparse(benchmark::State& state) {
  Run(state, 1000.0, reference::ComputeCommandOutOfLine);
}
void BM_ReferenceAllActive(benchmark::State& state) {
  Run(state, 15.0, reference::ComputeCommandOutOfLine);
}

// The cost of a command that is not per obstacle: the attraction's and the
// command's saturations (a square root and a division each) and the checks,
// with no obstacle at all.
void BM_CommandFixedCost(benchmark::State& state) { Run(state, 0.0, PaperCommand); }
BENCHMARK(BM_CommandFixedCost)->Arg(0);

BENCHMARK(BM_CommandSparse)->Arg(1)->Arg(10)->Arg(100)->Arg(1000);
BENCHMARK(BM_CommandAllActive)->Arg(1)->Arg(10)->Arg(100)->Arg(1000);
BENCHMARK(BM_ReferenceSparse)->Arg(1)->Arg(10)->Arg(100)->Arg(1000);
BENCHMARK(BM_ReferenceAllActive)->Arg(1)->Arg(10)->Arg(100)->Arg(1000);

}  // namespace
}  // namespace wellclear::avoidance

BENCHMARK_MAIN();
