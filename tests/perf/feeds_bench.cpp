// The receiver feeds' decoding on one core: SBS-1 lines (dump1090's 30003)
// and Beast binary + Mode S / ADS-B decoding (30005), each on a stream of a
// busy site's mix. Target for Beast + Mode S: >= 1 M frames/s (a busy site
// sends about 5,000 frames/s).
#include <benchmark/benchmark.h>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "../feeds/mode_s_encoder.hpp"

#include "wellclear/feeds/beast.hpp"
#include "wellclear/feeds/mode_s.hpp"
#include "wellclear/feeds/sbs.hpp"

namespace wellclear::feeds {
namespace {

constexpr int kAircraft = 200;
constexpr int kRounds = 25;  // of each aircraft: position, velocity; identification every 4th

double Lat(int a, int k) { return 48.0 + 0.01 * a + 1e-5 * k; }
double Lon(int a, int k) { return 11.0 + 0.01 * a + 2e-5 * k; }

// kAircraft × kRounds rounds as Beast frames, and their count.
std::string BeastStream(int& frames) {
  std::string out;
  frames = 0;
  for (int k = 0; k < kRounds; ++k) {
    for (int a = 0; a < kAircraft; ++a) {
      const auto icao = static_cast<std::uint32_t>(0x400000 + a);
      auto add = [&](const encoder::LongFrame& f) {
        out += encoder::ToBeast(f, static_cast<std::uint64_t>(k * 1000 + a), 100);
        ++frames;
      };
      add(encoder::EncodeAirbornePosition(icao, Lat(a, k), Lon(a, k), 30000 + 25 * a, k % 2 == 1));
      add(encoder::EncodeAirborneVelocity(icao, 300, 200, -640, true));
      if (k % 4 == 0) add(encoder::EncodeIdentification(icao, "TEST" + std::to_string(a % 1000)));
    }
  }
  return out;
}

void BM_BeastModeSDecode(benchmark::State& state) {
  int frames = 0;
  const std::string stream = BeastStream(frames);
  ModeSConfig config;
  config.reference = LatLon{48.0, 11.0};
  std::int64_t reports = 0;
  for (auto _ : state) {
    BeastSplitter splitter;
    ModeSDecoder decoder(
        config, [&](const AircraftReport&) { ++reports; }, [](const ModeSError&, std::int64_t) {});
    splitter.Feed(std::string_view(stream), [&](const RawFrame& f) {
      decoder.Decode(f.payload(), 1'700'000'000'000'000'000 + static_cast<StampNs>(f.timestamp));
    });
    benchmark::DoNotOptimize(reports);
  }
  state.counters["frames"] = benchmark::Counter(static_cast<double>(state.iterations()) * frames,
                                                benchmark::Counter::kIsRate);
}
BENCHMARK(BM_BeastModeSDecode)->Unit(benchmark::kMillisecond);

void BM_SbsDecode(benchmark::State& state) {
  std::string stream;
  int lines = 0;
  for (int k = 0; k < kRounds; ++k) {
    for (int a = 0; a < kAircraft; ++a) {
      SbsMessage m;
      m.icao = "4" + std::string(5 - std::to_string(a).size(), '0') + std::to_string(a);
      m.transmission_type = 3;
      m.altitude_ft = 30000 + 25 * a;
      m.latitude_deg = Lat(a, k);
      m.longitude_deg = Lon(a, k);
      stream += FormatSbsLine(m, 1'700'000'000'000'000'000) + "\r\n";
      m = SbsMessage{};
      m.icao = "4" + std::string(5 - std::to_string(a).size(), '0') + std::to_string(a);
      m.transmission_type = 4;
      m.ground_speed_kt = 360;
      m.track_deg = 56.3;
      m.vertical_rate_fpm = -640;
      stream += FormatSbsLine(m, 1'700'000'000'000'000'000) + "\r\n";
      lines += 2;
    }
  }
  std::int64_t reports = 0;
  for (auto _ : state) {
    SbsDecoder decoder([&](const AircraftReport&) { ++reports; },
                       [](const SbsError&, std::int64_t) {});
    decoder.Feed(stream, 1'700'000'000'000'000'000);
    benchmark::DoNotOptimize(reports);
  }
  state.counters["frames"] = benchmark::Counter(static_cast<double>(state.iterations()) * lines,
                                                benchmark::Counter::kIsRate);
}
BENCHMARK(BM_SbsDecode)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace wellclear::feeds

BENCHMARK_MAIN();
