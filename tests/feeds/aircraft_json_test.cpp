// readsb/dump1090 aircraft.json documents.
#include "wellclear/feeds/aircraft_json.hpp"

#include <gtest/gtest.h>
#include <map>
#include <string>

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
  ASSERT_EQ(doc.reports.size(), 3u);  // a1b2c3 too, with its 150000 ft unusable
  EXPECT_FALSE(doc.reports[2].altitude_ft);
  EXPECT_EQ(doc.unusable, (std::map<std::string, int>{{"alt_baro", 1}}));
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
  ASSERT_EQ(doc.refused.size(), 1u);   // the non-ICAO address
  EXPECT_EQ(doc.refused[0].reason, SbsReject::kAddress);
  EXPECT_EQ(doc.schema, JsonSchema::kReadsb);
}

// readsb says where an aircraft's data came from: `type` (the best source:
// "mlat", "adsb_icao", "tisb_icao", ...) and `mlat[]`, the fields computed by
// multilateration (dump1090-fa and dump1090-mutability write `mlat[]` too).
// A multilaterated position carries no NIC/NACp: they are the aircraft's.
TEST(AircraftJson, MultilateratedPositionsAreMarkedAndCarryNoCategories) {
  const Result<AircraftJson> r = ParseAircraftJson(R"({"now":1700000000,"aircraft":[
    {"hex":"4ca2d6","type":"adsb_icao","lat":51.1,"lon":-0.9,"seen_pos":0.1,"nic":8,"nac_p":9,
     "mlat":[],"tisb":[]},
    {"hex":"4ca2d7","type":"mlat","lat":51.2,"lon":-0.9,"seen_pos":0.1,"nic":0,"nac_p":0},
    {"hex":"4ca2d8","lat":51.3,"lon":-0.9,"seen_pos":0.1,"mlat":["lat","lon","track","gs"]},
    {"hex":"4ca2d9","type":7,"lat":51.4,"lon":-0.9,"seen_pos":0.1,"mlat":"lat","nac_p":12}]})");
  ASSERT_TRUE(r.ok()) << r.error().message;
  const std::vector<AircraftReport>& a = r.value().reports;
  ASSERT_EQ(a.size(), 4u);
  EXPECT_FALSE(a[0].mlat);
  EXPECT_EQ(a[0].nic, 8);
  EXPECT_EQ(a[0].nac_p, 9);
  EXPECT_TRUE(a[1].mlat);
  EXPECT_FALSE(a[1].nac_p.has_value());
  EXPECT_TRUE(a[2].mlat);
  EXPECT_FALSE(a[3].mlat);
  EXPECT_FALSE(a[3].nac_p.has_value());
  EXPECT_EQ(r.value().unusable,
            (std::map<std::string, int>{{"type", 1}, {"mlat", 1}, {"nac_p", 1}}));
  // dump1090-mutability's `nucp` is a NUCp, not a NACp: not taken.
  const Result<AircraftJson> old = ParseAircraftJson(
      R"({"now":1700000000,"aircraft":[{"hex":"3c6dd4","altitude":3000,"nucp":7,"lat":48.3,"lon":11.7,"seen_pos":1}]})");
  ASSERT_TRUE(old.ok());
  ASSERT_EQ(old.value().reports.size(), 1u);
  EXPECT_FALSE(old.value().reports[0].nac_p.has_value());
}

TEST(AircraftJson, AnUnusableFieldIsCountedByNameAndTheAircraftKept) {
  // 150000 ft is no altitude: the aircraft stays, its altitude unknown (the
  // altitude layer keeps it, the safe side).
  const auto r = ParseAircraftJson(R"({"now":10,"aircraft":[
    {"hex":"a1b2c3","alt_baro":150000,"lat":51,"lon":0,"seen_pos":1},
    {"hex":"4ca2d6","lat":"51","lon":0,"seen_pos":1},
    {"hex":"4ca2d7","lat":51,"lon":1,"seen_pos":1,"gs":"fast","track":10,"flight":"ein 1"},
    {"hex":"4ca2d8","lat":51,"lon":1,"seen_pos":1e300}]})");
  ASSERT_TRUE(r.ok());
  const AircraftJson& doc = r.value();
  ASSERT_EQ(doc.reports.size(), 2u);
  EXPECT_EQ(doc.reports[0].icao, "A1B2C3");
  EXPECT_FALSE(doc.reports[0].altitude_ft);
  EXPECT_EQ(doc.reports[1].icao, "4CA2D7");
  EXPECT_FALSE(doc.reports[1].ground_speed_kt);  // no usable speed: no velocity
  EXPECT_EQ(doc.reports[1].callsign, "");
  EXPECT_EQ(doc.without_position, 2);  // a latitude in a string; a position of no known time
  EXPECT_TRUE(doc.refused.empty());
  const std::map<std::string, int> expected = {
      {"alt_baro", 1}, {"lat", 1}, {"gs", 1}, {"flight", 1}, {"seen_pos", 1}};
  EXPECT_EQ(doc.unusable, expected);
}

// dump1090-mutability, as Debian packages it: the old field names.
TEST(AircraftJson, Dump1090MutabilitysSchema) {
  const auto r = ParseAircraftJson(R"({ "now" : 1700000000.0, "messages" : 1794,
  "aircraft" : [
    {"hex":"4ca2d6","squawk":"7000","flight":"EIN123  ","lat":51.456780,"lon":-0.987650,
     "nucp":7,"seen_pos":0.6,"altitude":37000,"vert_rate":-832,"track":271,"speed":420,
     "category":"A3","mlat":[],"tisb":[],"messages":42,"seen":0.2,"rssi":-21.4},
    {"hex":"3c6444","altitude":"ground","speed":12,"track":90,"lat":50.03,"lon":8.57,
     "seen_pos":2.5,"seen":0.5}]})");
  ASSERT_TRUE(r.ok()) << r.error().message;
  const AircraftJson& doc = r.value();
  EXPECT_EQ(doc.schema, JsonSchema::kDump1090);
  EXPECT_STREQ(JsonSchemaName(doc.schema), "dump1090-mutability");
  ASSERT_EQ(doc.reports.size(), 2u);
  const AircraftReport& a = doc.reports[0];
  EXPECT_EQ(a.altitude_ft, 37000.0);  // from `altitude`: no longer unknown
  EXPECT_EQ(a.ground_speed_kt, 420.0);
  EXPECT_EQ(a.track_deg, 271.0);
  EXPECT_EQ(a.vertical_rate_fpm, -832.0);
  EXPECT_EQ(a.position_ns, 1'699'999'999'400'000'000);
  EXPECT_EQ(doc.reports[1].on_ground, true);
  EXPECT_TRUE(doc.unusable.empty());
}

// The ADS-B Exchange v2 / airplanes.live API: `ac` and `now` in ms; readsb's
// `lastPosition` when the position is stale.
TEST(AircraftJson, AdsbExchangeV2AndReadsbsLastPosition) {
  const auto r = ParseAircraftJson(R"({"ac":[
    {"hex":"4ca2d6","type":"adsb_icao","flight":"EIN123  ","alt_baro":37000,"alt_geom":37250,
     "gs":420.5,"track":271.2,"geom_rate":-800,"lat":51.45678,"lon":-0.98765,"nic":8,
     "nac_p":9,"seen_pos":0.4,"seen":0.1},
    {"hex":"3c6444","alt_baro":12000,"lastPosition":{"lat":50.1,"lon":8.6,"nic":8,"rc":186,
     "seen_pos":12.5},"seen":0.3}],
   "msg":"No error","now":1700000000500,"total":2,"ctime":1700000000600,"ptime":10})");
  ASSERT_TRUE(r.ok()) << r.error().message;
  const AircraftJson& doc = r.value();
  EXPECT_EQ(doc.schema, JsonSchema::kAdsbxV2);
  EXPECT_EQ(doc.now_ns, 1'700'000'000'500'000'000);
  ASSERT_EQ(doc.reports.size(), 2u);
  EXPECT_EQ(doc.reports[0].position_ns, 1'700'000'000'100'000'000);
  EXPECT_EQ(doc.reports[0].vertical_rate_fpm, -800.0);  // geom_rate when there is no baro_rate
  EXPECT_EQ(doc.reports[1].latitude_deg, 50.1);
  EXPECT_EQ(doc.reports[1].position_ns, 1'699'999'988'000'000'000);  // its own seen_pos
  EXPECT_EQ(ParseAircraftJson(R"({"ac":[]})").error().message,
            "aircraft.json: now: missing or not a time in milliseconds");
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
}

}  // namespace
}  // namespace wellclear::feeds
