// Seeking in a one-hour recording (issue 25): a synthetic file of the demo's
// traffic mix (about 400 entries/s: vehicle states of 6 vehicles at 20 Hz,
// tracks, plots, truth, status: tests/bus/test_messages.hpp's messages with
// positions that move and plots with noise),
// written as wellclear-record writes it (a chunk every 200 ms), then
//   BM_Open            LogReader::Open: prefix, header and the index (every chunk header);
//   BM_SeekAndNext     Seek to a random instant and read the entry there (reader open);
//   BM_OpenSeekAndNext the same on a freshly opened file, what a browser replay pays per seek;
//   BM_FullScan        every entry from the start: what a seek costs without the index
//                      (a version-1 file's Seek is this scan, to the instant).
// The counters say how big the file is. Run: build/ci/bin/record_bench
// (docs/record-replay.md has a run and the seek / scan ratio).
#include <unistd.h>

#include <benchmark/benchmark.h>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <random>
#include <stdexcept>
#include <string>

#include "../bus/test_messages.hpp"

#include "wellclear/record/log_file.hpp"

namespace wellclear::record {
namespace {

constexpr double kSeconds = 3600.0;
constexpr int kEntriesPerSecond = 400;
constexpr StampNs kT0 = 1'797'286'390'000'000'000;
constexpr StampNs kFlushNs = 200'000'000;  // wellclear-record's default flush interval

Vec2 Circle(double t, int k, double radius) {
  return {radius * std::cos(0.01 * t + k), radius * std::sin(0.01 * t + k)};
}

// Entry i of the mix: per 10 entries 3 vehicle states, 2 tracks, 2 plots,
// 2 truth states, 1 status.
RecordedEntry MakeEntry(std::int64_t i, std::mt19937_64& rng) {
  std::normal_distribution<double> noise(0.0, 3.0);
  const StampNs stamp = kT0 + i * (1'000'000'000 / kEntriesPerSecond);
  const double t = static_cast<double>(i) / kEntriesPerSecond;
  const int k = static_cast<int>(i % 6);
  switch (i % 10) {
    case 0:
    case 1:
    case 2: {
      VehicleState v = bus::testing::FullVehicleState();
      v.vehicle_id = "uav" + std::to_string(k + 1);
      v.stamp_ns = stamp;
      v.position = Circle(t, k, 300.0);
      v.velocity = {-3.0 * std::sin(0.01 * t + k), 3.0 * std::cos(0.01 * t + k)};
      v.command = v.velocity;
      return {"wellclear/vehicle_state", stamp, v};
    }
    case 3:
    case 4: {
      Track r = bus::testing::FullTrack();
      r.track_id = "T" + std::to_string(k + 100);
      r.stamp_ns = stamp;
      r.position = Circle(t, k + 10, 800.0);
      r.velocity = {noise(rng) * 0.1, 10.0};
      r.position_covariance << 9.0 + noise(rng), 0.5, 0.5, 9.0 + noise(rng);
      return {"wellclear/track", stamp, r};
    }
    case 5:
    case 6: {
      Plot p = bus::testing::FullPlot();
      p.stamp_ns = stamp;
      p.position = Circle(t, k + 10, 800.0) + Vec2(noise(rng), noise(rng));
      return {"wellclear/plot", stamp, p};
    }
    case 7:
    case 8: {
      TruthState s = bus::testing::FullTruthState();
      s.object_id = "bird" + std::to_string(k);
      s.stamp_ns = stamp;
      s.position = Circle(t, k + 10, 800.0);
      return {"wellclear/truth", stamp, s};
    }
    default: {
      ServiceStatus s = bus::testing::FullServiceStatus();
      s.service_id = "agent-uav" + std::to_string(k + 1);
      s.stamp_ns = stamp;
      return {"wellclear/status", stamp, s};
    }
  }
}

// The one-hour file, written on first use and removed at exit.
struct HourFile {
  std::string path = (std::filesystem::temp_directory_path() /
                      ("wellclear_record_bench_" + std::to_string(::getpid()) + ".wclog"))
                         .string();
  std::int64_t entries = static_cast<std::int64_t>(kSeconds) * kEntriesPerSecond;
  std::uint64_t uncompressed = 0;
  std::uint64_t bytes = 0;
  std::uint64_t chunks = 0;

  HourFile() {
    RecordingHeader header;
    header.start_time_ns = kT0;
    Result<LogWriter> writer = LogWriter::Create(path, header);
    if (!writer) throw std::runtime_error(writer.error().message);
    std::mt19937_64 rng(25);
    StampNs next_flush = kT0 + kFlushNs;
    for (std::int64_t i = 0; i < entries; ++i) {
      const RecordedEntry e = MakeEntry(i, rng);
      if (e.receive_time_ns >= next_flush) {
        if (!writer.value().Flush()) throw std::runtime_error("flush failed");
        next_flush += kFlushNs;
      }
      if (!writer.value().Append(e)) throw std::runtime_error("append failed");
    }
    if (!writer.value().Flush()) throw std::runtime_error("flush failed");
    uncompressed = writer.value().uncompressed_bytes();
    bytes = writer.value().bytes_written();
    chunks = writer.value().chunks_written();
  }
  ~HourFile() { std::filesystem::remove(path); }
  HourFile(const HourFile&) = delete;
  HourFile& operator=(const HourFile&) = delete;

  static const HourFile& Get() {
    static const HourFile file;
    return file;
  }
  void Count(benchmark::State& state) const {
    state.counters["file_MB"] = static_cast<double>(bytes) / 1e6;
    state.counters["uncompressed_MB"] = static_cast<double>(uncompressed) / 1e6;
    state.counters["chunks"] = static_cast<double>(chunks);
    state.counters["entries"] = static_cast<double>(entries);
  }
};

LogReader Open(const HourFile& file) {
  Result<LogReader> reader = LogReader::Open(file.path);
  if (!reader) throw std::runtime_error(reader.error().message);
  return std::move(reader).value();
}

// Seeks to a random instant of the hour and reads the entry there.
void SeekAndNext(LogReader& reader, std::mt19937_64& rng) {
  std::uniform_int_distribution<StampNs> at(kT0, kT0 + static_cast<StampNs>(kSeconds * 1e9));
  if (!reader.Seek(at(rng))) throw std::runtime_error("seek failed");
  Result<std::optional<RecordedEntry>> next = reader.Next();
  if (!next) throw std::runtime_error(next.error().message);
  benchmark::DoNotOptimize(next.value());
}

void BM_Open(benchmark::State& state) {
  const HourFile& file = HourFile::Get();
  for (auto _ : state) {
    LogReader reader = Open(file);
    benchmark::DoNotOptimize(reader.chunks().size());
  }
  file.Count(state);
}
BENCHMARK(BM_Open)->Unit(benchmark::kMillisecond);

void BM_SeekAndNext(benchmark::State& state) {
  const HourFile& file = HourFile::Get();
  LogReader reader = Open(file);
  std::mt19937_64 rng(1);
  for (auto _ : state) SeekAndNext(reader, rng);
  file.Count(state);
}
BENCHMARK(BM_SeekAndNext)->Unit(benchmark::kMillisecond);

void BM_OpenSeekAndNext(benchmark::State& state) {
  const HourFile& file = HourFile::Get();
  std::mt19937_64 rng(2);
  for (auto _ : state) {
    LogReader reader = Open(file);
    SeekAndNext(reader, rng);
  }
  file.Count(state);
}
BENCHMARK(BM_OpenSeekAndNext)->Unit(benchmark::kMillisecond);

void BM_FullScan(benchmark::State& state) {
  const HourFile& file = HourFile::Get();
  for (auto _ : state) {
    LogReader reader = Open(file);
    std::int64_t n = 0;
    for (;;) {
      Result<std::optional<RecordedEntry>> next = reader.Next();
      if (!next) throw std::runtime_error(next.error().message);
      if (!next.value()) break;
      ++n;
    }
    if (n != file.entries) throw std::runtime_error("entries lost");
  }
  file.Count(state);
}
BENCHMARK(BM_FullScan)->Unit(benchmark::kMillisecond)->Iterations(3);

}  // namespace
}  // namespace wellclear::record

BENCHMARK_MAIN();
