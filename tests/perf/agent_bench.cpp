// One control tick of the vehicle agent with N tracks: hand the tick's N
// track samples to the agent, propagate them to now, combine parallel ones,
// compute the command (AgentCore::OnTrack × N + Tick) — and, in the second
// benchmark, take them from a DDS reader first (same process, loopback
// configuration). Reported as time per tick. Run: build/release/bin/agent_bench
#include <dds/ddsi/ddsi_serdata.h>

#include <array>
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

// The same with every track's velocity new at every tick (two sets taken in
// turn, 1 cm/s apart): a tracker that updates every track between two
// ticks. The ticks of BM_AgentTick see the velocities of the tick before (a
// track coasting between measurements), whose parallel pairs combining
// reuses; these cannot.
void BM_AgentTickFreshTracks(benchmark::State& state) {
  const std::vector<Track> tracks = RandomTracks(static_cast<int>(state.range(0)));
  std::vector<Track> turned = tracks;
  for (Track& t : turned) t.velocity += Vec2(0.01, 0.0);
  AgentCore core(Settings());
  core.SetRoute({Vec2(1000.0, 0.0)});
  const avoidance::Kinematics own{Vec2::Zero(), Vec2(3.0, 0.0)};
  StampNs now = kT0;
  bool odd = false;
  for (auto _ : state) {
    now += 50'000'000;
    for (const Track& t : odd ? turned : tracks) core.OnTrack(t, now);
    odd = !odd;
    const TickResult r = core.Tick(own, now);
    benchmark::DoNotOptimize(r.command);
  }
}
BENCHMARK(BM_AgentTickFreshTracks)->Arg(1000)->ArgName("tracks")->Unit(benchmark::kMicrosecond);

// How far a sample goes in RunDdsTake.
enum class Stage {
  kCdr,      // dds_takecdr: Cyclone's take without deserialising (the floor)
  kCyclone,  // dds_take into reused samples alone (the path of types cdr.hpp does not decode)
  kConvert,  // Reader::TakeAll with a handler that does nothing: take, decoding, validation
  kAgent,    // + AgentCore::OnTrack
  kTick,     // + one AgentCore::Tick after the take
};

// Cyclone's part of a take alone: dds_take of everything waiting into
// reused idlc samples (what Reader did for every type before it decoded the
// serialised samples itself, cdr.hpp, and still does for the others), or
// dds_takecdr of the serialised samples, released at once.
class RawTaker {
 public:
  static constexpr std::size_t kBatch = bus::Reader<Track>::kMaxBatch;
  // Returns the valid samples taken.
  std::size_t TakeAllSerialised(dds_entity_t reader) {
    std::array<ddsi_serdata*, kBatch> serdata{};
    std::size_t valid = 0;
    for (;;) {
      const dds_return_t n =
          dds_takecdr(reader, serdata.data(), kBatch, infos_.data(), DDS_ANY_STATE);
      for (dds_return_t i = 0; i < n; ++i) {
        const auto k = static_cast<std::size_t>(i);
        valid += infos_[k].valid_data;
        ddsi_serdata_unref(serdata[k]);
      }
      if (n < static_cast<dds_return_t>(kBatch)) return valid;
    }
  }
  // Returns the valid samples taken.
  std::size_t TakeAll(dds_entity_t reader) {
    std::size_t valid = 0;
    for (;;) {
      const dds_return_t n =
          dds_take(reader, samples_.pointers.data(), infos_.data(), kBatch, kBatch);
      for (dds_return_t i = 0; i < n; ++i) valid += infos_[static_cast<std::size_t>(i)].valid_data;
      if (n < static_cast<dds_return_t>(kBatch)) return valid;
    }
  }

 private:
  bus::SampleBuffers<Track, kBatch> samples_;
  std::array<dds_sample_info_t, kBatch> infos_{};
};

// N tracks through DDS on one participant (loopback.xml): written before
// each timed part, taken the agent's way (Reader::TakeAll: Cyclone's take,
// the decoding into the reader's reused message, validation) into
// AgentCore::OnTrack, as far as `stage`. Returns the samples taken.
std::size_t RunDdsTake(benchmark::State& state, Stage stage) {
  setenv("CYCLONEDDS_URI", "file://" WELLCLEAR_LOOPBACK_XML, 1);
  const std::vector<Track> tracks = RandomTracks(static_cast<int>(state.range(0)));
  // tests/perf/run.sh sets the domain (59); 77 when run alone.
  const char* domain = std::getenv("WELLCLEAR_TEST_DOMAIN");
  bus::Participant participant(domain != nullptr ? std::atoi(domain) : 77);
  bus::Writer<Track> writer(participant);
  bus::Reader<Track> reader(participant);
  RawTaker raw;
  AgentCore core(Settings());
  core.SetRoute({Vec2(1000.0, 0.0)});
  const avoidance::Kinematics own{Vec2::Zero(), Vec2(3.0, 0.0)};
  StampNs now = kT0;
  std::size_t taken = 0;
  for (auto _ : state) {
    state.PauseTiming();
    for (const Track& t : tracks) (void)writer.Write(t);
    now += 50'000'000;
    state.ResumeTiming();
    if (stage == Stage::kCyclone || stage == Stage::kCdr) {
      taken += stage == Stage::kCdr ? raw.TakeAllSerialised(reader.handle())
                                    : raw.TakeAll(reader.handle());
      continue;
    }
    const Result<std::size_t> n =
        stage == Stage::kConvert
            ? reader.TakeAll([&](const Track& t) { benchmark::DoNotOptimize(&t); }, 1 << 20)
            : reader.TakeAll([&](const Track& t) { core.OnTrack(t, now); }, 1 << 20);
    taken += n ? n.value() : 0;
    if (stage == Stage::kTick) {
      const TickResult r = core.Tick(own, now);
      benchmark::DoNotOptimize(r.command);
    }
  }
  if (taken != tracks.size() * static_cast<std::size_t>(state.iterations()))
    state.SkipWithError("not every sample was taken");
  return taken;
}

// The agent's tick with the samples coming through DDS.
void BM_AgentTickWithDdsTake(benchmark::State& state) { (void)RunDdsTake(state, Stage::kTick); }
BENCHMARK(BM_AgentTickWithDdsTake)->Arg(10)->Arg(100)->Arg(1000)->Unit(benchmark::kMicrosecond);

// The agent's part of a sample alone (issue 23's ≤ 0.2 µs target): the take
// and OnTrack without the tick, per sample.
void TakePerSample(benchmark::State& state, Stage stage) {
  const std::size_t taken = RunDdsTake(state, stage);
  state.SetItemsProcessed(static_cast<std::int64_t>(taken));
  state.counters["per_sample_us"] = benchmark::Counter(
      static_cast<double>(taken) * 1e-6, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
void BM_AgentTakePerSample(benchmark::State& state) { TakePerSample(state, Stage::kAgent); }
BENCHMARK(BM_AgentTakePerSample)->Arg(1000)->Unit(benchmark::kMicrosecond);
// Its parts: Cyclone's take alone, then with our conversion and validation.
void BM_CycloneTakePerSample(benchmark::State& state) { TakePerSample(state, Stage::kCyclone); }
BENCHMARK(BM_CycloneTakePerSample)->Arg(1000)->Unit(benchmark::kMicrosecond);
void BM_ReaderTakePerSample(benchmark::State& state) { TakePerSample(state, Stage::kConvert); }
BENCHMARK(BM_ReaderTakePerSample)->Arg(1000)->Unit(benchmark::kMicrosecond);
// Cyclone's take of the serialised samples, not deserialised: what any
// reader of Cyclone pays before it has a field.
void BM_CdrTakePerSample(benchmark::State& state) { TakePerSample(state, Stage::kCdr); }
BENCHMARK(BM_CdrTakePerSample)->Arg(1000)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace wellclear::guidance

BENCHMARK_MAIN();
