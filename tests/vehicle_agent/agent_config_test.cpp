// wellclear-agent configuration: defaults, overrides, and errors with file,
// line and field.
#include "agent_config.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "wellclear/core/vertical.hpp"

namespace wellclear::agent {
namespace {

using ::testing::HasSubstr;

constexpr const char* kGood = R"(id: "uav1"
position { x: 1 y: 2 }
route { x: 100 y: 0 }
max_speed_mps: 6
gain_l: 5
safety_radius_m: 5
avoidance_radius_m: 7.5
)";

std::string ErrorOf(const std::string& text, const AgentOverrides& o = {}) {
  const Result<AgentOptions> r = ParseAgentConfig(text, "a.textproto", o);
  EXPECT_FALSE(r.ok());
  return r.ok() ? "" : r.error().message;
}

TEST(AgentConfig, DefaultsOfTheIssue) {
  const Result<AgentOptions> r = ParseAgentConfig(kGood, "a.textproto", {});
  ASSERT_TRUE(r.ok()) << r.error().message;
  const AgentOptions& o = r.value();
  EXPECT_EQ(o.settings.id, "uav1");
  EXPECT_DOUBLE_EQ(o.control_rate_hz, 20.0);
  EXPECT_DOUBLE_EQ(o.state_rate_hz, 20.0);
  EXPECT_DOUBLE_EQ(o.settings.staleness_timeout_s, 1.0);
  EXPECT_DOUBLE_EQ(o.settings.uncertainty_kappa, 0.0);
  EXPECT_TRUE(o.settings.combine_parallel_obstacles);
  EXPECT_TRUE(o.settings.avoidance_enabled);
  EXPECT_FALSE(o.settings.require_surveillance);
  EXPECT_EQ(o.backend, "SIMULATED");
  EXPECT_DOUBLE_EQ(o.settings.law.epsilon, 1e-4);
  EXPECT_EQ(o.initial.position, Vec2(1.0, 2.0));
  EXPECT_EQ(o.route, std::vector<Vec2>{Vec2(100.0, 0.0)});
}

TEST(AgentConfig, CommandLineOverridesIdStartAndRoute) {
  AgentOverrides o;
  o.id = "uav7";
  o.start = "-5.5,3";
  o.route = "10,0;10,10; 0,10";
  const Result<AgentOptions> r = ParseAgentConfig(kGood, "a.textproto", o);
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_EQ(r.value().settings.id, "uav7");
  EXPECT_EQ(r.value().initial.position, Vec2(-5.5, 3.0));
  EXPECT_EQ(r.value().route, (std::vector<Vec2>{Vec2(10, 0), Vec2(10, 10), Vec2(0, 10)}));
  o.route = "";
  EXPECT_TRUE(ParseAgentConfig(kGood, "a.textproto", o).value().route.empty());
}

TEST(AgentConfig, BadOverridesAreClearErrors) {
  AgentOverrides o;
  o.start = "3";
  EXPECT_EQ(ErrorOf(kGood, o), "--start '3': expected X,Y in metres");
  o = {};
  o.route = "1,2;x,4";
  EXPECT_EQ(ErrorOf(kGood, o), "--route route: 'x,4': expected X,Y in metres");
}

// Infinity is not a positive or non-negative value (issue 17: every check
// of wellclear/core/checks.hpp rejects it); `> 0` alone used to accept it.
// The safety extensions (docs/safety.md): from the law block and the top
// level into the settings, each refused with its path when out of range.
TEST(AgentConfig, SafetyExtensionsAreReadAndChecked) {
  const Result<AgentOptions> r = ParseAgentConfig(
      std::string(kGood) +
          "law { vo_filter_horizon_s: 10 vo_filter_speed_ratio: 1 overtaking_gain: 0.5 "
          "look_ahead_s: 3 closing_speed_tau_s: 2 }\nuncertainty_kappa: 2\nlatency_margin_s: 0.1\n",
      "a.textproto", {});
  ASSERT_TRUE(r) << r.error().message;
  const guidance::AgentSettings& s = r.value().settings;
  EXPECT_EQ(s.law.vo_filter_horizon_s, 10.0);
  EXPECT_EQ(s.law.vo_filter_speed_ratio, 1.0);
  EXPECT_EQ(s.law.overtaking_gain, 0.5);
  EXPECT_EQ(s.law.look_ahead_s, 3.0);
  EXPECT_EQ(s.law.closing_speed_tau_s, 2.0);
  EXPECT_EQ(s.uncertainty_kappa, 2.0);
  EXPECT_EQ(s.latency_margin_s, 0.1);
  EXPECT_TRUE(s.law.extended());
  const Result<AgentOptions> plain = ParseAgentConfig(kGood, "a.textproto", {});
  ASSERT_TRUE(plain);
  EXPECT_FALSE(plain.value().settings.law.extended());
  EXPECT_THAT(ErrorOf(std::string(kGood) + "law { overtaking_gain: 1.5 }\n"),
              HasSubstr("law.overtaking_gain"));
  EXPECT_THAT(ErrorOf(std::string(kGood) + "law { vo_filter_horizon_s: -1 }\n"),
              HasSubstr("law.vo_filter_horizon_s"));
  EXPECT_THAT(ErrorOf(std::string(kGood) + "latency_margin_s: -0.1\n"),
              HasSubstr("latency_margin_s"));
}

TEST(AgentConfig, InfinityIsRejectedLikeAnyBadNumber) {
  std::string fast = kGood;
  fast.replace(fast.find("max_speed_mps: 6"), 16, "max_speed_mps: inf");
  EXPECT_THAT(ErrorOf(fast),
              HasSubstr("a.textproto:4: max_speed_mps: max_speed_mps = inf: missing or not > 0"));
  EXPECT_THAT(ErrorOf(std::string(kGood) + "uncertainty_kappa: inf\n"),
              HasSubstr("uncertainty_kappa: uncertainty_kappa = inf: must be >= 0"));
  EXPECT_THAT(ErrorOf(std::string(kGood) + "track_staleness_s: inf\n"),
              HasSubstr("track_staleness_s = inf: missing or not > 0"));
}

TEST(AgentConfig, ErrorsNameFileLineAndField) {
  EXPECT_THAT(ErrorOf(std::string(kGood) + "speed: 3\n"),
              HasSubstr("a.textproto:8:6: Message type \"wellclear.config.AgentConfig\" has no "
                        "field named \"speed\""));
  std::string no_l = kGood;
  no_l.replace(no_l.find("gain_l: 5"), 9, "gain_l: 0");
  EXPECT_THAT(ErrorOf(no_l), HasSubstr("a.textproto:5: gain_l: gain_l = 0: missing or not > 0"));
  EXPECT_THAT(ErrorOf(std::string(kGood) + "law {\n  gamma: 0.5\n}\n"),
              HasSubstr("a.textproto:9: law.gamma: gamma = 0.5: must be > 1"));
  EXPECT_THAT(ErrorOf(std::string(kGood) + "control_rate_hz: -1\n"),
              HasSubstr("a.textproto:8: control_rate_hz: control_rate_hz = -1"));
  std::string no_id = kGood;
  no_id.erase(0, no_id.find('\n') + 1);
  EXPECT_THAT(ErrorOf(no_id), HasSubstr("id: missing (set it in the file or with --id)"));
}

// Airspace sectors: absent by default; the block's values, its default
// reach, its errors with line and field, and a warning when the reach is
// shorter than what this vehicle's step looks at.
TEST(AgentConfig, SectorsBlock) {
  EXPECT_FALSE(ParseAgentConfig(kGood, "a.textproto", {}).value().sectors);
  const Result<AgentOptions> r =
      ParseAgentConfig(std::string(kGood) + "sectors { side_m: 2000 }\n", "a.textproto", {});
  ASSERT_TRUE(r.ok()) << r.error().message;
  ASSERT_TRUE(r.value().sectors);
  EXPECT_DOUBLE_EQ(r.value().sectors->side_m, 2000);
  EXPECT_DOUBLE_EQ(r.value().sectors->reach_m, 200);
  EXPECT_THAT(ErrorOf(std::string(kGood) + "sectors { reach_m: 50 }\n"),
              HasSubstr("a.textproto:8: sectors.side_m: side_m = 0: missing or not > 0"));
  EXPECT_THAT(ErrorOf(std::string(kGood) + "sectors {\n  side_m: 100\n  reach_m: -1\n}\n"),
              HasSubstr("a.textproto:10: sectors.reach_m: reach_m = -1: missing or not > 0"));
  std::vector<std::string> warnings;
  ASSERT_TRUE(ParseAgentConfig(std::string(kGood) + "sectors { side_m: 100 reach_m: 10 }\n",
                               "a.textproto", {}, &warnings)
                  .ok());
  ASSERT_EQ(warnings.size(), 1U);
  EXPECT_THAT(warnings[0], HasSubstr("reach_m = 10: less than avoidance_radius_m + max_speed_mps x "
                                     "track_wake_look_ahead_s (13.5 m)"));
}

TEST(AgentConfig, TheShippedDefaultConfigLoads) {
  std::vector<std::string> warnings;
  const Result<AgentOptions> r = LoadAgentConfig(
      std::string(WELLCLEAR_SOURCE_DIR) + "/deploy/configs/agent.textproto", {}, &warnings);
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_EQ(r.value().settings.id, "uav1");
}

TEST(AgentConfig, TheShippedAutopilotConfigsLoad) {
  for (const char* name : {"agent_px4", "agent_ardupilot"}) {
    const Result<AgentOptions> r = LoadAgentConfig(
        std::string(WELLCLEAR_SOURCE_DIR) + "/deploy/configs/" + name + ".textproto", {});
    ASSERT_TRUE(r.ok()) << name << ": " << r.error().message;
    ASSERT_TRUE(r.value().mavlink) << name;
    EXPECT_EQ(r.value().backend, "MAVLINK");
  }
}

TEST(AgentConfig, MavlinkDefaultsAreTheIssues) {
  const Result<AgentOptions> r = ParseAgentConfig(
      std::string(kGood) +
          "backend: MAVLINK\norigin { latitude_deg: 48 longitude_deg: 11 height_m: 500 }\n",
      "a.textproto", {});
  ASSERT_TRUE(r.ok()) << r.error().message;
  const MavlinkOptions& m = *r.value().mavlink;
  EXPECT_EQ(m.link.Describe(), "udp listen 127.0.0.1:14540");  // PX4 SITL's offboard port
  EXPECT_EQ(m.autopilot.kind, AutopilotKind::kPx4);
  EXPECT_EQ(m.autopilot.target_system, 1);
  EXPECT_EQ(m.autopilot.target_component, 1);
  EXPECT_DOUBLE_EQ(m.autopilot.setpoint_rate_hz, 20.0);
  EXPECT_DOUBLE_EQ(m.autopilot.link_timeout_s, 1.0);
  EXPECT_FALSE(m.autopilot.arm);  // never by default
  EXPECT_FALSE(m.resume);
  EXPECT_FALSE(m.adsb_from_autopilot);
  EXPECT_DOUBLE_EQ(m.autopilot.origin.latitude_deg, 48.0);
  EXPECT_FALSE(m.autopilot.geoid_undulation_m);  // unset: 0, warned at start
  EXPECT_DOUBLE_EQ(m.qnh_hpa, 1013.25);
  EXPECT_EQ(m.vehicle_id, "uav1");
  // A SIMULATED agent has none.
  EXPECT_FALSE(ParseAgentConfig(kGood, "a.textproto", {}).value().mavlink);
}

TEST(AgentConfig, MavlinkErrorsNameTheField) {
  const std::string base = std::string(kGood) + "backend: MAVLINK\n";
  EXPECT_THAT(ErrorOf(base), HasSubstr("origin: missing (backend MAVLINK places"));
  const std::string origin = "origin { latitude_deg: 48 longitude_deg: 11 }\n";
  EXPECT_THAT(
      ErrorOf(base + origin + "mavlink { tcp_connect { port: 70000 } }\n"),
      HasSubstr("a.textproto:10: mavlink.tcp_connect.port: port = 70000: must be 1 to 65535"));
  EXPECT_THAT(
      ErrorOf(base + origin + "mavlink { serial { device: \"/dev/ttyACM0\" baud: 1234 } }\n"),
      HasSubstr("mavlink.serial.baud: baud = 1234: not a standard rate"));
  EXPECT_THAT(ErrorOf(base + origin + "mavlink { own_system: 0 }\n"),
              HasSubstr("mavlink.own_system: own_system = 0: must be 1 to 255"));
  EXPECT_THAT(ErrorOf(base + origin + "mavlink { setpoint_rate_hz: 1 }\n"),
              HasSubstr("mavlink.setpoint_rate_hz: setpoint_rate_hz = 1"));
  EXPECT_THAT(ErrorOf(std::string(kGood) + "mavlink { arm: true }\n"),
              HasSubstr("mavlink: only with backend: MAVLINK"));
  EXPECT_THAT(ErrorOf(base + origin + "mavlink { geoid_undulation_m: 470 }\n"),
              HasSubstr("mavlink.geoid_undulation_m: geoid_undulation_m = 470: must be within"));
  EXPECT_THAT(ErrorOf(base + origin + "mavlink { qnh_hpa: 29.92 }\n"),
              HasSubstr("mavlink.qnh_hpa: qnh_hpa = 29.92"));
}

TEST(AgentConfig, MavlinkAltitudeDatumsAreRead) {
  const Result<AgentOptions> r = ParseAgentConfig(
      std::string(kGood) +
          "backend: MAVLINK\norigin { latitude_deg: 48 longitude_deg: 11 height_m: 500 }\n"
          "mavlink { geoid_undulation_m: 47.2 qnh_hpa: 1020 }\n",
      "a.textproto", {});
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_EQ(r.value().mavlink->autopilot.geoid_undulation_m, 47.2);
  EXPECT_DOUBLE_EQ(r.value().mavlink->qnh_hpa, 1020.0);
}

TEST(AgentConfig, ScenarioGivesTheVehicleOfItsIdAndTheCommandLineStillWins) {
  const std::string demo = std::string(WELLCLEAR_SOURCE_DIR) + "/deploy/scenarios/demo.textproto";
  AgentOverrides o;
  o.id = "uav5";
  o.scenario = demo;
  Result<AgentOptions> r = ParseAgentConfig(kGood, "a.textproto", o);
  ASSERT_TRUE(r.ok()) << r.error().message;
  const guidance::AgentSettings& s = r.value().settings;
  EXPECT_EQ(s.id, "uav5");
  EXPECT_DOUBLE_EQ(s.vehicle.max_speed_mps, 15.0);
  EXPECT_DOUBLE_EQ(s.vehicle.gain_l, 3.0);
  EXPECT_DOUBLE_EQ(s.vehicle.safety_radius_m, 8.0);
  EXPECT_DOUBLE_EQ(s.vehicle.avoidance_radius_m, 20.0);
  EXPECT_DOUBLE_EQ(s.arrival_tolerance_m, 2.0);
  EXPECT_EQ(r.value().initial.position, Vec2(-430.0, -430.0));
  ASSERT_EQ(r.value().route.size(), 1U);
  EXPECT_EQ(r.value().route[0], Vec2(430.0, 430.0));

  o.start = "1,2";
  r = ParseAgentConfig(kGood, "a.textproto", o);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r.value().initial.position, Vec2(1.0, 2.0));

  o.id = "uav9";
  EXPECT_THAT(ErrorOf(kGood, o),
              HasSubstr("no vehicle 'uav9' (vehicles: uav1, uav2, uav3, uav4, uav5, uav6)"));
  o.scenario = "/nonexistent.textproto";
  EXPECT_THAT(ErrorOf(kGood, o), HasSubstr("--scenario: "));
}

// Issue 22: the layer the vehicle holds and its half heights h_s, h_a.
// Absent half heights are unbounded (every altitude: the paper's plane).
TEST(AgentConfig, AltitudeAndHalfHeightsAreReadAndDefaultToThePlane) {
  const Result<AgentOptions> plane = ParseAgentConfig(kGood, "a.textproto", {});
  ASSERT_TRUE(plane.ok()) << plane.error().message;
  EXPECT_DOUBLE_EQ(plane.value().settings.altitude_m, 0.0);
  EXPECT_EQ(plane.value().settings.safety_half_height_m, kUnboundedHeight);
  EXPECT_EQ(plane.value().settings.avoidance_half_height_m, kUnboundedHeight);
  const Result<AgentOptions> layered = ParseAgentConfig(
      std::string(kGood) +
          "altitude_m: 30\nsafety_half_height_m: 10\navoidance_half_height_m: 20\n",
      "a.textproto", {});
  ASSERT_TRUE(layered.ok()) << layered.error().message;
  EXPECT_DOUBLE_EQ(layered.value().settings.altitude_m, 30.0);
  EXPECT_DOUBLE_EQ(layered.value().settings.safety_half_height_m, 10.0);
  EXPECT_DOUBLE_EQ(layered.value().settings.avoidance_half_height_m, 20.0);
  // h_a = h_s is allowed (no vertical margin), and so is a bounded h_s with
  // an unbounded h_a (the law takes every altitude, conflicts count inside h_s).
  EXPECT_TRUE(ParseAgentConfig(
                  std::string(kGood) + "safety_half_height_m: 10\navoidance_half_height_m: 10\n",
                  "a.textproto", {})
                  .ok());
  const Result<AgentOptions> safety_only =
      ParseAgentConfig(std::string(kGood) + "safety_half_height_m: 10\n", "a.textproto", {});
  ASSERT_TRUE(safety_only.ok()) << safety_only.error().message;
  EXPECT_EQ(safety_only.value().settings.avoidance_half_height_m, kUnboundedHeight);
}

TEST(AgentConfig, AvoidanceHalfHeightBelowTheSafetyOneIsAnErrorWithLineAndField) {
  // h_a < h_s: line 9 holds avoidance_half_height_m.
  EXPECT_THAT(
      ErrorOf(std::string(kGood) + "safety_half_height_m: 10\navoidance_half_height_m: 5\n"),
      HasSubstr("a.textproto:9: avoidance_half_height_m: avoidance_half_height_m = 5: must be ≥ "
                "safety_half_height_m"));
  // A bounded h_a with h_s unset: h_s is unbounded, so h_a < h_s.
  EXPECT_THAT(ErrorOf(std::string(kGood) + "avoidance_half_height_m: 20\n"),
              HasSubstr("a.textproto:8: avoidance_half_height_m: avoidance_half_height_m = 20: "
                        "must be ≥ safety_half_height_m (h_a ≥ h_s; an unset h_s is unbounded)"));
}

TEST(AgentConfig, HalfHeightsMustBePositiveAndTheAltitudeFinite) {
  EXPECT_THAT(ErrorOf(std::string(kGood) + "safety_half_height_m: 0\n"),
              HasSubstr("a.textproto:8: safety_half_height_m: safety_half_height_m = 0"));
  EXPECT_THAT(
      ErrorOf(std::string(kGood) + "safety_half_height_m: 10\navoidance_half_height_m: -20\n"),
      HasSubstr("a.textproto:9: avoidance_half_height_m: avoidance_half_height_m = -20"));
  EXPECT_THAT(ErrorOf(std::string(kGood) + "altitude_m: inf\n"),
              HasSubstr("a.textproto:8: altitude_m: altitude_m = inf"));
}

}  // namespace
}  // namespace wellclear::agent
