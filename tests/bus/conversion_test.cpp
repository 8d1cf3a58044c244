// Domain message <-> IDL sample <-> JSON round trips of every field. Run under
// valgrind (ctest bus_test_valgrind) this also checks that samples own and
// free their strings and sequences.

#include <cstring>
#include <gtest/gtest.h>
#include <optional>
#include <string>
#include <type_traits>

#include "test_messages.hpp"

#include "wellclear/bus/domain.hpp"
#include "wellclear/bus/fields.hpp"
#include "wellclear/bus/json.hpp"
#include "wellclear/bus/samples.hpp"
#include "wellclear/bus/topics.hpp"

namespace wellclear::bus {
namespace {

using testing::FullMission;
using testing::FullVehicleState;

template <typename T>
class Conversion : public ::testing::Test {};

TYPED_TEST_SUITE(Conversion, testing::AllTopicTypes);

TYPED_TEST(Conversion, EveryFieldSurvivesTheSampleRoundTrip) {
  // Given a message with every field set
  const TypeParam original = testing::Full<TypeParam>();
  // When it goes through an owning IDL sample and back
  const OwnedSample<TypeParam> sample(original);
  const TypeParam back = FromSample<TypeParam>(sample.get());
  // Then nothing changed
  EXPECT_EQ(back, original);
}

TYPED_TEST(Conversion, EveryFieldIsSetInTheFullMessage) {
  // Guards the test itself: each field of Full<T>() differs from a default
  // message, so the round trips above cover every field.
  const TypeParam full = testing::Full<TypeParam>();
  const TypeParam empty{};
  ForEachField<TypeParam>([&](const auto& field) {
    EXPECT_FALSE(full.*field.domain == empty.*field.domain) << field.name << " is not set";
  });
}

TYPED_TEST(Conversion, EveryFieldSurvivesTheJsonRoundTrip) {
  const TypeParam original = testing::Full<TypeParam>();
  const nlohmann::ordered_json j = ToJson(original);
  // Field names are those of the IDL, one member per field.
  ForEachField<TypeParam>(
      [&](const auto& field) { EXPECT_TRUE(j.contains(std::string(field.name))) << field.name; });
  EXPECT_EQ(j.size(), std::tuple_size_v<decltype(Fields<TypeParam>::kAll)>);
  const Result<TypeParam> back = FromJson<TypeParam>(nlohmann::json::parse(j.dump()));
  ASSERT_TRUE(back.ok()) << back.error().message;
  EXPECT_EQ(back.value(), original);
}

TYPED_TEST(Conversion, ADefaultMessageRoundTripsWithEmptyStringsAndSequences) {
  const TypeParam empty{};
  const OwnedSample<TypeParam> sample(empty);
  EXPECT_EQ(FromSample<TypeParam>(sample.get()), empty);
}

TEST(SampleConversion, StringsAndSequencesAreOwnedCopies) {
  Mission m = FullMission();
  const OwnedSample<Mission> sample(m);
  // The sample does not alias the domain message's storage.
  EXPECT_NE(static_cast<const void*>(sample.get().vehicle_id),
            static_cast<const void*>(m.vehicle_id.data()));
  EXPECT_STREQ(sample.get().vehicle_id, "uav-7");
  ASSERT_EQ(sample.get().waypoints._length, 3u);
  EXPECT_TRUE(sample.get().waypoints._release);
  m.waypoints.clear();
  m.vehicle_id = "changed";
  EXPECT_DOUBLE_EQ(sample.get().waypoints._buffer[2].y, 1000.25);
  EXPECT_STREQ(sample.get().vehicle_id, "uav-7");
}

TEST(SampleConversion, NullStringsInAReceivedSampleBecomeEmpty) {
  wellclear_Track sample{};  // all pointers null
  const Track t = FromSample<Track>(sample);
  EXPECT_EQ(t.track_id, "");
  EXPECT_EQ(t.callsign, "");
}

TEST(SampleConversion, EnumeratorsKeepTheirIdlValues) {
  const OwnedSample<VehicleState> s(FullVehicleState());
  EXPECT_EQ(s.get().mode, wellclear_AVOIDING);
}

TEST(DomainConversion, RadarPlotKeepsItsMeasurementAndDropsTheTruthLabel) {
  // Given a simulated, identified radar plot with an altitude
  sim::RadarPlot r;
  r.sensor_id = "radar-1";
  r.stamp_ns = 42;
  r.position = Vec2(10.5, -3.25);
  r.covariance = Mat2::Identity() * 9.0;
  r.external_id = "abc123";
  r.callsign = "BIRD1";
  r.altitude_m = 120.0;
  r.object_id = "obstacle-3";
  // When it becomes a bus Plot
  const Plot p = ToBusPlot(r);
  // Then the measurement carries over and the altitude is flagged
  EXPECT_EQ(p.sensor_id, "radar-1");
  EXPECT_EQ(p.stamp_ns, 42);
  EXPECT_EQ(p.position, r.position);
  EXPECT_EQ(p.covariance, r.covariance);
  EXPECT_EQ(p.external_id, "abc123");
  EXPECT_TRUE(p.has_altitude);
  EXPECT_DOUBLE_EQ(p.altitude_m, 120.0);
  // and an unknown altitude is "none", not 0 m
  r.altitude_m.reset();
  EXPECT_FALSE(ToBusPlot(r).has_altitude);
  EXPECT_DOUBLE_EQ(ToBusPlot(r).altitude_m, 0.0);
  // and a bus plot read back by the tracker is the same measurement
  const tracking::Plot q = FromBusPlot(p);
  EXPECT_EQ(q.position, r.position);
  EXPECT_EQ(q.altitude_m, std::optional<double>(120.0));
}

}  // namespace
}  // namespace wellclear::bus
