// wellclear-sim: the offline, deterministic scenario runner (no DDS).
#include <CLI/CLI.hpp>
#include <cstdint>
#include <exception>
#include <iostream>

#include "batch_app.hpp"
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
  wellclear::sim_app::BatchOptions batch_options;
  CLI::App* batch = app.add_subcommand(
      "batch", "Monte Carlo: N random encounters, the paper's law against the traditional barrier");
  batch->add_option("--encounters", batch_options.encounters, "number of encounters N")
      ->check(CLI::Range(std::uint64_t{1}, std::uint64_t{10'000'000}))
      ->capture_default_str();
  batch->add_option("--seed", batch_options.seed, "encounter i depends only on (seed, i)")
      ->capture_default_str();
  batch->add_option("--latency-ms", batch_options.latency_ms, "obstacles are seen this old (ms)")
      ->check(CLI::Range(0.0, 10'000.0))
      ->capture_default_str();
  batch->add_flag("--latency-compensation", batch_options.compensate_latency,
                  "propagate what is seen to the control instant with its velocity");
  batch
      ->add_option("--noise-m", batch_options.noise_m,
                   "sigma of the Gaussian noise on seen obstacle positions, each step (m)")
      ->check(CLI::Range(0.0, 1'000.0))
      ->capture_default_str();
  batch->add_option("--threads", batch_options.threads, "worker threads, 0 = every core")
      ->check(CLI::Range(0, 1024))
      ->capture_default_str();
  batch->add_option("--json", batch_options.json_path, "write the figures as JSON here");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help prints and exits 0; a usage error prints why and exits 2.
    return app.exit(e) == 0 ? 0 : 2;
  }
  try {
    if (batch->parsed())
      return wellclear::sim_app::BatchCommand(batch_options, std::cout, std::cerr);
    if (vehicles->parsed())
      return wellclear::sim_app::ListVehiclesCommand(list_path, missions, std::cout, std::cerr);
    return wellclear::sim_app::RunScenarioCommand(options, std::cout, std::cerr);
  } catch (const std::exception& e) {
    std::cerr << "wellclear-sim: " << e.what() << "\n";
    return 1;
  }
}
