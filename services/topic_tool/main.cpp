// wellclear-topic: list, echo and publish the wellclear DDS topics.
#include <iostream>

#include "topic_tool_app.hpp"

#include "wellclear/service/service_main.hpp"

int main(int argc, char** argv) {
  namespace tool = wellclear::topic_tool;
  namespace svc = wellclear::service;
  CLI::App app{
      "List, echo and publish the wellclear DDS topics (Cyclone DDS reads its "
      "configuration from CYCLONEDDS_URI)."};
  tool::Options options;
  tool::DefineCommandLine(app, options);
  if (const auto code = svc::ParseOrExit(app, argc, argv, "wellclear-topic")) return *code;
  // Run maps its own failures to 1 and 2, naming the command.
  return svc::RunGuarded("wellclear-topic", nullptr,
                         [&] { return tool::Run(options, std::cout, std::cerr); });
}
