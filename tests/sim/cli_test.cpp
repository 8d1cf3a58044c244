// wellclear-sim as a user runs it: a real process, real files.
#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace {

using ::testing::HasSubstr;
namespace fs = std::filesystem;

struct Outcome {
  int exit_code;
  std::string output;  // stdout and stderr together
};

Outcome Shell(const std::string& command) {
  std::string output;
  FILE* pipe = popen((command + " 2>&1").c_str(), "r");
  if (pipe == nullptr) return {-1, ""};
  char buffer[4096];
  while (std::fgets(buffer, sizeof buffer, pipe) != nullptr) output += buffer;
  const int status = pclose(pipe);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, output};
}

std::string Slurp(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

class SimCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("wellclear_sim_cli_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  const std::string sim_ = WELLCLEAR_SIM_EXE;
  const std::string scenarios_ = std::string(WELLCLEAR_SOURCE_DIR) + "/deploy/scenarios/";
  fs::path dir_;
};

TEST_F(SimCli, RunWritesSummaryCsvAndBothFigures) {
  const Outcome o = Shell(
      sim_ + " run " + scenarios_ + "paper_converging.textproto --summary-json " +
      (dir_ / "s.json").string() + " --csv " + (dir_ / "s.csv").string() + " --trajectory-svg " +
      (dir_ / "t.svg").string() + " --distance-svg " + (dir_ / "d.svg").string());
  ASSERT_EQ(o.exit_code, 0) << o.output;
  EXPECT_THAT(o.output, HasSubstr("uav1 arrived"));

  const auto summary = nlohmann::ordered_json::parse(Slurp(dir_ / "s.json"));
  std::vector<std::string> keys;
  for (auto it = summary.begin(); it != summary.end(); ++it) keys.push_back(it.key());
  EXPECT_EQ(keys, (std::vector<std::string>{"scenario", "duration_s", "control_period_s",
                                            "vehicles", "conflicts", "last_conflict_end_s"}));
  std::vector<std::string> vehicle_keys;
  for (auto it = summary["vehicles"][0].begin(); it != summary["vehicles"][0].end(); ++it) {
    vehicle_keys.push_back(it.key());
  }
  EXPECT_EQ(vehicle_keys, (std::vector<std::string>{
                              "id", "arrived", "arrival_time_s", "final_waypoint_distance_m",
                              "min_obstacle_clearance_m", "min_obstacle_clearance_true_m",
                              "min_vehicle_separation_m", "path_length_m"}));
  EXPECT_EQ(summary["scenario"], "paper_converging");
  EXPECT_TRUE(summary["vehicles"][0]["min_vehicle_separation_m"].is_null());

  // One row per vehicle per 0.1 s output sample over 40 s, plus the header.
  std::istringstream csv(Slurp(dir_ / "s.csv"));
  std::string header, line;
  std::getline(csv, header);
  EXPECT_EQ(header,
            "time_s,id,p_x,p_y,v_x,v_y,xi_x,xi_y,command_x,command_y,mode,waypoint_index,"
            "nearest_clearance_m");
  int rows = 0;
  while (std::getline(csv, line)) ++rows;
  EXPECT_EQ(rows, 401);

  for (const char* svg : {"t.svg", "d.svg"}) {
    const std::string text = Slurp(dir_ / svg);
    EXPECT_EQ(text.rfind("<svg", 0), 0u) << svg;
    EXPECT_THAT(text, HasSubstr("</svg>"));
    EXPECT_THAT(text, HasSubstr("<polyline"));
  }
  EXPECT_THAT(Slurp(dir_ / "t.svg"), HasSubstr("<circle"));
  EXPECT_THAT(Slurp(dir_ / "d.svg"), HasSubstr("safety radius r_s = 5 m"));
}

TEST_F(SimCli, VehiclesListsTheIdsOneAgentEach) {
  const Outcome o = Shell(sim_ + " vehicles " + scenarios_ + "demo.textproto");
  ASSERT_EQ(o.exit_code, 0) << o.output;
  EXPECT_EQ(o.output, "uav1\nuav2\nuav3\nuav4\nuav5\nuav6\n");
  EXPECT_EQ(Shell(sim_ + " vehicles /nonexistent.textproto").exit_code, 1);
  const Outcome m =
      Shell(sim_ + " vehicles --missions " + scenarios_ + "paper_converging.textproto");
  ASSERT_EQ(m.exit_code, 0) << m.output;
  EXPECT_EQ(m.output,
            "{\"vehicle_id\":\"uav1\",\"waypoints\":[{\"x\":30.0,\"y\":0.0}],\"revision\":1}\n");
}

TEST_F(SimCli, TheDemoScenarioStaysClearAndEveryVehicleArrives) {
  const Outcome o = Shell(sim_ + " run " + scenarios_ + "demo.textproto --summary-json " +
                          (dir_ / "demo.json").string());
  ASSERT_EQ(o.exit_code, 0) << o.output;
  const nlohmann::json summary = nlohmann::json::parse(Slurp(dir_ / "demo.json"));
  EXPECT_EQ(summary["conflicts"].get<int>(), 0) << summary.dump(1);
  for (const auto& v : summary["vehicles"]) {
    EXPECT_TRUE(v["arrived"].get<bool>()) << v.dump();
    EXPECT_LT(v["arrival_time_s"].get<double>(), 100.0)
        << v.dump();  // deploy/demo.sh --duration 120
  }
}

TEST_F(SimCli, BadScenarioExitsOneWithFileLineAndField) {
  std::ofstream(dir_ / "bad.textproto")
      << "duration_s: 10\nvehicles {\n  id: \"a\"\n  speed: 3\n}\n";
  const Outcome o = Shell(sim_ + " run " + (dir_ / "bad.textproto").string());
  EXPECT_EQ(o.exit_code, 1);
  EXPECT_THAT(o.output, HasSubstr("bad.textproto:4:"));
  EXPECT_THAT(o.output, HasSubstr("speed"));
}

TEST_F(SimCli, MissingFileAndUnwritableOutputFailCleanly) {
  Outcome o = Shell(sim_ + " run " + (dir_ / "none.textproto").string());
  EXPECT_EQ(o.exit_code, 1);
  EXPECT_THAT(o.output, HasSubstr("none.textproto: cannot open file"));
  o = Shell(sim_ + " run " + scenarios_ +
            "paper_head_on.textproto --summary-json /nonexistent/dir/s.json");
  EXPECT_EQ(o.exit_code, 1);
  EXPECT_THAT(o.output, HasSubstr("cannot write /nonexistent/dir/s.json"));
}

TEST_F(SimCli, HelpAndUsageErrors) {
  Outcome o = Shell(sim_ + " --help");
  EXPECT_EQ(o.exit_code, 0);
  EXPECT_THAT(o.output, HasSubstr("run"));
  o = Shell(sim_ + " run --help");
  EXPECT_EQ(o.exit_code, 0);
  EXPECT_THAT(o.output, HasSubstr("--trajectory-svg"));
  o = Shell(sim_);
  EXPECT_NE(o.exit_code, 0);
  o = Shell(sim_ + " run " + scenarios_ + "paper_head_on.textproto --no-such-flag");
  EXPECT_NE(o.exit_code, 0);
}

TEST_F(SimCli, GenerateRunsADenseRandomAirspaceTheSameForASeed) {
  // Given a generated airspace of 30 vehicles and 5 obstacles, run twice
  const std::string command = sim_ +
                              " run --generate vehicles=30,area=500,seed=4,obstacles=5,duration=3"
                              " --summary-json ";
  const Outcome first = Shell(command + (dir_ / "a.json").string());
  const Outcome second = Shell(command + (dir_ / "b.json").string());
  // (and a third time on two threads, with the CSV of every sample)
  const Outcome one = Shell(command + (dir_ / "c.json").string() + " --csv " +
                            (dir_ / "c.csv").string() + " --threads 1");
  const Outcome two = Shell(command + (dir_ / "d.json").string() + " --csv " +
                            (dir_ / "d.csv").string() + " --threads 2");
  ASSERT_EQ(one.exit_code, 0) << one.output;
  ASSERT_EQ(two.exit_code, 0) << two.output;
  ASSERT_EQ(first.exit_code, 0) << first.output;
  ASSERT_EQ(second.exit_code, 0) << second.output;
  // Then it names itself, has 30 vehicles, and the same seed is the same run
  EXPECT_THAT(first.output, HasSubstr("generated_30_500_4: 3 s, 30 vehicle(s), 5 obstacle(s)"));
  const nlohmann::json summary = nlohmann::json::parse(Slurp(dir_ / "a.json"));
  EXPECT_EQ(summary["vehicles"].size(), 30U);
  EXPECT_EQ(Slurp(dir_ / "a.json"), Slurp(dir_ / "b.json"));
  // And two threads give the same summary and samples, byte for byte
  EXPECT_EQ(Slurp(dir_ / "a.json"), Slurp(dir_ / "d.json"));
  EXPECT_EQ(Slurp(dir_ / "c.csv"), Slurp(dir_ / "d.csv"));
  EXPECT_GT(Slurp(dir_ / "c.csv").size(), 1000U);
  // A thread count out of range is a usage error
  EXPECT_EQ(Shell(command + (dir_ / "e.json").string() + " --threads -1").exit_code, 2);
}

TEST_F(SimCli, GenerateRejectsBadSpecsAsUsageErrors) {
  for (const auto& [spec, message] : std::vector<std::pair<std::string, std::string>>{
           {"vehicles=10", "vehicles=N and area=A are required"},
           {"vehicles=10,area=-5", "area = -5: out of range"},
           {"vehicles=2.5,area=100", "vehicles = 2.5: out of range"},
           {"vehicles=10,area=1e3,speed=3", "unknown key 'speed'"},
           {"vehicles=ten,area=100", "vehicles = 'ten': not a number"}}) {
    const Outcome o = Shell(sim_ + " run --generate " + spec);
    EXPECT_EQ(o.exit_code, 2) << spec << ": " << o.output;
    EXPECT_THAT(o.output, HasSubstr(message)) << spec;
  }
  // A file and --generate together, or neither, is a usage error too.
  EXPECT_NE(Shell(sim_ + " run " + scenarios_ +
                  "paper_converging.textproto --generate "
                  "vehicles=1,area=10")
                .exit_code,
            0);
  EXPECT_NE(Shell(sim_ + " run").exit_code, 0);
}

}  // namespace
