// wellclear-topic: list, echo and publish the wellclear DDS topics.

#include <CLI/CLI.hpp>
#include <exception>
#include <iostream>

#include "topic_tool_app.hpp"

int main(int argc, char** argv) {
  namespace tool = wellclear::topic_tool;
  try {
    CLI::App app{
        "List, echo and publish the wellclear DDS topics (Cyclone DDS reads its "
        "configuration from CYCLONEDDS_URI)."};
    tool::Options options;
    tool::DefineCommandLine(app, options);
    try {
      app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
      return tool::ExitForParseError(app, e, std::cout, std::cerr);
    }
    return tool::Run(options, std::cout, std::cerr);
  } catch (const std::exception& e) {
    std::cerr << "wellclear-topic: " << e.what() << '\n';
    return 1;
  }
}
