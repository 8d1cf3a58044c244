#include "sim_app.hpp"

#include <chrono>
#include <cstdio>
#include <fstream>
#include <ostream>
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

int RunScenarioCommand(const RunOptions& options, std::ostream& out, std::ostream& log) {
  Result<config::LoadedScenario> loaded = config::LoadScenarioFile(options.scenario_path);
  if (!loaded) {
    log << loaded.error().message << "\n";
    return 1;
  }
  for (const std::string& w : loaded.value().warnings) log << "warning: " << w << "\n";
  const sim::Scenario& scenario = loaded.value().scenario;

  const bool keep_samples =
      options.csv_path || options.trajectory_svg_path || options.distance_svg_path;
  std::vector<sim::Snapshot> samples;
  std::string csv = options.csv_path ? CsvHeader() : "";
  const auto started = std::chrono::steady_clock::now();
  int next_quarter = 1;
  const sim::Summary summary = sim::Run(
      scenario,
      [&](const sim::Snapshot& snapshot) {
        if (keep_samples) samples.push_back(snapshot);
        if (options.csv_path) AppendCsvRows(scenario, snapshot, csv);
      },
      [&](double fraction) {
        const double elapsed =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
        if (fraction >= 0.25 * next_quarter) {
          if (elapsed > 2.0 && next_quarter < 4) {
            log << "wellclear-sim: " << static_cast<int>(100 * fraction) << "% of "
                << scenario.duration_s << " s simulated (" << FormatNumber(elapsed) << " s)\n";
          }
          ++next_quarter;
        }
      });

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
  return written ? 0 : 1;
}

}  // namespace wellclear::sim_app
