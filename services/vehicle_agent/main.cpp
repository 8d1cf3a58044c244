// wellclear-agent: one vehicle flying its route with the avoidance law.
#include "vehicle_agent_app.hpp"

#include "wellclear/service/service_main.hpp"

int main(int argc, char** argv) {
  namespace ag = wellclear::agent;
  ag::AgentOverrides over;
  wellclear::service::ConfigService<ag::AgentOptions> s(
      "wellclear-agent", "one vehicle that flies its route and avoids what it is told about",
      "agent");
  s.add_flags = [&](CLI::App& app) {
    app.add_option("--id", over.id, "vehicle id (overrides the file)");
    app.add_option("--scenario", over.scenario,
                   "take start, route and vehicle parameters of --id from this scenario file");
    app.add_option("--start", over.start, "initial position X,Y in metres (overrides the file)");
    app.add_option("--route", over.route, "waypoints X,Y;X,Y;... in metres (overrides the file)");
  };
  s.load = wellclear::service::LoadWithOverrides(ag::LoadAgentConfig, over);
  return wellclear::service::ServiceMain<ag::VehicleAgentApp>(argc, argv, s);
}
