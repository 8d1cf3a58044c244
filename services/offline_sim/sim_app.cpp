#include "sim_app.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <numbers>
#include <ostream>
#include <random>
#include <sstream>
#include <thread>
#include <vector>

#include "svg_plots.hpp"

#include "wellclear/config/scenario_file.hpp"
#include "wellclear/core/format.hpp"

namespace wellclear::sim_app {
namespace {

nlohmann::ordered_json Nullable(const std::optional<double>& v) {
  return v ? nlohmann::ordered_json(*v) : nlohmann::ordered_json(nullptr);
}

bool WriteFile(const std::string& path, const std::string& content, std::ostream& log) {
  std::ofstream file(path, std::ios::binary | std::ios::trunc);
  file << content;
  file.close();
  if (!file) {
    log << "wellclear-sim: cannot write " << path << "\n";
    return false;
  }
  return true;
}

std::string OptionalNum(const std::optional<double>& v) { return v ? FormatNumber(*v) : "-"; }

}  // namespace

nlohmann::ordered_json SummaryJson(const sim::Summary& s) {
  nlohmann::ordered_json j;
  j["scenario"] = s.scenario;
  j["duration_s"] = s.duration_s;
  j["control_period_s"] = s.control_period_s;
  j["vehicles"] = nlohmann::ordered_json::array();
  for (const sim::VehicleSummary& v : s.vehicles) {
    nlohmann::ordered_json o;
    o["id"] = v.id;
    if (v.altitude_m) o["altitude_m"] = *v.altitude_m;
    o["arrived"] = v.arrived;
    o["arrival_time_s"] = Nullable(v.arrival_time_s);
    o["final_waypoint_distance_m"] = v.final_waypoint_distance_m;
    o["min_obstacle_clearance_m"] = Nullable(v.min_obstacle_clearance_m);
    o["min_obstacle_clearance_true_m"] = Nullable(v.min_obstacle_clearance_true_m);
    o["min_vehicle_separation_m"] = Nullable(v.min_vehicle_separation_m);
    o["path_length_m"] = v.path_length_m;
    j["vehicles"].push_back(std::move(o));
  }
  j["conflicts"] = s.conflicts;
  j["last_conflict_end_s"] = Nullable(s.last_conflict_end_s);
  return j;
}

std::string CsvHeader() {
  return "time_s,id,p_x,p_y,v_x,v_y,xi_x,xi_y,command_x,command_y,mode,waypoint_index,"
         "nearest_clearance_m\n";
}

void AppendCsvRows(const sim::Scenario& scenario, const sim::Snapshot& snapshot, std::string& csv) {
  for (std::size_t i = 0; i < snapshot.vehicles.size(); ++i) {
    const sim::VehicleSample& v = snapshot.vehicles[i];
    std::optional<double> nearest = v.obstacle_clearance_m;
    if (v.vehicle_clearance_m && (!nearest || *v.vehicle_clearance_m < *nearest)) {
      nearest = v.vehicle_clearance_m;
    }
    char row[512];
    std::snprintf(row, sizeof row, "%.4f,%s,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%s,%d,%s\n",
                  snapshot.time_s, scenario.vehicles[i].id.c_str(), v.position.x(), v.position.y(),
                  v.velocity.x(), v.velocity.y(), v.filtered_position.x(), v.filtered_position.y(),
                  v.command.x(), v.command.y(), std::string(VehicleModeName(v.mode)).c_str(),
                  v.waypoint_index, nearest ? FormatNumber(*nearest).c_str() : "");
    csv += row;
  }
}

int ListVehiclesCommand(const std::string& scenario_path, bool missions, std::ostream& out,
                        std::ostream& log) {
  Result<config::LoadedScenario> loaded = config::LoadScenarioFile(scenario_path);
  if (!loaded) {
    log << loaded.error().message << "\n";
    return 1;
  }
  for (const sim::VehicleSpec& v : loaded.value().scenario.vehicles) {
    if (!missions) {
      out << v.id << "\n";
      continue;
    }
    nlohmann::ordered_json mission;
    mission["vehicle_id"] = v.id;
    mission["waypoints"] = nlohmann::ordered_json::array();
    for (const Vec2& w : v.waypoints) mission["waypoints"].push_back({{"x", w.x()}, {"y", w.y()}});
    mission["revision"] = 1;
    out << mission.dump() << "\n";
  }
  return 0;
}

Result<GenerateSpec> ParseGenerateSpec(const std::string& text) {
  GenerateSpec spec;
  bool has_vehicles = false, has_area = false;
  std::istringstream items(text);
  std::string item;
  while (std::getline(items, item, ',')) {
    const std::size_t eq = item.find('=');
    const std::string key = item.substr(0, eq);
    const std::string value = eq == std::string::npos ? "" : item.substr(eq + 1);
    std::size_t used = 0;
    double number = std::nan("");
    try {
      number = std::stod(value, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used != value.size() || !std::isfinite(number)) {
      return Error{"--generate: " + key + " = '" + value + "': not a number"};
    }
    const bool whole = number == std::floor(number);
    if (key == "vehicles" && whole && number >= 1 && number <= 1e6) {
      spec.vehicles = static_cast<int>(number);
      has_vehicles = true;
    } else if (key == "area" && number > 0) {
      spec.area_m = number;
      has_area = true;
    } else if (key == "seed" && whole && number >= 0 && number <= 4294967295.0) {
      spec.seed = static_cast<unsigned>(number);
    } else if (key == "obstacles" && whole && number >= 0 && number <= 1e6) {
      spec.obstacles = static_cast<int>(number);
    } else if (key == "duration" && number > 0) {
      spec.duration_s = number;
    } else if (key == "vehicles" || key == "area" || key == "seed" || key == "obstacles" ||
               key == "duration") {
      return Error{"--generate: " + key + " = " + value + ": out of range"};
    } else {
      return Error{"--generate: unknown key '" + key +
                   "' (vehicles, area, seed, obstacles, duration)"};
    }
  }
  if (!has_vehicles || !has_area) return Error{"--generate: vehicles=N and area=A are required"};
  return spec;
}

sim::Scenario GenerateScenario(const GenerateSpec& spec) {
  sim::Scenario s;
  s.name = "generated_" + std::to_string(spec.vehicles) + "_" + FormatNumber(spec.area_m) + "_" +
           std::to_string(spec.seed);
  s.description = "dense random airspace (--generate)";
  s.duration_s = spec.duration_s;
  std::mt19937_64 rng(spec.seed);
  std::uniform_real_distribution<double> coordinate(-spec.area_m / 2.0, spec.area_m / 2.0);
  std::uniform_real_distribution<double> speed(1.0, 8.0), heading(0.0, 2.0 * std::numbers::pi);
  for (int i = 0; i < spec.vehicles; ++i) {
    sim::VehicleSpec v;
    v.id = "uav" + std::to_string(i + 1);
    v.position = Vec2(coordinate(rng), coordinate(rng));
    v.waypoints = {Vec2(coordinate(rng), coordinate(rng))};
    v.params = {5.0, 5.0, 15.0, 22.5};
    s.vehicles.push_back(std::move(v));
  }
  for (int k = 0; k < spec.obstacles; ++k) {
    sim::ObstacleSpec o;
    o.id = "obstacle" + std::to_string(k + 1);
    o.radius_m = 5.0;
    o.kind = "drone";
    o.position = Vec2(coordinate(rng), coordinate(rng));
    const double h = heading(rng);
    o.velocity = speed(rng) * Vec2(std::cos(h), std::sin(h));
    s.obstacles.push_back(std::move(o));
  }
  return s;
}

namespace {

// The scenario to run (generated or from its file), or the exit code: 2 for
// a bad --generate, 1 for a bad file. Warnings go to `log`.
Result<sim::Scenario> ScenarioToRun(const RunOptions& options, std::ostream& log, int& code) {
  if (options.generate) {
    const Result<GenerateSpec> spec = ParseGenerateSpec(*options.generate);
    if (!spec) {
      code = 2;
      return spec.error();
    }
    return GenerateScenario(spec.value());
  }
  Result<config::LoadedScenario> loaded = config::LoadScenarioFile(options.scenario_path);
  if (!loaded) {
    code = 1;
    return loaded.error();
  }
  for (const std::string& w : loaded.value().warnings) log << "warning: " << w << "\n";
  return std::move(loaded.value().scenario);
}

// A progress line per quarter, once a run has taken more than 2 s.
class QuarterProgress {
 public:
  QuarterProgress(const sim::Scenario& scenario, std::ostream& log)
      : scenario_(scenario), log_(log), started_(std::chrono::steady_clock::now()) {}
  void operator()(double fraction) {
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - started_).count();
    if (fraction >= 0.25 * next_quarter_) {
      if (elapsed > 2.0 && next_quarter_ < 4) {
        log_ << "wellclear-sim: " << static_cast<int>(100 * fraction) << "% of "
             << scenario_.duration_s << " s simulated (" << FormatNumber(elapsed) << " s)\n";
      }
      ++next_quarter_;
    }
  }

 private:
  const sim::Scenario& scenario_;
  std::ostream& log_;
  std::chrono::steady_clock::time_point started_;
  int next_quarter_ = 1;
};

bool WriteOutputs(const RunOptions& options, const sim::Scenario& scenario,
                  const sim::Summary& summary, const std::vector<sim::Snapshot>& samples,
                  const std::string& csv, std::ostream& log) {
  bool written = true;
  if (options.summary_json_path) {
    written &= WriteFile(*options.summary_json_path, SummaryJson(summary).dump(2) + "\n", log);
  }
  if (options.csv_path) written &= WriteFile(*options.csv_path, csv, log);
  if (options.trajectory_svg_path) {
    written &= WriteFile(*options.trajectory_svg_path, TrajectorySvg(scenario, samples), log);
  }
  if (options.distance_svg_path) {
    written &= WriteFile(*options.distance_svg_path, DistanceSvg(scenario, samples), log);
  }
  return written;
}

void PrintSummary(const sim::Scenario& scenario, const sim::Summary& summary, std::ostream& out) {
  out << scenario.name << ": " << FormatNumber(summary.duration_s) << " s, "
      << scenario.vehicles.size() << " vehicle(s), " << scenario.obstacles.size()
      << " obstacle(s), conflicts " << summary.conflicts << ", last conflict end "
      << OptionalNum(summary.last_conflict_end_s) << " s\n";
  for (const sim::VehicleSummary& v : summary.vehicles) {
    out << "  " << v.id
        << (v.arrived ? " arrived at " + OptionalNum(v.arrival_time_s) + " s" : " did not arrive")
        << ", final distance " << FormatNumber(v.final_waypoint_distance_m) << " m, min clearance "
        << OptionalNum(v.min_obstacle_clearance_m) << " m (true "
        << OptionalNum(v.min_obstacle_clearance_true_m) << " m), min separation "
        << OptionalNum(v.min_vehicle_separation_m) << " m, path " << FormatNumber(v.path_length_m)
        << " m\n";
  }
}

}  // namespace

int RunScenarioCommand(const RunOptions& options, std::ostream& out, std::ostream& log) {
  int code = 0;
  const Result<sim::Scenario> loaded = ScenarioToRun(options, log, code);
  if (!loaded) {
    log << loaded.error().message << "\n";
    return code;
  }
  const sim::Scenario& scenario = loaded.value();
  const bool keep_samples =
      options.csv_path || options.trajectory_svg_path || options.distance_svg_path;
  std::vector<sim::Snapshot> samples;
  std::string csv = options.csv_path ? CsvHeader() : "";
  const sim::Summary summary = sim::Run(
      scenario,
      [&](const sim::Snapshot& snapshot) {
        if (keep_samples) samples.push_back(snapshot);
        if (options.csv_path) AppendCsvRows(scenario, snapshot, csv);
      },
      QuarterProgress(scenario, log), sim::NeighbourSearch::kGrid,
      options.threads > 0 ? options.threads
                          : std::max(1, static_cast<int>(std::thread::hardware_concurrency())));
  const bool written = WriteOutputs(options, scenario, summary, samples, csv, log);
  PrintSummary(scenario, summary, out);
  return written ? 0 : 1;
}

}  // namespace wellclear::sim_app
