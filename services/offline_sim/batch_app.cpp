#include "batch_app.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <ostream>
#include <thread>

#include "wellclear/core/format.hpp"

namespace wellclear::sim_app {
namespace {

using Clock = std::chrono::steady_clock;

double SecondsSince(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// "[#########...........]  45.0%  45000/100000  12 s, 15 s left"
std::string ProgressBar(std::uint64_t done, std::uint64_t total, double elapsed_s) {
  constexpr int kWidth = 30;
  const double fraction = total == 0 ? 1.0 : static_cast<double>(done) / static_cast<double>(total);
  const int filled = static_cast<int>(fraction * kWidth);
  std::string bar = "[" + std::string(static_cast<std::size_t>(filled), '#') +
                    std::string(static_cast<std::size_t>(kWidth - filled), '.') + "]";
  char text[128];
  std::snprintf(text, sizeof text, " %5.1f%%  %llu/%llu  %.0f s", 100.0 * fraction,
                static_cast<unsigned long long>(done), static_cast<unsigned long long>(total),
                elapsed_s);
  bar += text;
  if (done > 0 && done < total) {
    const double left = elapsed_s * static_cast<double>(total - done) / static_cast<double>(done);
    std::snprintf(text, sizeof text, ", %.0f s left", left);
    bar += text;
  }
  return bar;
}

nlohmann::ordered_json RateJson(const sim::RateEstimate& r) {
  return {{"events", r.events},
          {"trials", r.trials},
          {"rate", r.rate},
          {"low", r.low},
          {"high", r.high}};
}

nlohmann::ordered_json LawJson(const sim::LawFigures& f) {
  const sim::MeanEstimate& m = f.path_lengthening;
  return {{"loss_of_separation", RateJson(f.loss_of_separation)},
          {"collision", RateJson(f.collision)},
          {"arrival", RateJson(f.arrival)},
          {"path_lengthening",
           {{"samples", m.samples},
            {"mean", m.mean},
            {"std_dev", m.std_dev},
            {"low", m.low},
            {"high", m.high}}}};
}

// "1.234% [1.16, 1.31] (1234)": percent, the interval in percent, the count.
std::string RateCell(const sim::RateEstimate& r) {
  char text[128];
  std::snprintf(text, sizeof text, "%.3f%% [%.3f, %.3f] (%llu)", 100.0 * r.rate, 100.0 * r.low,
                100.0 * r.high, static_cast<unsigned long long>(r.events));
  return text;
}

std::string MeanCell(const sim::MeanEstimate& m) {
  if (m.samples == 0) return "-";
  char text[128];
  std::snprintf(text, sizeof text, "%.2f%% [%.2f, %.2f]", 100.0 * m.mean, 100.0 * m.low,
                100.0 * m.high);
  return text;
}

}  // namespace

sim::BatchSettings BatchSettingsFor(const BatchOptions& options) {
  sim::BatchSettings s;
  s.encounters = options.encounters;
  s.seed = options.seed;
  s.threads = options.threads > 0
                  ? options.threads
                  : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  s.encounter.perception.latency_s = options.latency_ms / 1000.0;
  s.encounter.perception.noise_sigma_m = options.noise_m;
  s.encounter.perception.compensate_latency = options.compensate_latency;
  return s;
}

nlohmann::ordered_json BatchJson(const sim::BatchSettings& settings,
                                 std::span<const sim::GroupFigures> groups, double wall_time_s) {
  const sim::EncounterSettings& e = settings.encounter;
  nlohmann::ordered_json j;
  j["encounters"] = settings.encounters;
  j["seed"] = settings.seed;
  j["latency_ms"] = e.perception.latency_s * 1000.0;
  j["noise_m"] = e.perception.noise_sigma_m;
  j["latency_compensation"] = e.perception.compensate_latency;
  j["control_period_s"] = e.control_period_s;
  j["threads"] = settings.threads;
  j["wall_time_s"] = wall_time_s;
  j["groups"] = nlohmann::ordered_json::array();
  for (const sim::GroupFigures& g : groups) {
    j["groups"].push_back({{"group", g.group},
                           {"encounters", g.encounters},
                           {"paper", LawJson(g.paper)},
                           {"traditional", LawJson(g.traditional)}});
  }
  return j;
}

std::string BatchTable(std::span<const sim::GroupFigures> groups) {
  std::string table =
      "| encounters | law | loss of separation | collision | arrival | path lengthening |\n"
      "| --- | --- | --- | --- | --- | --- |\n";
  for (const sim::GroupFigures& g : groups) {
    for (const auto& [name, f] : {std::pair<const char*, const sim::LawFigures&>{"paper", g.paper},
                                  {"traditional", g.traditional}}) {
      table += "| " + g.group + " (" + std::to_string(g.encounters) + ") | " + name + " | " +
               RateCell(f.loss_of_separation) + " | " + RateCell(f.collision) + " | " +
               RateCell(f.arrival) + " | " + MeanCell(f.path_lengthening) + " |\n";
    }
  }
  return table;
}

int BatchCommand(const BatchOptions& options, std::ostream& out, std::ostream& log) {
  const sim::BatchSettings settings = BatchSettingsFor(options);
  const auto started = Clock::now();
  auto last_drawn = started - std::chrono::seconds(1);
  const std::vector<sim::EncounterResult> results =
      sim::RunBatch(settings, [&](std::uint64_t done) {
        const auto now = Clock::now();
        if (done < settings.encounters && now - last_drawn < std::chrono::milliseconds(200)) return;
        last_drawn = now;
        log << "\r" << ProgressBar(done, settings.encounters, SecondsSince(started)) << std::flush;
      });
  const double wall_s = SecondsSince(started);
  if (settings.encounters > 0) log << "\n";
  const std::vector<sim::GroupFigures> groups = sim::Summarise(results);

  const sim::Perception& p = settings.encounter.perception;
  out << "wellclear-sim batch: " << settings.encounters << " encounters, seed " << settings.seed
      << ", latency " << FormatNumber(p.latency_s * 1000.0) << " ms (compensation "
      << (p.compensate_latency ? "on" : "off") << "), noise " << FormatNumber(p.noise_sigma_m)
      << " m, " << settings.threads << " threads, " << FormatNumber(wall_s) << " s\n"
      << BatchTable(groups);
  if (options.json_path) {
    std::ofstream file(*options.json_path, std::ios::trunc);
    file << BatchJson(settings, groups, wall_s).dump(2) << "\n";
    file.close();
    if (!file) {
      log << "wellclear-sim: cannot write " << *options.json_path << "\n";
      return 1;
    }
  }
  return 0;
}

}  // namespace wellclear::sim_app
