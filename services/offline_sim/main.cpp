// wellclear-sim: the offline, deterministic scenario runner (no DDS).
#include <iostream>

#include "sim_cli.hpp"

#include "wellclear/service/service_main.hpp"

int main(int argc, char** argv) {
  namespace svc = wellclear::service;
  CLI::App app{"wellclear-sim: run a scenario offline, deterministically, with the avoidance law"};
  wellclear::sim_app::CommandLine line;
  wellclear::sim_app::DefineCommandLine(app, line);
  if (const auto code = svc::ParseOrExit(app, argc, argv, "wellclear-sim")) return *code;
  return svc::RunGuarded("wellclear-sim", nullptr, [&] {
    return wellclear::sim_app::RunCommand(line, std::cout, std::cerr);
  });
}
