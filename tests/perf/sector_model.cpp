// sector_model: what an agent would receive per second in a city's airspace
// with and without sectors (issue 23) — a model by simulation, not a
// measurement of DDS.
//
//   sector_model [--vehicles 10000] [--area-km 10] [--side-m 2000] [--reach-m 200]
//                [--state-rate-hz 20] [--tracks 0] [--track-rate-hz 10]
//                [--speed-mps 10] [--seconds 60] [--seed 1]
//
// Assumptions (each a flag): the vehicles are spread uniformly over a square
// of --area-km and fly straight at --speed-mps on random headings, wrapping
// at the edges (constant density); every vehicle publishes its state at
// --state-rate-hz, the tracker --tracks tracks (uniform likewise) at
// --track-rate-hz. With sectors, an object is written into every cell within
// --reach-m of it (bus::SectoredWriter) and an agent keeps the cells within
// --reach-m of its vehicle open, closing them beyond 2 × --reach-m
// (SectorSubscription, as the agent does); it receives an object once per
// open cell the object is written into (a reader per cell: an object near a
// border arrives twice). Without sectors every agent receives every other
// vehicle and every track. Sampled once a second over --seconds.
//
// Prints one JSON object: per-agent samples/s with sectors (mean, p99, max)
// and without, cells open per agent, and the ratio.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <iostream>
#include <map>
#include <numbers>
#include <random>
#include <vector>

#include "wellclear/core/sectors.hpp"

namespace {

struct Mover {
  wellclear::Vec2 position;
  wellclear::Vec2 velocity;
};

std::vector<Mover> Spread(int n, double side_m, double speed_mps, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> where(0.0, side_m);
  std::uniform_real_distribution<double> heading(0.0, 2 * std::numbers::pi);
  std::vector<Mover> out;
  for (int i = 0; i < n; ++i) {
    const double a = heading(rng);
    out.push_back({{where(rng), where(rng)}, {speed_mps * std::cos(a), speed_mps * std::sin(a)}});
  }
  return out;
}

void Move(std::vector<Mover>& movers, double dt_s, double side_m) {
  for (Mover& m : movers) {
    m.position += m.velocity * dt_s;
    m.position.x() = std::fmod(m.position.x() + side_m, side_m);
    m.position.y() = std::fmod(m.position.y() + side_m, side_m);
  }
}

}  // namespace

int main(int argc, char** argv) {
  int vehicles = 10000, tracks = 0, seconds = 60;
  double area_km = 10, side_m = 2000, reach_m = 200, state_rate_hz = 20, track_rate_hz = 10;
  double speed_mps = 10;
  std::uint64_t seed = 1;
  CLI::App app{
      "sector_model: per-agent receive rates in a city's airspace, with and without "
      "sectors (a model by simulation; see the header of tests/perf/sector_model.cpp)"};
  app.add_option("--vehicles", vehicles)->check(CLI::Range(2, 1000000))->capture_default_str();
  app.add_option("--area-km", area_km)->check(CLI::PositiveNumber)->capture_default_str();
  app.add_option("--side-m", side_m)->check(CLI::PositiveNumber)->capture_default_str();
  app.add_option("--reach-m", reach_m)->check(CLI::NonNegativeNumber)->capture_default_str();
  app.add_option("--state-rate-hz", state_rate_hz)
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--tracks", tracks)->check(CLI::Range(0, 1000000))->capture_default_str();
  app.add_option("--track-rate-hz", track_rate_hz)
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--speed-mps", speed_mps)->check(CLI::NonNegativeNumber)->capture_default_str();
  app.add_option("--seconds", seconds)->check(CLI::Range(1, 3600))->capture_default_str();
  app.add_option("--seed", seed)->capture_default_str();
  CLI11_PARSE(app, argc, argv);

  const double extent_m = area_km * 1000.0;
  const wellclear::SectorGrid grid(side_m);
  std::mt19937_64 rng(seed);
  std::vector<Mover> fleet = Spread(vehicles, extent_m, speed_mps, rng);
  std::vector<Mover> objects = Spread(tracks, extent_m, speed_mps, rng);
  std::vector<wellclear::SectorSubscription> reads(
      static_cast<std::size_t>(vehicles),
      wellclear::SectorSubscription(grid, reach_m, 2 * reach_m));

  std::vector<double> rates;  // per agent and sample instant, samples/s
  double open_sum = 0;
  std::size_t open_max = 0;
  for (int t = 0; t <= seconds; ++t) {
    // Samples per second written into each cell.
    std::map<wellclear::SectorCell, double> written;
    std::vector<std::vector<wellclear::SectorCell>> own_cells(fleet.size());
    for (std::size_t i = 0; i < fleet.size(); ++i) {
      own_cells[i] = grid.CellsWithin(fleet[i].position, reach_m);
      for (const auto& c : own_cells[i]) written[c] += state_rate_hz;
    }
    for (const Mover& o : objects) {
      for (const auto& c : grid.CellsWithin(o.position, reach_m)) written[c] += track_rate_hz;
    }
    for (std::size_t i = 0; i < fleet.size(); ++i) {
      reads[i].Update(fleet[i].position);
      double rate = 0;
      for (const auto& c : reads[i].open()) {
        const auto w = written.find(c);
        if (w != written.end()) rate += w->second;
        // Not its own state.
        if (std::find(own_cells[i].begin(), own_cells[i].end(), c) != own_cells[i].end())
          rate -= state_rate_hz;
      }
      rates.push_back(rate);
      open_sum += static_cast<double>(reads[i].open().size());
      open_max = std::max(open_max, reads[i].open().size());
    }
    Move(fleet, 1.0, extent_m);
    Move(objects, 1.0, extent_m);
  }
  std::sort(rates.begin(), rates.end());
  double sum = 0;
  for (const double r : rates) sum += r;
  const double mean = sum / static_cast<double>(rates.size());
  const double p99 = rates[static_cast<std::size_t>(0.99 * static_cast<double>(rates.size() - 1))];
  const double without = (vehicles - 1) * state_rate_hz + tracks * track_rate_hz;
  const double instants = static_cast<double>(seconds + 1) * vehicles;
  std::cout << "{\"vehicles\": " << vehicles << ", \"tracks\": " << tracks
            << ", \"area_km\": " << area_km << ", \"side_m\": " << side_m
            << ", \"reach_m\": " << reach_m
            << ", \"per_agent_samples_per_s\": {\"sectors_mean\": " << mean
            << ", \"sectors_p99\": " << p99 << ", \"sectors_max\": " << rates.back()
            << ", \"without_sectors\": " << without
            << "}, \"cells_open\": {\"mean\": " << open_sum / instants << ", \"max\": " << open_max
            << "}, \"ratio_without_over_with\": " << without / mean << "}\n";
  return 0;
}
