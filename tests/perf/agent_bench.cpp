// One control tick of the vehicle agent with N tracks: hand the tick's N
// track samples to the agent, propagate them to now, combine parallel ones,
// compute the command (AgentCore::OnTrack × N + Tick) — and, in the second
// benchmark, take them from a DDS reader first (same process, loopback
// configuration). Reported as time per tick. Run: build/release/bin/agent_bench
#include <benchmark/benchmark.h>
#include <cstdlib>
#include <random>
#include <vector>

#include "wellclear/bus/participant.hpp"
#include "wellclear/bus/reader.hpp"
#include "wellclear/bus/writer.hpp"
#include "wellclear/guidance/agent_core.hpp"

namespace wellclear::guidance {
namespace {

constexpr StampNs kT0 = 1'800'000'000'000'000'000;

std::vector<Track> RandomTracks(int n) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> pos(-2000.0, 2000.0), vel(-15.0, 15.0), r(0.5, 20.0);
  std::vector<Track> out;
  for (int i = 0; i < n; ++i) {
    Track t;
    t.track_id = "t" + std::to_string(i);
    t.stamp_ns = kT0 - 30'000'000;
    t.position = Vec2(pos(rng), pos(rng));
    t.velocity = Vec2(vel(rng), vel(rng));
    t.radius_m = r(rng);
    t.status = TrackStatus::kConfirmed;
    t.position_covariance = Mat2::Identity() * 4.0;
    out.push_back(std::move(t));
  }
  return out;
}

AgentSettings Settings() {
  AgentSettings s;
  s.id = "uav1";
  s.vehicle = {6.0, 5.0, 5.0, 7.5};
  s.uncertainty_kappa = 1.0;
  return s;
}

// range(1): how parallel obstacles are grouped: 1 with the grid, 0 by trying
// every pair (the baseline), -1 not at all (combining off).
void BM_AgentTick(benchmark::State& state) {
  const std::vector<Track> tracks = RandomTracks(static_cast<int>(state.range(0)));
  AgentSettings settings = Settings();
  settings.combine_parallel_obstacles = state.range(1) >= 0;
  settings.combine_with_grid = state.range(1) > 0;
  AgentCore core(settings);
  core.SetRoute({Vec2(1000.0, 0.0)});
  const avoidance::Kinematics own{Vec2::Zero(), Vec2(3.0, 0.0)};
  StampNs now = kT0;
  for (auto _ : state) {
    now += 50'000'000;
    for (const Track& t : tracks) core.OnTrack(t, now);
    const TickResult r = core.Tick(own, now);
    benchmark::DoNotOptimize(r.command);
  }
  state.counters["obstacles"] = static_cast<double>(core.obstacles_in_use().size());
}
BENCHMARK(BM_AgentTick)
    ->ArgsProduct({{10, 100, 1000}, {1, 0, -1}})
    ->ArgNames({"tracks", "grid"})
    ->Unit(benchmark::kMicrosecond);

// The same with the samples coming through DDS: write N tracks, then time
// Reader::Take (all of them) + OnTrack + Tick.
void BM_AgentTickWithDdsTake(benchmark::State& state) {
  setenv("CYCLONEDDS_URI", "file://" WELLCLEAR_LOOPBACK_XML, 1);
  const std::vector<Track> tracks = RandomTracks(static_cast<int>(state.range(0)));
  // tests/perf/run.sh sets the domain (59); 77 when run alone.
  const char* domain = std::getenv("WELLCLEAR_TEST_DOMAIN");
  bus::Participant participant(domain != nullptr ? std::atoi(domain) : 77);
  bus::Writer<Track> writer(participant);
  bus::Reader<Track> reader(participant);
  AgentCore core(Settings());
  core.SetRoute({Vec2(1000.0, 0.0)});
  const avoidance::Kinematics own{Vec2::Zero(), Vec2(3.0, 0.0)};
  StampNs now = kT0;
  for (auto _ : state) {
    state.PauseTiming();
    for (const Track& t : tracks) (void)writer.Write(t);
    state.ResumeTiming();
    now += 50'000'000;
    std::size_t taken = 0;
    while (taken < tracks.size()) {
      auto batch = reader.Take();
      if (!batch || batch.value().empty()) break;
      for (const Track& t : batch.value()) core.OnTrack(t, now);
      taken += batch.value().size();
    }
    const TickResult r = core.Tick(own, now);
    benchmark::DoNotOptimize(r.command);
  }
}
BENCHMARK(BM_AgentTickWithDdsTake)->Arg(10)->Arg(100)->Arg(1000)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace wellclear::guidance

BENCHMARK_MAIN();
