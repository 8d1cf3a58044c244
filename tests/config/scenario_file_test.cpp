// Scenario files: every error names the file, the line and the field.
#include "wellclear/config/scenario_file.hpp"

#include <filesystem>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <string>

namespace wellclear::config {
namespace {

using ::testing::AllOf;
using ::testing::ElementsAre;
using ::testing::HasSubstr;

constexpr const char* kVehicle = R"(
vehicles {
  id: "uav1"
  position { x: -30 y: 0 }
  waypoints { x: 30 y: 0 }
  max_speed_mps: 6
  gain_l: 5
  safety_radius_m: 5
  avoidance_radius_m: 7.5
}
)";

std::string ErrorOf(const std::string& text) {
  const Result<LoadedScenario> r = ParseScenario(text, "s.textproto");
  EXPECT_FALSE(r.ok()) << "expected an error for:\n" << text;
  return r.ok() ? "" : r.error().message;
}

TEST(ScenarioFile, LoadsAValidFileWithDefaults) {
  const Result<LoadedScenario> r =
      ParseScenario(std::string("name: \"x\"\nduration_s: 10\n") + kVehicle, "s");
  ASSERT_TRUE(r.ok()) << r.error().message;
  const sim::Scenario& s = r.value().scenario;
  EXPECT_EQ(s.name, "x");
  EXPECT_DOUBLE_EQ(s.control_period_s, 0.01);
  EXPECT_TRUE(s.combine_parallel_obstacles);
  EXPECT_TRUE(s.vehicles_avoid_each_other);
  ASSERT_EQ(s.vehicles.size(), 1u);
  EXPECT_DOUBLE_EQ(s.vehicles[0].arrival_tolerance_m, 1.0);
  EXPECT_DOUBLE_EQ(s.vehicles[0].law.epsilon, 1e-4);
  EXPECT_DOUBLE_EQ(s.vehicles[0].law.gamma, 1.2);
  EXPECT_EQ(s.vehicles[0].waypoints[0], Vec2(30.0, 0.0));
}

TEST(ScenarioFile, VehicleLawOverridesScenarioLawFieldByField) {
  const Result<LoadedScenario> r =
      ParseScenario(std::string("duration_s: 10\nlaw { k1: 2 epsilon: 1e-5 }\n") + kVehicle +
                        "vehicles { id: \"uav2\" position { x: 0 y: 50 } waypoints { x: 0 y: 60 } "
                        "max_speed_mps: 6 "
                        "gain_l: 5 safety_radius_m: 5 avoidance_radius_m: 7.5 law { k1: 3 } }\n",
                    "s");
  ASSERT_TRUE(r.ok()) << r.error().message;
  const auto& v = r.value().scenario.vehicles;
  EXPECT_DOUBLE_EQ(v[0].law.k1, 2.0);
  EXPECT_DOUBLE_EQ(v[1].law.k1, 3.0);
  EXPECT_DOUBLE_EQ(v[1].law.epsilon, 1e-5);
  EXPECT_DOUBLE_EQ(v[1].law.k2, 1.0);
}

TEST(ScenarioFile, UnknownFieldNamesFileLineAndField) {
  EXPECT_THAT(ErrorOf("duration_s: 10\nvehicles {\n  id: \"a\"\n  max_sped_mps: 3\n}\n"),
              AllOf(HasSubstr("s.textproto:4:"), HasSubstr("max_sped_mps")));
}

TEST(ScenarioFile, SyntaxErrorNamesFileAndLine) {
  EXPECT_THAT(ErrorOf("duration_s: 10\nvehicles {\n  id: \"a\"\n"), HasSubstr("s.textproto:4:"));
  EXPECT_THAT(ErrorOf("duration_s: ten\n"), HasSubstr("s.textproto:1:"));
}

TEST(ScenarioFile, MissingRequiredValuesNameTheBlockThatShouldHoldThem) {
  // No duration at all: no line to point at, the field is named.
  EXPECT_THAT(ErrorOf(kVehicle), HasSubstr("s.textproto: duration_s: duration_s = 0: missing"));
  // A vehicle without l: the line of its block.
  const std::string text =
      "duration_s: 10\nvehicles {\n  id: \"a\"\n  waypoints { x: 1 y: 1 }\n"
      "  max_speed_mps: 6\n  safety_radius_m: 5\n  avoidance_radius_m: 7.5\n}\n";
  EXPECT_THAT(ErrorOf(text),
              HasSubstr("s.textproto:2: vehicles[0].gain_l: vehicle 'a': gain_l = 0"));
  // An obstacle without a radius or without motion.
  EXPECT_THAT(
      ErrorOf(std::string("duration_s: 10\n") + kVehicle +
              "obstacles {\n  id: \"o\"\n  constant_velocity { position { x: 0 y: 90 } }\n}\n"),
      HasSubstr("s.textproto:12: obstacles[0].radius_m: obstacle 'o': radius_m = 0"));
  EXPECT_THAT(ErrorOf(std::string("duration_s: 10\n") + kVehicle +
                      "obstacles {\n  id: \"o\"\n  radius_m: 3\n}\n"),
              HasSubstr("s.textproto:12: obstacles[0]: obstacle 'o': no motion"));
}

// Infinity is not a positive value (issue 17: every check of
// wellclear/core/checks.hpp rejects it); `> 0` alone used to accept it.
TEST(ScenarioFile, InfinityIsNotAPositiveValue) {
  EXPECT_THAT(ErrorOf(std::string("duration_s: inf\n") + kVehicle),
              HasSubstr("s.textproto:1: duration_s: duration_s = inf: missing or not > 0"));
  std::string fast = kVehicle;
  fast.replace(fast.find("max_speed_mps: 6"), 16, "max_speed_mps: inf");
  EXPECT_THAT(ErrorOf(std::string("duration_s: 10\n") + fast),
              HasSubstr("vehicles[0].max_speed_mps: vehicle 'uav1': max_speed_mps = inf: "
                        "missing or not > 0"));
  EXPECT_THAT(ErrorOf(std::string("duration_s: 10\n") + kVehicle +
                      "obstacles {\n  id: \"o\"\n  radius_m: inf\n"
                      "  constant_velocity { position { x: 0 y: 90 } }\n}\n"),
              HasSubstr("obstacles[0].radius_m: obstacle 'o': radius_m = inf: missing or not > 0"));
}

TEST(ScenarioFile, LawConstraintPointsAtTheLineThatSetIt) {
  // In the scenario's law block...
  EXPECT_THAT(ErrorOf(std::string("duration_s: 10\nlaw {\n  gamma: 0.9\n}\n") + kVehicle),
              HasSubstr("s.textproto:3: law.gamma: vehicle 'uav1': gamma = 0.9: must be > 1"));
  // ...or in the vehicle's own.
  std::string own = std::string("duration_s: 10\n") + kVehicle;
  own.insert(own.rfind('}'), "  law { epsilon_s: 5 }\n");
  EXPECT_THAT(
      ErrorOf(own),
      HasSubstr("s.textproto:11: vehicles[0].law.epsilon_s: vehicle 'uav1': epsilon_s = 5"));
  // γ r_s ≥ r_a is on the vehicle's avoidance radius.
  std::string radius = std::string("duration_s: 10\n") + kVehicle;
  radius.replace(radius.find("avoidance_radius_m: 7.5"), 23, "avoidance_radius_m: 5.5");
  EXPECT_THAT(ErrorOf(radius),
              HasSubstr("s.textproto:10: vehicles[0].avoidance_radius_m: vehicle 'uav1': "
                        "avoidance_radius_m = 5.5: must be > gamma * safety_radius_m"));
}

TEST(ScenarioFile, WaypointInsideAStaticObstacleIsAnErrorAtTheWaypoint) {
  EXPECT_THAT(ErrorOf(std::string("duration_s: 10\n") + kVehicle +
                      "obstacles { id: \"rock\" radius_m: 10 constant_velocity { position { x: 35 "
                      "y: 5 } } }\n"),
              HasSubstr("s.textproto:6: vehicles[0].waypoints[0]: vehicle 'uav1': waypoint 0 is"));
}

TEST(ScenarioFile, StartingInConflictIsAWarningWithItsLine) {
  const Result<LoadedScenario> r =
      ParseScenario(std::string("duration_s: 10\n") + kVehicle +
                        "obstacles { id: \"bird\" radius_m: 1 constant_velocity { position { x: "
                        "-27 y: 0 } velocity { x: 0 y: 1 } } }\n",
                    "s.textproto");
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_THAT(r.value().warnings,
              ::testing::Contains(AllOf(HasSubstr("s.textproto:3: vehicles[0]:"),
                                        HasSubstr("starts in conflict with obstacle 'bird'"))));
}

TEST(ScenarioFile, ReportsEveryErrorNotJustTheFirst) {
  const std::string message = ErrorOf(
      "duration_s: -1\nvehicles { id: \"a\" waypoints { x: 1 y: 1 } gain_l: 5 safety_radius_m: 5 "
      "avoidance_radius_m: 7.5 }\nobstacles { id: \"h\" radius_m: 1 chase { target_vehicle_id: "
      "\"zz\" speed_mps: 3 } }\n");
  EXPECT_THAT(message, HasSubstr("duration_s = -1"));
  EXPECT_THAT(message, HasSubstr("max_speed_mps = 0"));
  EXPECT_THAT(message, HasSubstr("s.textproto:3: obstacles[0].chase.target_vehicle_id"));
}

TEST(ScenarioFile, MissingFileIsAnErrorNamingIt) {
  const Result<LoadedScenario> r = LoadScenarioFile("/nonexistent/x.textproto");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().message, "/nonexistent/x.textproto: cannot open file");
}

TEST(ScenarioFile, EveryShippedScenarioLoadsWithoutErrors) {
  int count = 0;
  for (const auto& entry : std::filesystem::directory_iterator(std::string(WELLCLEAR_SOURCE_DIR) +
                                                               "/deploy/scenarios")) {
    if (entry.path().extension() != ".textproto") continue;
    const Result<LoadedScenario> r = LoadScenarioFile(entry.path().string());
    EXPECT_TRUE(r.ok()) << (r.ok() ? "" : r.error().message);
    ++count;
  }
  EXPECT_GE(count, 6);
}

}  // namespace
}  // namespace wellclear::config
