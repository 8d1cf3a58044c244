// wellclear-traffic: simulated obstacles and radars on the bus.
#include "traffic_app.hpp"

#include "wellclear/service/service_main.hpp"

int main(int argc, char** argv) {
  namespace tr = wellclear::traffic;
  tr::TrafficOverrides overrides;
  wellclear::service::ConfigService<tr::TrafficOptions> s(
      "wellclear-traffic", "a scenario's obstacles in real time, seen by simulated radars",
      "traffic");
  s.add_flags = [&](CLI::App& app) {
    app.add_option("--scenario", overrides.scenario, "scenario file (overrides the file)");
    app.add_option("--seed", overrides.seed, "random seed of the radars (overrides the file)");
  };
  s.load = wellclear::service::LoadWithOverrides(tr::LoadTrafficConfig, overrides);
  return wellclear::service::ServiceMain<tr::TrafficSimApp>(argc, argv, s);
}
