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
          {"timely_arrival", RateJson(f.timely_arrival)},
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
  s.kind = options.kind == "overtaking" ? sim::EncounterKind::kOvertaking
                                        : sim::EncounterKind::kCrossing;
  s.laws.clear();
  for (const sim::LawKind law : sim::kLawKinds) {
    if (std::find(options.laws.begin(), options.laws.end(), sim::LawName(law)) !=
        options.laws.end()) {
      s.laws.push_back(law);
    }
  }
  sim::Perception& p = s.encounter.perception;
  p.latency_s = options.latency_ms / 1000.0;
  p.noise_sigma_m = options.noise_m;
  p.compensate_latency = options.compensate_latency;
  p.tracked = options.sensor == "tracked";
  p.radar.period_s = options.radar_period_ms / 1000.0;
  p.radar.sigma_m = options.radar_sigma_m;
  p.radar.detection_probability = options.radar_pd;
  p.radar.latency_s = options.radar_latency_ms / 1000.0;
  sim::Extensions& x = s.encounter.extensions;
  x.uncertainty_kappa = options.kappa;
  x.latency_margin_s = options.latency_margin_ms / 1000.0;
  x.closing_speed_tau_s = options.closing_tau_s;
  x.look_ahead_s = options.look_ahead_s;
  x.vo_filter_horizon_s = options.vo_filter_s;
  x.vo_filter_speed_ratio = options.vo_filter_speed_ratio;
  x.overtaking_gain = options.overtaking_gain;
  return s;
}

nlohmann::ordered_json BatchJson(const sim::BatchSettings& settings,
                                 std::span<const sim::GroupFigures> groups, double wall_time_s) {
  const sim::EncounterSettings& e = settings.encounter;
  nlohmann::ordered_json j;
  j["encounters"] = settings.encounters;
  j["seed"] = settings.seed;
  j["kind"] = settings.kind == sim::EncounterKind::kOvertaking ? "overtaking" : "crossing";
  j["sensor"] = e.perception.tracked ? "tracked" : "raw";
  j["latency_ms"] = e.perception.latency_s * 1000.0;
  j["noise_m"] = e.perception.noise_sigma_m;
  j["latency_compensation"] = e.perception.compensate_latency;
  if (e.perception.tracked) {
    const sim::TrackedSensorSettings& r = e.perception.radar;
    j["radar"] = {{"period_ms", r.period_s * 1000.0},
                  {"sigma_m", r.sigma_m},
                  {"detection_probability", r.detection_probability},
                  {"latency_ms", r.latency_s * 1000.0}};
  }
  const sim::Extensions& x = e.extensions;
  j["extensions"] = {{"uncertainty_kappa", x.uncertainty_kappa},
                     {"latency_margin_ms", x.latency_margin_s * 1000.0},
                     {"closing_speed_tau_s", x.closing_speed_tau_s},
                     {"look_ahead_s", x.look_ahead_s},
                     {"vo_filter_horizon_s", x.vo_filter_horizon_s},
                     {"vo_filter_speed_ratio", x.vo_filter_speed_ratio},
                     {"overtaking_gain", x.overtaking_gain}};
  j["control_period_s"] = e.control_period_s;
  j["threads"] = settings.threads;
  j["wall_time_s"] = wall_time_s;
  j["groups"] = nlohmann::ordered_json::array();
  for (const sim::GroupFigures& g : groups) {
    nlohmann::ordered_json group{{"group", g.group}, {"encounters", g.encounters}};
    for (const auto& [law, figures] : g.laws)
      group[std::string(sim::LawName(law))] = LawJson(figures);
    j["groups"].push_back(std::move(group));
  }
  return j;
}

std::string BatchTable(std::span<const sim::GroupFigures> groups) {
  std::string table =
      "| encounters | law | loss of separation | collision | arrival | arrival ≤ 2 T | path "
      "lengthening |\n"
      "| --- | --- | --- | --- | --- | --- | --- |\n";
  for (const sim::GroupFigures& g : groups) {
    for (const auto& [law, f] : g.laws) {
      table += "| " + g.group + " (" + std::to_string(g.encounters) + ") | " +
               std::string(sim::LawName(law)) + " | " + RateCell(f.loss_of_separation) + " | " +
               RateCell(f.collision) + " | " + RateCell(f.arrival) + " | " +
               RateCell(f.timely_arrival) + " | " + MeanCell(f.path_lengthening) + " |\n";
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
  const std::vector<sim::GroupFigures> groups = sim::Summarise(results, settings.laws);

  const sim::Perception& p = settings.encounter.perception;
  out << "wellclear-sim batch: " << settings.encounters << " " << options.kind
      << " encounters, seed " << settings.seed;
  if (p.tracked) {
    out << ", tracked radar every " << FormatNumber(p.radar.period_s * 1000.0) << " ms (sigma "
        << FormatNumber(p.radar.sigma_m) << " m, Pd " << FormatNumber(p.radar.detection_probability)
        << ", latency " << FormatNumber(p.radar.latency_s * 1000.0) << " ms)";
  } else {
    out << ", latency " << FormatNumber(p.latency_s * 1000.0) << " ms (compensation "
        << (p.compensate_latency ? "on" : "off") << "), noise " << FormatNumber(p.noise_sigma_m)
        << " m";
  }
  const sim::Extensions& x = settings.encounter.extensions;
  out << ", " << settings.threads << " threads, " << FormatNumber(wall_s) << " s\n"
      << "extended: kappa " << FormatNumber(x.uncertainty_kappa) << ", latency margin "
      << FormatNumber(x.latency_margin_s * 1000.0) << " ms, closing tau "
      << FormatNumber(x.closing_speed_tau_s) << " s, look-ahead " << FormatNumber(x.look_ahead_s)
      << " s, VO filter " << FormatNumber(x.vo_filter_horizon_s) << " s (obstacles from "
      << FormatNumber(x.vo_filter_speed_ratio) << " v_m), overtaking gain "
      << FormatNumber(x.overtaking_gain) << "\n"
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
