// The MAVLink codec's two hot paths for the autopilot backend: encoding the
// velocity set-point it sends (SET_POSITION_TARGET_LOCAL_NED) and parsing the
// position stream it receives (LOCAL_POSITION_NED frames back to back).
// Target: >= 5 M frames/s each on one core. node-mavlink's rate for the same
// two operations: tests/perf/mavlink_node_rate.js.
#include <array>
#include <benchmark/benchmark.h>
#include <cstdint>
#include <vector>

#include "wellclear/mavlink/codec.hpp"

namespace wellclear::mavlink {
namespace {

void BM_EncodeSetPositionTargetLocalNed(benchmark::State& state) {
  std::array<std::uint8_t, kMaxEncodedLength<SetPositionTargetLocalNed>> buffer{};
  SetPositionTargetLocalNed target{.time_boot_ms = 0,
                                   .target_system = 1,
                                   .target_component = 1,
                                   .coordinate_frame = mav_frame::kLocalNed,
                                   .type_mask = position_target_typemask::kVelocityOnly,
                                   .vx = 3.5F,
                                   .vy = -1.25F,
                                   .vz = 0.5F};
  std::uint8_t sequence = 0;
  std::uint64_t bytes = 0;
  for (auto _ : state) {
    ++target.time_boot_ms;
    target.vx += 0.001F;
    bytes += Encode(FrameHeader{sequence++, 255, 190}, target, std::span<std::uint8_t>(buffer));
    benchmark::DoNotOptimize(buffer.data());
    benchmark::ClobberMemory();
  }
  state.counters["frames"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.SetBytesProcessed(static_cast<std::int64_t>(bytes));
}
BENCHMARK(BM_EncodeSetPositionTargetLocalNed);

void BM_ParseLocalPositionNedStream(benchmark::State& state) {
  constexpr int kFrames = 10'000;
  std::vector<std::uint8_t> stream;
  for (int i = 0; i < kFrames; ++i) {
    const float t = static_cast<float>(i) * 0.02F;
    Encode(FrameHeader{static_cast<std::uint8_t>(i), 1, 1},
           LocalPositionNed{.time_boot_ms = static_cast<std::uint32_t>(i * 20),
                            .x = 100.0F + t,
                            .y = -50.0F + 0.5F * t,
                            .z = -30.0F,
                            .vx = 1.0F,
                            .vy = 0.5F,
                            .vz = 0.01F},
           stream);
  }
  std::uint64_t frames = 0;
  Parser parser;
  for (auto _ : state) {
    float sum = 0;
    parser.Feed(stream);
    while (auto received = parser.Next()) {
      sum += std::get<LocalPositionNed>(received->message).x;
      ++frames;
    }
    benchmark::DoNotOptimize(sum);
  }
  if (parser.stats().bad_crc != 0 ||
      frames != static_cast<std::uint64_t>(kFrames * state.iterations())) {
    state.SkipWithError("the stream did not parse whole");
  }
  state.counters["frames"] =
      benchmark::Counter(static_cast<double>(frames), benchmark::Counter::kIsRate);
  state.SetBytesProcessed(static_cast<std::int64_t>(stream.size() * state.iterations()));
}
BENCHMARK(BM_ParseLocalPositionNedStream);

}  // namespace
}  // namespace wellclear::mavlink

BENCHMARK_MAIN();
