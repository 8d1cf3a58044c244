#include "cli.hpp"

#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <array>
#include <ostream>

#include "topic_selection.hpp"

namespace wellclear::recorder {

void AddTopicsOption(CLI::App& app, std::vector<std::string>& topics, const std::string& what) {
  app.add_option("--topics", topics,
                 what + ", comma-separated short names (default all: " + TopicShortNameList() + ")")
      ->delimiter(',')
      ->check(CLI::IsMember(AllTopicShortNames()));
}

int ExitForParseError(const CLI::App& app, const CLI::ParseError& error, const char* program,
                      std::ostream& out, std::ostream& err) {
  if (error.get_exit_code() == static_cast<int>(CLI::ExitCodes::Success)) {
    return app.exit(error, out, err);  // --help
  }
  err << program << ": " << error.what() << " (see --help)\n";
  return 2;
}

std::shared_ptr<spdlog::logger> MakeLogger(const std::string& name, const std::string& level) {
  auto logger = spdlog::stderr_color_mt(name);
  logger->set_level(spdlog::level::from_str(level));
  logger->flush_on(spdlog::level::info);
  spdlog::set_default_logger(logger);
  return logger;
}

std::string DescribeInvocation(int argc, const char* const* argv) {
  std::array<char, 256> host{};
  if (::gethostname(host.data(), host.size() - 1) != 0) host[0] = '\0';
  std::string text =
      "host " + std::string(host.data()) + ", pid " + std::to_string(::getpid()) + ":";
  for (int i = 0; i < argc; ++i) text += " " + std::string(argv[i]);
  return text;
}

}  // namespace wellclear::recorder
