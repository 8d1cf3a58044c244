// ServiceMain: flags, exit codes and config handling as every service's
// main() relies on them (0 --help, 2 usage error, 1 bad config or
// exception), with a stand-in loader and app.
#include "wellclear/service/service_main.hpp"

#include <spdlog/spdlog.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace wellclear::service {
namespace {

using ::testing::HasSubstr;

struct FakeOptions {
  std::string path;
  std::uint32_t domain_id = 7;
  int extra = 0;
};

// A service whose loader fails for "bad", warns for "warn", and whose run
// returns its options' extra value or throws when it is negative.
struct FakeService {
  int extra_flag = 0;
  std::vector<FakeOptions> runs;
  ConfigService<FakeOptions> Spec() {
    ConfigService<FakeOptions> s;
    s.program = "wellclear-fake";
    s.description = "wellclear-fake: a stand-in";
    s.config_help = "fake configuration (Protobuf text)";
    s.add_flags = [this](CLI::App& app) { app.add_option("--extra", extra_flag, "an override"); };
    s.load = [](const std::string& path,
                std::vector<std::string>& warnings) -> Result<FakeOptions> {
      if (path == "bad") return Error{"bad:3: gain_l: gain_l = 0"};
      if (path == "warn") warnings.push_back("push below 2 v_m");
      return FakeOptions{path};
    };
    s.override = [this](FakeOptions& o) { o.extra = extra_flag; };
    s.run = [this](FakeOptions o, const std::shared_ptr<spdlog::logger>&) {
      runs.push_back(o);
      if (o.extra < 0) throw std::runtime_error("cannot start DDS");
      return o.extra;
    };
    return s;
  }
};

int Main(FakeService& service, std::vector<const char*> args) {
  args.insert(args.begin(), "wellclear-fake");
  return ServiceMain(static_cast<int>(args.size()), args.data(), service.Spec());
}

TEST(ServiceMain, HelpPrintsEveryCommonFlagAndExitsZero) {
  FakeService service;
  ::testing::internal::CaptureStdout();
  const int code = Main(service, {"--help"});
  const std::string out = ::testing::internal::GetCapturedStdout();
  EXPECT_EQ(code, 0);
  for (const char* flag : {"--config", "--domain", "--log-level", "--extra"})
    EXPECT_THAT(out, HasSubstr(flag));
  EXPECT_TRUE(service.runs.empty());
}

TEST(ServiceMain, AUsageErrorExitsTwoWithTheReason) {
  FakeService service;
  ::testing::internal::CaptureStderr();
  const int code = Main(service, {"--config", "x", "--bogus"});
  const std::string err = ::testing::internal::GetCapturedStderr();
  EXPECT_EQ(code, 2);
  EXPECT_THAT(err, HasSubstr("wellclear-fake: "));
  EXPECT_THAT(err, HasSubstr("--bogus"));
  EXPECT_TRUE(service.runs.empty());
}

TEST(ServiceMain, AMissingConfigFlagAndABadDomainAreUsageErrors) {
  FakeService service;
  ::testing::internal::CaptureStderr();
  EXPECT_EQ(Main(service, {}), 2);
  EXPECT_EQ(Main(service, {"--config", "x", "--domain", "231"}), 2);
  EXPECT_EQ(Main(service, {"--config", "x", "--log-level", "loud"}), 2);
  (void)::testing::internal::GetCapturedStderr();
  EXPECT_TRUE(service.runs.empty());
}

TEST(ServiceMain, ABadConfigExitsOneWithTheLoadersMessage) {
  FakeService service;
  ::testing::internal::CaptureStderr();
  const int code = Main(service, {"--config", "bad"});
  const std::string err = ::testing::internal::GetCapturedStderr();
  EXPECT_EQ(code, 1);
  EXPECT_THAT(err, HasSubstr("bad:3: gain_l: gain_l = 0"));
  EXPECT_TRUE(service.runs.empty());
}

TEST(ServiceMain, WarningsAreLoggedAndTheRunGoesOn) {
  FakeService service;
  ::testing::internal::CaptureStderr();
  const int code = Main(service, {"--config", "warn", "--extra", "3"});
  const std::string err = ::testing::internal::GetCapturedStderr();
  EXPECT_EQ(code, 3);
  EXPECT_THAT(err, HasSubstr("push below 2 v_m"));
  ASSERT_EQ(service.runs.size(), 1U);
  EXPECT_EQ(service.runs[0].path, "warn");
}

TEST(ServiceMain, DomainOverridesTheFileOnlyWhenGiven) {
  FakeService service;
  EXPECT_EQ(Main(service, {"--config", "a"}), 0);
  EXPECT_EQ(Main(service, {"--config", "b", "--domain", "12"}), 0);
  ASSERT_EQ(service.runs.size(), 2U);
  EXPECT_EQ(service.runs[0].domain_id, 7U);
  EXPECT_EQ(service.runs[1].domain_id, 12U);
}

TEST(ServiceMain, AnExceptionFromTheRunIsLoggedAndExitsOne) {
  FakeService service;
  ::testing::internal::CaptureStderr();
  const int code = Main(service, {"--config", "a", "--extra", "-1"});
  const std::string err = ::testing::internal::GetCapturedStderr();
  EXPECT_EQ(code, 1);
  EXPECT_THAT(err, HasSubstr("cannot start DDS"));
}

TEST(ServiceMain, OneLoggerPerNameWhoseLevelFollowsTheLastCall) {
  const auto first = MakeLogger("wellclear-fake-logger", "debug");
  const auto second = MakeLogger("wellclear-fake-logger", "warn");
  EXPECT_EQ(first.get(), second.get());
  EXPECT_EQ(second->level(), spdlog::level::warn);
  EXPECT_EQ(spdlog::default_logger().get(), second.get());
}

TEST(RunGuarded, WithoutALoggerTheExceptionGoesToStderrNamingTheProgram) {
  ::testing::internal::CaptureStderr();
  const int code = RunGuarded("wellclear-fake", nullptr,
                              []() -> int { throw std::runtime_error("no logger yet"); });
  const std::string err = ::testing::internal::GetCapturedStderr();
  EXPECT_EQ(code, 1);
  EXPECT_THAT(err, HasSubstr("wellclear-fake: no logger yet"));
}

}  // namespace
}  // namespace wellclear::service
