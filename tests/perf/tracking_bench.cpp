// The tracker on one simulated radar at 10 Hz: N targets flying straight at
// 5–30 m/s in random directions over a square, Pd = 0.9, σ = 2 m, and
// N/10 false plots per scan. The scans are made beforehand; the tracker is
// run on the first 3 s outside the timing (tracks confirmed), then each
// iteration updates a copy of it with the next 12 s of scans.
// Reports plots per second (counter "plots", per second, one core) and the
// time per scan.
// Run: build/release/bin/tracking_bench
#include <benchmark/benchmark.h>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "wellclear/sim/radar.hpp"
#include "wellclear/tracking/tracker.hpp"

namespace {

using wellclear::StampNs;
using wellclear::Vec2;
namespace sim = wellclear::sim;
namespace tracking = wellclear::tracking;

constexpr StampNs kT0 = 1'700'000'000LL * wellclear::kNsPerSecond;
constexpr int kWarmUpScans = 30;
constexpr int kTimedScans = 120;

struct Scans {
  std::vector<std::vector<tracking::Plot>> plots;
  std::vector<StampNs> now_ns;
};

Scans MakeScans(int targets, double side_m) {
  sim::RadarParams radar_params;
  radar_params.range_m = side_m;  // the square fits in the disc
  radar_params.false_plots_per_scan = 0.1 * targets;
  sim::RadarModel radar(radar_params, 1);
  std::mt19937_64 rng(2);
  std::uniform_real_distribution<double> coordinate(-side_m / 2.0, side_m / 2.0);
  std::uniform_real_distribution<double> speed(5.0, 30.0);
  std::uniform_real_distribution<double> heading(0.0, 2.0 * std::numbers::pi);
  std::vector<sim::RadarTarget> truth(static_cast<std::size_t>(targets));
  std::vector<Vec2> velocity(truth.size());
  for (std::size_t i = 0; i < truth.size(); ++i) {
    truth[i].object_id = "o" + std::to_string(i);
    truth[i].position = Vec2(coordinate(rng), coordinate(rng));
    const double h = heading(rng);
    velocity[i] = speed(rng) * Vec2(std::cos(h), std::sin(h));
  }
  Scans scans;
  for (int k = 0; k < kWarmUpScans + kTimedScans; ++k) {
    const sim::RadarScan scan = radar.Scan(radar.ScanStampNs(kT0, k), truth);
    std::vector<tracking::Plot> plots;
    plots.reserve(scan.plots.size());
    for (const sim::RadarPlot& r : scan.plots) {
      tracking::Plot p;
      p.sensor_id = r.sensor_id;
      p.stamp_ns = r.stamp_ns;
      p.position = r.position;
      p.covariance = r.covariance;
      plots.push_back(std::move(p));
    }
    scans.plots.push_back(std::move(plots));
    scans.now_ns.push_back(scan.delivery_stamp_ns);
    for (std::size_t i = 0; i < truth.size(); ++i) {
      truth[i].position += velocity[i] * radar_params.update_period_s;
    }
  }
  return scans;
}

// Args: number of targets, side of the square (m).
void BM_TrackerUpdate(benchmark::State& state) {
  const auto targets = static_cast<int>(state.range(0));
  const Scans scans = MakeScans(targets, static_cast<double>(state.range(1)));
  tracking::Tracker warm;
  for (int k = 0; k < kWarmUpScans; ++k) {
    const auto s = static_cast<std::size_t>(k);
    warm.Update(scans.plots[s], scans.now_ns[s]);
  }
  long plots = 0;
  long scans_run = 0;
  std::size_t confirmed = 0;
  for (auto _ : state) {
    state.PauseTiming();
    tracking::Tracker tracker = warm;
    state.ResumeTiming();
    for (int k = kWarmUpScans; k < kWarmUpScans + kTimedScans; ++k) {
      const auto s = static_cast<std::size_t>(k);
      benchmark::DoNotOptimize(tracker.Update(scans.plots[s], scans.now_ns[s]));
      plots += static_cast<long>(scans.plots[s].size());
      ++scans_run;
    }
    state.PauseTiming();
    confirmed = 0;
    for (const tracking::Track& t : tracker.Tracks()) {
      if (t.status == tracking::TrackStatus::kConfirmed ||
          t.status == tracking::TrackStatus::kCoasting) {
        ++confirmed;
      }
    }
    state.ResumeTiming();
  }
  state.counters["plots"] =
      benchmark::Counter(static_cast<double>(plots), benchmark::Counter::kIsRate);
  state.counters["scans"] =
      benchmark::Counter(static_cast<double>(scans_run), benchmark::Counter::kIsRate);
  state.counters["tracks"] = static_cast<double>(confirmed);
}
// 100 and 1000 targets 600 m apart on average, and 1000 packed 60 m apart.
BENCHMARK(BM_TrackerUpdate)
    ->Args({100, 6000})
    ->Args({1000, 19000})
    ->Args({1000, 1900})
    ->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
