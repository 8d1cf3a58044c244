// wellclear-traffic: simulated obstacles and radars on the bus.
#include "traffic_sim_app.hpp"

#include "wellclear/service/service_main.hpp"

int main(int argc, char** argv) {
  namespace tr = wellclear::traffic;
  tr::TrafficOverrides overrides;
  wellclear::service::ConfigService<tr::TrafficOptions> s;
  s.program = "wellclear-traffic";
  s.description =
      "wellclear-traffic: a scenario's obstacles in real time, seen by simulated radars";
  s.config_help = "traffic configuration (Protobuf text)";
  s.add_flags = [&](CLI::App& app) {
    app.add_option("--scenario", overrides.scenario, "scenario file (overrides the file)");
    app.add_option("--seed", overrides.seed, "random seed of the radars (overrides the file)");
  };
  s.load = [&](const std::string& path, std::vector<std::string>& warnings) {
    return tr::LoadTrafficConfig(path, overrides, &warnings);
  };
  s.run = wellclear::service::RunApp<tr::TrafficSimApp, tr::TrafficOptions>;
  return wellclear::service::ServiceMain(argc, argv, s);
}
