// wellclear-sim batch as a user runs it: a real process, real files.
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "../integration/subprocess.hpp"

namespace {

using ::testing::HasSubstr;
using wellclear::integration::Completed;
using wellclear::integration::RunToCompletion;
namespace fs = std::filesystem;
constexpr std::chrono::seconds kTimeout{50};

Completed Batch(std::vector<std::string> args) {
  args.insert(args.begin(), {WELLCLEAR_SIM_EXE, "batch"});
  return RunToCompletion(std::move(args), kTimeout);
}

nlohmann::json ReadJson(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return nlohmann::json::parse(s.str());
}

TEST(SimBatchCli, HelpListsTheOptions) {
  const Completed c = Batch({"--help"});
  EXPECT_EQ(c.exit_code, 0) << c.err;
  for (const char* option : {"--encounters",
                             "--seed",
                             "--latency-ms",
                             "--latency-compensation",
                             "--noise-m",
                             "--threads",
                             "--json",
                             "--kind",
                             "--laws",
                             "--sensor",
                             "--radar-period-ms",
                             "--radar-sigma-m",
                             "--radar-pd",
                             "--radar-latency-ms",
                             "--kappa",
                             "--latency-margin-ms",
                             "--closing-tau-s",
                             "--look-ahead-s",
                             "--vo-filter-s",
                             "--vo-filter-speed-ratio",
                             "--overtaking-gain"}) {
    EXPECT_THAT(c.out, HasSubstr(option));
  }
}

TEST(SimBatchCli, BadArgumentsExitTwoAndSayWhy) {
  for (const std::vector<std::string>& args :
       std::vector<std::vector<std::string>>{{"--encounters", "0"},
                                             {"--encounters", "many"},
                                             {"--noise-m", "-1"},
                                             {"--latency-ms", "-5"},
                                             {"--threads", "-1"},
                                             {"--kind", "sideways"},
                                             {"--laws", "paper,fastest"},
                                             {"--sensor", "lidar"},
                                             {"--radar-pd", "1.5"},
                                             {"--overtaking-gain", "2"},
                                             {"--kappa", "-1"},
                                             {"--speed", "3"}}) {
    const Completed c = Batch(args);
    EXPECT_EQ(c.exit_code, 2) << args[0] << " " << args[1] << ": " << c.err;
    EXPECT_THAT(c.err, HasSubstr(args[0]));
  }
}

TEST(SimBatchCli, PrintsTheTableWritesJsonAndDoesNotDependOnThreads) {
  const fs::path dir =
      fs::temp_directory_path() / ("wellclear_batch_cli_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::vector<std::string> common{"--encounters", "12",  "--seed",       "3",
                                        "--noise-m",    "0.5", "--latency-ms", "50"};
  std::vector<std::string> two = common;
  two.insert(two.end(), {"--threads", "2", "--json", (dir / "two.json").string()});
  std::vector<std::string> one = common;
  one.insert(one.end(), {"--threads", "1", "--json", (dir / "one.json").string()});
  const Completed a = Batch(two);
  const Completed b = Batch(one);
  ASSERT_EQ(a.exit_code, 0) << a.err;
  ASSERT_EQ(b.exit_code, 0) << b.err;
  EXPECT_THAT(a.out, HasSubstr("12 crossing encounters, seed 3, latency 50 ms (compensation "
                               "off), noise 0.5 m, 2 threads"));
  EXPECT_THAT(a.out, HasSubstr("| all (12) | paper |"));
  EXPECT_THAT(a.out, HasSubstr("| all (12) | traditional |"));
  EXPECT_THAT(a.out, HasSubstr("| all (12) | extended |"));
  EXPECT_THAT(a.out, HasSubstr("| all (12) | vo |"));
  EXPECT_THAT(a.err, HasSubstr("100.0%  12/12"));  // the progress bar's last state

  nlohmann::json ja = ReadJson(dir / "two.json");
  nlohmann::json jb = ReadJson(dir / "one.json");
  EXPECT_EQ(ja["encounters"], 12);
  EXPECT_EQ(ja["latency_ms"], 50.0);
  ASSERT_EQ(ja["groups"].size(), 4U);
  EXPECT_EQ(ja["groups"][0]["group"], "all");
  EXPECT_EQ(ja["groups"][0]["paper"]["arrival"]["trials"], 12);
  EXPECT_EQ(ja["groups"], jb["groups"]);  // every figure, bit for bit
  EXPECT_EQ(ja["extensions"]["vo_filter_horizon_s"], 10.0);
  EXPECT_TRUE(ja["groups"][0].contains("vo"));
  fs::remove_all(dir);
}

TEST(SimBatchCli, OvertakingOnATrackedPictureWithTwoLaws) {
  const Completed c = Batch({"--encounters", "3", "--kind", "overtaking", "--sensor", "tracked",
                             "--radar-pd", "0.9", "--laws", "paper,extended"});
  ASSERT_EQ(c.exit_code, 0) << c.err;
  EXPECT_THAT(c.out, HasSubstr("3 overtaking encounters, seed 1, tracked radar every 100 ms "
                               "(sigma 2 m, Pd 0.9, latency 100 ms)"));
  EXPECT_THAT(c.out, HasSubstr("| all (3) | extended |"));
  EXPECT_THAT(c.out, testing::Not(HasSubstr("| traditional |")));
  EXPECT_THAT(c.out, testing::Not(HasSubstr("v_o < v_m")));
}

}  // namespace
