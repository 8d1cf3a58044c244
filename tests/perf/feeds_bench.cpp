// The receiver feeds' decoding on one core: SBS-1 lines (dump1090's 30003),
// Beast binary + Mode S / ADS-B decoding (30005) and ASTERIX CAT048 radar
// plots (UDP 8600), each on a stream of a busy site's mix. Targets: Beast +
// Mode S >= 1 M frames/s (a busy site sends about 5,000 frames/s); ASTERIX
// CAT048 >= 1 M records/s (a radar of 200 targets at a 4 s scan sends 50).
#include <benchmark/benchmark.h>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "../feeds/mode_s_encoder.hpp"

#include "wellclear/feeds/asterix.hpp"
#include "wellclear/feeds/asterix_encode.hpp"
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

// kAircraft × kRounds CAT048 plots as a radar sends them: per scan, blocks
// of 25 records (one UDP datagram each) with the items a Mode S radar fills
// in — I048/010, /140, /020 (2 parts), /040, /070, /090, /220, /240, /161,
// /200: 32 bytes a record with its 2 FSPEC octets.
std::vector<std::vector<std::uint8_t>> Cat048Stream(int& records) {
  constexpr int kPerBlock = 25;
  std::vector<std::vector<std::uint8_t>> out;
  records = 0;
  for (int k = 0; k < kRounds; ++k) {
    std::vector<AsterixPlot> block;
    for (int a = 0; a < kAircraft; ++a) {
      AsterixPlot p;
      p.sac = 25;
      p.sic = 201;
      p.time_of_day_s = 43200.0 + 4.0 * k + a * 0.02;
      AsterixTargetDescriptor d;
      d.type = AsterixTargetType::kModeSRollCall;
      d.octets = 2;
      p.descriptor = d;
      p.rho_nm = 5.0 + 0.6 * a;
      p.theta_deg = std::fmod(1.8 * a + 0.1 * k, 360.0);
      p.mode3a = AsterixMode3A{static_cast<std::uint16_t>(01000 + a), false, false, false};
      p.flight_level = AsterixFlightLevel{300.0 + 0.25 * a, false, false};
      p.address = static_cast<std::uint32_t>(0x400000 + a);
      p.callsign = "TEST" + std::to_string(a % 1000);
      p.track_number = static_cast<std::uint16_t>(a);
      p.ground_speed_kt = 420.0;
      p.heading_deg = 56.3;
      block.push_back(p);
      if (static_cast<int>(block.size()) == kPerBlock || a + 1 == kAircraft) {
        auto bytes = EncodeAsterixBlock(block);
        if (!bytes) throw std::runtime_error(bytes.error().message);
        out.push_back(std::move(bytes.value()));
        records += static_cast<int>(block.size());
        block.clear();
      }
    }
  }
  return out;
}

void BM_AsterixCat048Decode(benchmark::State& state) {
  int records = 0;
  const auto datagrams = Cat048Stream(records);
  std::int64_t plots = 0;
  AsterixHandlers handlers;
  handlers.plot = [&](const AsterixPlot&) { ++plots; };
  for (auto _ : state) {
    AsterixDecoder decoder(handlers);
    for (const auto& d : datagrams) decoder.Feed(d, 1'700'000'000'000'000'000);
    benchmark::DoNotOptimize(plots);
  }
  if (plots != static_cast<std::int64_t>(state.iterations()) * records) {
    state.SkipWithError("not every record decoded");
  }
  state.counters["frames"] = benchmark::Counter(static_cast<double>(state.iterations()) * records,
                                                benchmark::Counter::kIsRate);
}
BENCHMARK(BM_AsterixCat048Decode)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace wellclear::feeds

BENCHMARK_MAIN();
