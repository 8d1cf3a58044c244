// wellclear-sim: the offline, deterministic scenario runner (no DDS).
#include <CLI/CLI.hpp>
#include <exception>
#include <iostream>

#include "sim_app.hpp"

int main(int argc, char** argv) {
  CLI::App app{"wellclear-sim: run a scenario offline, deterministically, with the avoidance law"};
  app.require_subcommand(1);
  wellclear::sim_app::RunOptions options;
  CLI::App* run = app.add_subcommand("run", "Run SCENARIO (Protobuf text file) to its end");
  CLI::Option* file =
      run->add_option("SCENARIO", options.scenario_path, "scenario file (.textproto)");
  CLI::Option* generate =
      run->add_option("--generate", options.generate,
                      "instead of a file, a dense random airspace: vehicles=N,area=SIDE_M[,seed=S]"
                      "[,obstacles=M][,duration=S]");
  file->excludes(generate);
  run->callback([&] {
    if (file->count() == 0 && generate->count() == 0) {
      throw CLI::RequiredError("SCENARIO or --generate");
    }
  });
  run->add_option("--summary-json", options.summary_json_path, "write the summary JSON here");
  run->add_option("--csv", options.csv_path, "write one row per vehicle per output sample here");
  run->add_option("--trajectory-svg", options.trajectory_svg_path,
                  "write the positions figure here");
  run->add_option("--distance-svg", options.distance_svg_path, "write the distances figure here");
  std::string list_path;
  CLI::App* vehicles =
      app.add_subcommand("vehicles", "Print the vehicle ids of SCENARIO, one per line");
  vehicles->add_option("SCENARIO", list_path, "scenario file (.textproto)")->required();
  bool missions = false;
  vehicles->add_flag("--missions", missions,
                     "print each vehicle's route as Mission JSON (for wellclear-topic pub)");
  CLI11_PARSE(app, argc, argv);
  try {
    if (vehicles->parsed())
      return wellclear::sim_app::ListVehiclesCommand(list_path, missions, std::cout, std::cerr);
    return wellclear::sim_app::RunScenarioCommand(options, std::cout, std::cerr);
  } catch (const std::exception& e) {
    std::cerr << "wellclear-sim: " << e.what() << "\n";
    return 1;
  }
}
