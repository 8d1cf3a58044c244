// readsb/dump1090 aircraft.json documents.
#include "wellclear/feeds/aircraft_json.hpp"

#include <gtest/gtest.h>

namespace wellclear::feeds {
namespace {

constexpr const char* kDocument = R"({"now" : 1700000000.5, "messages" : 12345, "aircraft" : [
  {"hex":"4ca2d6","flight":"EIN123  ","alt_baro":37000,"alt_geom":37250,"gs":420.5,"track":271.2,
   "baro_rate":-832,"squawk":"7000","lat":51.456780,"lon":-0.987650,"nic":8,"rc":186,
   "seen_pos":0.4,"nac_p":9,"sil":3,"seen":0.1,"rssi":-21.4},
  {"hex":"~2aa0e1","lat":52.0,"lon":-1.0,"seen_pos":1.0},
  {"hex":"3c6444","flight":"DLH9YL  ","alt_baro":"ground","gs":12,"track":90,"lat":50.03,"lon":8.57,"seen_pos":2.5,"seen":0.5},
  {"hex":"abcdef","alt_baro":5000,"seen":3.0},
  {"hex":"a1b2c3","alt_baro":150000,"lat":51,"lon":0,"seen_pos":1}
]})";

TEST(AircraftJson, TakesPositionsTimesAndVelocities) {
  const Result<AircraftJson> r = ParseAircraftJson(kDocument);
  ASSERT_TRUE(r.ok()) << r.error().message;
  const AircraftJson& doc = r.value();
  EXPECT_EQ(doc.now_ns, 1'700'000'000'500'000'000);
  ASSERT_EQ(doc.reports.size(), 2u);
  const AircraftReport& a = doc.reports[0];
  EXPECT_EQ(a.icao, "4CA2D6");
  EXPECT_EQ(a.callsign, "EIN123");
  EXPECT_EQ(a.latitude_deg, 51.45678);
  EXPECT_EQ(a.position_ns, 1'700'000'000'100'000'000);  // now − seen_pos
  EXPECT_EQ(a.altitude_ft, 37000.0);                    // barometric first
  EXPECT_EQ(a.ground_speed_kt, 420.5);
  EXPECT_EQ(a.vertical_rate_fpm, -832.0);
  EXPECT_EQ(a.velocity_ns, 1'700'000'000'400'000'000);  // now − seen
  const AircraftReport& g = doc.reports[1];
  EXPECT_EQ(g.on_ground, true);
  EXPECT_FALSE(g.altitude_ft.has_value());
  EXPECT_EQ(doc.without_position, 1);  // abcdef
  ASSERT_EQ(doc.refused.size(), 2u);   // the non-ICAO address and 150000 ft
  EXPECT_EQ(doc.refused[0].reason, SbsReject::kAddress);
  EXPECT_EQ(doc.refused[1].reason, SbsReject::kAltitude);
}

TEST(AircraftJson, BadDocumentsAreErrors) {
  EXPECT_FALSE(ParseAircraftJson("").ok());
  EXPECT_FALSE(ParseAircraftJson("{\"now\": 1, \"aircraft\": [").ok());
  EXPECT_FALSE(ParseAircraftJson("[1,2,3]").ok());
  EXPECT_EQ(ParseAircraftJson("{\"aircraft\": []}").error().message,
            "aircraft.json: now: missing or not a time in seconds");
  EXPECT_FALSE(ParseAircraftJson("{\"now\": 5, \"aircraft\": {}}").ok());
  EXPECT_TRUE(ParseAircraftJson("{\"now\": 5, \"aircraft\": []}").ok());
  // Found by fuzz_aircraft_json: a huge `now` or age overflowed the ns stamp.
  EXPECT_FALSE(ParseAircraftJson("{\"now\": 1e300, \"aircraft\": []}").ok());
  const auto old_age = ParseAircraftJson(
      R"({"now":10,"aircraft":[{"hex":"4ca2d6","lat":51,"lon":1,"seen_pos":1e300}]})");
  ASSERT_TRUE(old_age.ok());
  EXPECT_EQ(old_age.value().refused.size(), 1u);
}

TEST(AircraftJson, NonNumbersInNumericFieldsRefuseTheEntry) {
  const auto r = ParseAircraftJson(
      R"({"now":10,"aircraft":[{"hex":"4ca2d6","lat":"51","lon":0,"seen_pos":1},{"hex":"4ca2d7","lat":51,"lon":1,"seen_pos":1}]})");
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r.value().refused.size(), 1u);
  EXPECT_EQ(r.value().reports.size(), 1u);
}

}  // namespace
}  // namespace wellclear::feeds
