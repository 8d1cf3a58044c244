// JSON form of the messages: the layout of each kind of field, and errors
// that name the field for every kind of bad input.

#include "wellclear/bus/json.hpp"

#include <cmath>
#include <gtest/gtest.h>
#include <string>

#include "test_messages.hpp"

namespace wellclear::bus {
namespace {

using nlohmann::json;
using nlohmann::ordered_json;

template <typename T>
std::string ErrorOf(const std::string& text) {
  const Result<T> r = FromJson<T>(json::parse(text));
  EXPECT_FALSE(r.ok()) << text;
  return r.ok() ? std::string() : r.error().message;
}

TEST(Json, UsesTheIdlLayoutForEachKindOfField) {
  // Fields come in IDL order.
  EXPECT_EQ(
      ToJson(testing::FullTruthState()).dump(),
      R"({"object_id":"bird-3","stamp_ns":1700000000000000006,"position":{"x":10.0,"y":20.0},)"
      R"("velocity":{"x":-5.0,"y":2.5},"radius_m":2.0})");
  const ordered_json plot = ToJson(testing::FullPlot());
  EXPECT_EQ(plot["position"], ordered_json::parse(R"({"x": -300.0, "y": 812.5})"));
  EXPECT_EQ(plot["covariance"], ordered_json::parse("[[4.0, 0.5], [0.25, 9.0]]"));
  EXPECT_EQ(plot["has_altitude"], true);
  const ordered_json state = ToJson(testing::FullVehicleState());
  EXPECT_EQ(state["mode"], "AVOIDING");
  EXPECT_EQ(state["stamp_ns"], 1'700'000'000'123'456'789);
  EXPECT_EQ(state["waypoint_index"], 3);
  const ordered_json status = ToJson(testing::FullServiceStatus());
  EXPECT_EQ(status["counters"][0],
            ordered_json::parse(R"({"name": "track.received", "value": 42})"));
  const ordered_json mission = ToJson(testing::FullMission());
  EXPECT_EQ(mission["waypoints"][1], ordered_json::parse(R"({"x": 100.0, "y": 50.0})"));
}

TEST(Json, AbsentFieldsKeepTheirDefaults) {
  const Result<Mission> m =
      FromJson<Mission>(json::parse(R"({"vehicle_id": "uav-1", "waypoints": [{"x": 5}]})"));
  ASSERT_TRUE(m.ok()) << m.error().message;
  EXPECT_EQ(m.value().vehicle_id, "uav-1");
  ASSERT_EQ(m.value().waypoints.size(), 1u);
  EXPECT_EQ(m.value().waypoints[0], Vec2(5.0, 0.0));
  EXPECT_EQ(m.value().stamp_ns, 0);
  EXPECT_EQ(m.value().speed_limit_mps, 0.0);
}

TEST(Json, NamesAnUnknownFieldAndListsTheKnownOnes) {
  EXPECT_EQ(ErrorOf<Mission>(R"({"vehicle_id": "a", "waypoint": []})"),
            "mission: unknown field 'waypoint' (fields: vehicle_id, stamp_ns, waypoints, "
            "speed_limit_mps, revision)");
  EXPECT_EQ(ErrorOf<VehicleState>(R"({"position": {"x": 1, "z": 2}})"),
            "vehicle_state.position: unknown field 'z' (fields: x, y)");
  EXPECT_EQ(ErrorOf<ServiceStatus>(R"({"counters": [{"name": "a", "count": 1}]})"),
            "status.counters[0]: unknown field 'count' (fields: name, value)");
}

TEST(Json, NamesAFieldOfTheWrongType) {
  EXPECT_EQ(ErrorOf<Mission>(R"({"speed_limit_mps": "fast"})"),
            "mission.speed_limit_mps: expected a number, got \"fast\"");
  EXPECT_EQ(ErrorOf<Mission>(R"({"waypoints": [{"x": 1}, {"x": "a"}]})"),
            "mission.waypoints[1].x: expected a number, got \"a\"");
  EXPECT_EQ(ErrorOf<Mission>(R"({"waypoints": {"x": 1}})"),
            "mission.waypoints: expected an array, got {\"x\":1}");
  EXPECT_EQ(ErrorOf<Mission>(R"({"vehicle_id": 7})"),
            "mission.vehicle_id: expected a string, got 7");
  EXPECT_EQ(ErrorOf<Plot>(R"({"has_altitude": 1})"),
            "plot.has_altitude: expected true or false, got 1");
  EXPECT_EQ(ErrorOf<Plot>(R"({"covariance": [1, 2, 3, 4]})"),
            "plot.covariance: expected a 2x2 array [[xx, xy], [yx, yy]], got [1,2,3,4]");
  EXPECT_EQ(ErrorOf<Track>(R"({"position": [1, 2]})"),
            "track.position: expected an object {\"x\": .., \"y\": ..}, got [1,2]");
  EXPECT_EQ(ErrorOf<VehicleState>(R"({"mode": "FLYING"})"),
            "vehicle_state.mode: expected one of \"IDLE\" \"EN_ROUTE\" \"AVOIDING\" \"ARRIVED\" "
            "\"FAILSAFE\" \"LINK_LOST\" \"PILOT\", got \"FLYING\"");
}

TEST(Json, IntegersMustBeIntegralAndInRange) {
  EXPECT_EQ(ErrorOf<Mission>(R"({"stamp_ns": 1.5})"),
            "mission.stamp_ns: expected an integer in [-9223372036854775808, "
            "9223372036854775807], got 1.5");
  EXPECT_EQ(ErrorOf<Mission>(R"({"revision": -1})"),
            "mission.revision: expected an integer in [0, 4294967295], got -1");
  EXPECT_EQ(ErrorOf<Mission>(R"({"revision": 4294967296})"),
            "mission.revision: expected an integer in [0, 4294967295], got 4294967296");
  const Result<Mission> m = FromJson<Mission>(json::parse(R"({"stamp_ns": 1e9, "revision": 7})"));
  ASSERT_TRUE(m.ok()) << m.error().message;
  EXPECT_EQ(m.value().stamp_ns, 1'000'000'000);
  EXPECT_EQ(m.value().revision, 7u);
}

TEST(Json, TheTopLevelMustBeAnObject) {
  EXPECT_EQ(ErrorOf<Mission>("[1, 2]"), "mission: expected a JSON object, got [1,2]");
}

TEST(Json, NumbersAcceptNanAndInfinityAsStrings) {
  const Result<VehicleState> v = FromJson<VehicleState>(
      json::parse(R"({"position": {"x": "nan", "y": "-inf"}, "gain_l": "inf"})"));
  ASSERT_TRUE(v.ok()) << v.error().message;
  EXPECT_TRUE(std::isnan(v.value().position.x()));
  EXPECT_TRUE(std::isinf(v.value().position.y()) && v.value().position.y() < 0);
  EXPECT_TRUE(std::isinf(v.value().gain_l));
  EXPECT_EQ(ErrorOf<VehicleState>(R"({"gain_l": "NaN"})"),
            "vehicle_state.gain_l: expected a number, got \"NaN\"");
}

}  // namespace
}  // namespace wellclear::bus
