#include "sim_cli.hpp"

#include <cstdint>

namespace wellclear::sim_app {
namespace {

void DefineRun(CLI::App& app, RunOptions& options) {
  CLI::App* run = app.add_subcommand("run", "Run SCENARIO (Protobuf text file) to its end");
  CLI::Option* file =
      run->add_option("SCENARIO", options.scenario_path, "scenario file (.textproto)");
  CLI::Option* generate =
      run->add_option("--generate", options.generate,
                      "instead of a file, a dense random airspace: vehicles=N,area=SIDE_M[,seed=S]"
                      "[,obstacles=M][,duration=S]");
  file->excludes(generate);
  run->callback([file, generate] {
    if (file->count() == 0 && generate->count() == 0) {
      throw CLI::RequiredError("SCENARIO or --generate");
    }
  });
  run->add_option("--summary-json", options.summary_json_path, "write the summary JSON here");
  run->add_option("--csv", options.csv_path, "write one row per vehicle per output sample here");
  run->add_option("--trajectory-svg", options.trajectory_svg_path,
                  "write the positions figure here");
  run->add_option("--distance-svg", options.distance_svg_path, "write the distances figure here");
  run->add_option("--threads", options.threads,
                  "step the vehicles on this many threads, 0 = every core (results are the same, "
                  "bit for bit, on any number)")
      ->check(CLI::Range(0, 256))
      ->capture_default_str();
}

CLI::App* DefineBatch(CLI::App& app, BatchOptions& options) {
  CLI::App* batch = app.add_subcommand(
      "batch",
      "Monte Carlo: N random encounters, the paper's law against its extensions, the traditional "
      "barrier and a velocity obstacle");
  batch->add_option("--encounters", options.encounters, "number of encounters N")
      ->check(CLI::Range(std::uint64_t{1}, std::uint64_t{10'000'000}))
      ->capture_default_str();
  batch->add_option("--seed", options.seed, "encounter i depends only on (seed, i)")
      ->capture_default_str();
  batch->add_option("--latency-ms", options.latency_ms, "obstacles are seen this old (ms)")
      ->check(CLI::Range(0.0, 10'000.0))
      ->capture_default_str();
  batch->add_flag("--latency-compensation", options.compensate_latency,
                  "propagate what is seen to the control instant with its velocity");
  batch
      ->add_option("--noise-m", options.noise_m,
                   "sigma of the Gaussian noise on seen obstacle positions, each step (m)")
      ->check(CLI::Range(0.0, 1'000.0))
      ->capture_default_str();
  batch->add_option("--kind", options.kind, "encounters: crossing (1-4 obstacles) or overtaking")
      ->check(CLI::IsMember({"crossing", "overtaking"}))
      ->capture_default_str();
  batch->add_option("--laws", options.laws, "laws to fly: paper, extended, traditional, vo")
      ->check(CLI::IsMember({"paper", "extended", "traditional", "vo"}))
      ->delimiter(',')
      ->capture_default_str();
  batch
      ->add_option("--sensor", options.sensor,
                   "raw: truth + latency + noise each step; tracked: the tracker on radar plots")
      ->check(CLI::IsMember({"raw", "tracked"}))
      ->capture_default_str();
  // A floating-point option in [lo, hi], its default shown in --help.
  const auto ranged = [batch](const char* name, double& value, const char* help, double lo,
                              double hi) {
    batch->add_option(name, value, help)->check(CLI::Range(lo, hi))->capture_default_str();
  };
  ranged("--radar-period-ms", options.radar_period_ms, "tracked: radar scan period", 1.0, 10'000.0);
  ranged("--radar-sigma-m", options.radar_sigma_m, "tracked: plot sigma per axis (m)", 0.0,
         1'000.0);
  ranged("--radar-pd", options.radar_pd, "tracked: detection probability per scan", 0.0, 1.0);
  ranged("--radar-latency-ms", options.radar_latency_ms, "tracked: scan to delivery", 0.0,
         10'000.0);
  ranged("--kappa", options.kappa, "extended: r_k += kappa sigma of the position", 0.0, 100.0);
  ranged("--latency-margin-ms", options.latency_margin_ms,
         "extended: r_k += |v_k| x this (an uncompensated latency's worst case)", 0.0, 10'000.0);
  ranged("--closing-tau-s", options.closing_tau_s,
         "extended: the avoidance area grows by tau x closing speed", 0.0, 1'000.0);
  ranged("--look-ahead-s", options.look_ahead_s,
         "extended: repel from each obstacle's predicted closest approach within this", 0.0,
         1'000.0);
  ranged("--vo-filter-s", options.vo_filter_s,
         "extended: keep the command out of the obstacles' VOs over this horizon", 0.0, 1'000.0);
  ranged("--vo-filter-speed-ratio", options.vo_filter_speed_ratio,
         "extended: the VO filter takes obstacles from this x v_m (0: all)", 0.0, 100.0);
  ranged("--overtaking-gain", options.overtaking_gain,
         "extended: tangential term round a slower obstacle ahead, x v_m", 0.0, 1.0);
  batch->add_option("--threads", options.threads, "worker threads, 0 = every core")
      ->check(CLI::Range(0, 1024))
      ->capture_default_str();
  batch->add_option("--json", options.json_path, "write the figures as JSON here");
  return batch;
}

CLI::App* DefineFitGain(CLI::App& app, GainFitOptions& options) {
  CLI::App* fit = app.add_subcommand(
      "fit-gain",
      "Fit the model's gain l (v' = -l (v - v_c)) to a vehicle's log of commanded and measured "
      "velocity, for an agent's gain_l");
  fit->add_option("LOG", options.log_path,
                  "CSV with columns t,cmd_vx,cmd_vy,vx,vy (s, m/s), or JSON lines with those keys")
      ->required();
  fit->add_option("--mode", options.mode,
                  "use only the rows whose 'mode' is this (e.g. OFFBOARD: the vehicle following)");
  fit->add_option("--max-delay-ms", options.max_delay_ms, "longest command delay tried (ms)")
      ->check(CLI::Range(0.0, 2000.0))
      ->capture_default_str();
  fit->add_option("--json", options.json_path, "write the fit as JSON here");
  return fit;
}

}  // namespace

void DefineCommandLine(CLI::App& app, CommandLine& line) {
  app.require_subcommand(1);
  DefineRun(app, line.run);
  line.vehicles_command =
      app.add_subcommand("vehicles", "Print the vehicle ids of SCENARIO, one per line");
  line.vehicles_command->add_option("SCENARIO", line.list_path, "scenario file (.textproto)")
      ->required();
  line.vehicles_command->add_flag(
      "--missions", line.missions,
      "print each vehicle's route as Mission JSON (for wellclear-topic pub)");
  line.batch_command = DefineBatch(app, line.batch);
  line.fit_command = DefineFitGain(app, line.fit);
}

int RunCommand(const CommandLine& line, std::ostream& out, std::ostream& err) {
  if (line.batch_command->parsed()) return BatchCommand(line.batch, out, err);
  if (line.fit_command->parsed()) return GainFitCommand(line.fit, out, err);
  if (line.vehicles_command->parsed())
    return ListVehiclesCommand(line.list_path, line.missions, out, err);
  return RunScenarioCommand(line.run, out, err);
}

}  // namespace wellclear::sim_app
