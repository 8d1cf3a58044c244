// SBS-1 BaseStation lines as dump1090/readsb write them on port 30003.
#include "wellclear/feeds/sbs.hpp"

#include <gtest/gtest.h>
#include <string>
#include <vector>

#include "parsed.hpp"

namespace wellclear::feeds {
namespace {

// Fields 1–10 of every example line; fields 11–22 follow.
const std::string kHead = "MSG,%,1,1,4CA2D6,1,2016/05/17,10:01:02.123,2016/05/17,10:01:02.124,";

std::string Msg(int type, const std::string& tail, const std::string& address = "4CA2D6") {
  std::string head = kHead;
  head.replace(head.find('%'), 1, std::to_string(type));
  head.replace(head.find("4CA2D6"), 6, address);
  return head + tail;
}

SbsReject Refused(const std::string& line) {
  auto r = ParseSbsLine(line);
  if (std::holds_alternative<SbsMessage>(r)) {
    ADD_FAILURE() << "accepted: " << line;
    return SbsReject::kEmpty;
  }
  return std::get<SbsError>(r).reason;
}

TEST(Sbs, Msg1CarriesTheCallsign) {
  const SbsMessage m = Parsed(Msg(1, "EIN123  ,,,,,,,,,,,0"));
  EXPECT_EQ(m.transmission_type, 1);
  EXPECT_EQ(m.icao, "4CA2D6");
  EXPECT_EQ(m.callsign, "EIN123");        // trailing blanks removed
  EXPECT_FALSE(m.on_ground.has_value());  // MSG 1 carries no flags
  EXPECT_FALSE(m.altitude_ft.has_value());
}

TEST(Sbs, Msg3CarriesAltitudePositionAndFlags) {
  const SbsMessage m = Parsed(Msg(3, ",37000,,,51.45678,-0.98765,,,0,-1,0,0"));
  EXPECT_EQ(m.altitude_ft, 37000.0);
  EXPECT_EQ(m.latitude_deg, 51.45678);
  EXPECT_EQ(m.longitude_deg, -0.98765);
  EXPECT_EQ(m.alert, false);
  EXPECT_EQ(m.emergency, true);
  EXPECT_EQ(m.on_ground, false);
  EXPECT_FALSE(m.ground_speed_kt.has_value());
}

TEST(Sbs, Msg4CarriesVelocityOnly) {
  // A position in a MSG 4 is not a field it carries: ignored.
  const SbsMessage m = Parsed(Msg(4, ",,420.5,271.2,51.0,-1.0,-832,,,,,0"));
  EXPECT_EQ(m.ground_speed_kt, 420.5);
  EXPECT_EQ(m.track_deg, 271.2);
  EXPECT_EQ(m.vertical_rate_fpm, -832.0);
  EXPECT_FALSE(m.latitude_deg.has_value());
  EXPECT_FALSE(m.on_ground.has_value());
}

TEST(Sbs, Msg2To8TakeTheirOwnFields) {
  const SbsMessage surface = Parsed(Msg(2, ",0,12,90,53.42,-6.27,,,,,,-1"));
  EXPECT_EQ(surface.ground_speed_kt, 12.0);
  EXPECT_EQ(surface.latitude_deg, 53.42);
  EXPECT_EQ(surface.on_ground, true);
  const SbsMessage alt = Parsed(Msg(5, ",37000,,,,,,,-1,,0,0"));
  EXPECT_EQ(alt.altitude_ft, 37000.0);
  EXPECT_EQ(alt.alert, true);
  EXPECT_FALSE(alt.emergency.has_value());  // MSG 5 carries no emergency flag
  const SbsMessage id = Parsed(Msg(6, ",37000,,,,,,7000,0,0,0,0"));
  EXPECT_EQ(id.squawk, 7000);
  EXPECT_EQ(Parsed(Msg(7, ",37000,,,,,,,,,,0")).altitude_ft, 37000.0);
  const SbsMessage allcall = Parsed(Msg(8, ",,,,,,,,,,,-1"));
  EXPECT_EQ(allcall.on_ground, true);
  EXPECT_FALSE(allcall.altitude_ft.has_value());
}

TEST(Sbs, ZeroZeroMeansNoPosition) {
  const SbsMessage m = Parsed(Msg(3, ",37000,,,0,0,,,0,0,0,0"));
  EXPECT_FALSE(m.latitude_deg.has_value());
  EXPECT_EQ(m.altitude_ft, 37000.0);
}

TEST(Sbs, CrlfLfAndLowerCaseHexAreAccepted) {
  EXPECT_EQ(Parsed(Msg(3, ",1000,,,51,-1,,,0,0,0,0\r\n")).latitude_deg, 51.0);
  EXPECT_EQ(Parsed(Msg(3, ",1000,,,51,-1,,,0,0,0,0\n")).latitude_deg, 51.0);
  EXPECT_EQ(Parsed(Msg(3, ",1000,,,51,-1,,,0,0,0,0", "4ca2d6")).icao, "4CA2D6");
}

TEST(Sbs, EachValidationRuleRefusesItsCase) {
  const std::string good = Msg(3, ",37000,,,51.45678,-0.98765,,,0,0,0,0");
  EXPECT_EQ(Refused(""), SbsReject::kEmpty);
  EXPECT_EQ(Refused("\r\n"), SbsReject::kEmpty);
  EXPECT_EQ(Refused("MSG,3,1,1"), SbsReject::kLength);                          // truncated
  EXPECT_EQ(Refused(good + std::string(200, ' ')), SbsReject::kLength);         // > 200 bytes
  EXPECT_EQ(Refused(good.substr(0, good.rfind(','))), SbsReject::kFieldCount);  // 21 fields
  EXPECT_EQ(Refused(good + ",0"), SbsReject::kFieldCount);                      // 23 fields
  std::string sel = good;
  sel.replace(0, 3, "SEL");
  EXPECT_EQ(Refused(sel), SbsReject::kNotMsg);
  EXPECT_EQ(Refused(Msg(9, ",37000,,,51,-1,,,0,0,0,0")), SbsReject::kTransmissionType);
  EXPECT_EQ(Refused(Msg(3, ",37000,,,51,-1,,,0,0,0,0", "4CA2DZ")), SbsReject::kAddress);
  EXPECT_EQ(Refused(Msg(3, ",37000,,,51,-1,,,0,0,0,0", "4CA2D")), SbsReject::kAddress);
  EXPECT_EQ(Refused(Msg(1, "ein123,,,,,,,,,,,0")), SbsReject::kCallsign);
  EXPECT_EQ(Refused(Msg(1, "EIN12345X,,,,,,,,,,,0")), SbsReject::kCallsign);
  EXPECT_EQ(Refused(Msg(3, ",nan,,,51,-1,,,0,0,0,0")), SbsReject::kNumber);
  EXPECT_EQ(Refused(Msg(3, ",37000x,,,51,-1,,,0,0,0,0")), SbsReject::kNumber);
  EXPECT_EQ(Refused(Msg(3, ",100001,,,51,-1,,,0,0,0,0")), SbsReject::kAltitude);
  EXPECT_EQ(Refused(Msg(3, ",-5001,,,51,-1,,,0,0,0,0")), SbsReject::kAltitude);
  EXPECT_EQ(Refused(Msg(3, ",37000,,,91,-1,,,0,0,0,0")), SbsReject::kPosition);
  EXPECT_EQ(Refused(Msg(3, ",37000,,,51,181,,,0,0,0,0")), SbsReject::kPosition);
  EXPECT_EQ(Refused(Msg(3, ",37000,,,51,,,,0,0,0,0")), SbsReject::kPosition);
  EXPECT_EQ(Refused(Msg(3, ",37000,,,51,-1,,,1,0,0,0")), SbsReject::kFlag);
  EXPECT_EQ(Refused(Msg(6, ",37000,,,,,,7008,0,0,0,0")), SbsReject::kNumber);  // not octal-sized
}

TEST(Sbs, RefusalsNameTheFieldAndValue) {
  const auto r = ParseSbsLine(Msg(3, ",120000,,,51,-1,,,0,0,0,0"));
  ASSERT_TRUE(std::holds_alternative<SbsError>(r));
  EXPECT_EQ(std::get<SbsError>(r).message, "altitude '120000': must be -5000 to 100000 ft");
  EXPECT_STREQ(SbsRejectName(SbsReject::kFieldCount), "field_count");
}

TEST(Sbs, BinaryGarbageIsRefusedNotCrashed) {
  std::string garbage;
  for (int i = 0; i < 180; ++i) garbage.push_back(static_cast<char>((i * 37 + 11) % 256));
  const auto r = ParseSbsLine(garbage);
  ASSERT_TRUE(std::holds_alternative<SbsError>(r));
  for (char c : std::get<SbsError>(r).message) EXPECT_NE(c, '\0');
}

TEST(LineSplitter, SplitsChunksOnLfAndCrlfAndBoundsLongLines) {
  LineSplitter split;
  std::vector<std::string> lines;
  auto collect = [&](std::string_view l) { lines.emplace_back(l); };
  split.Feed("abc\r\nde", collect);
  split.Feed("f\n\nxyz", collect);
  EXPECT_EQ(lines, (std::vector<std::string>{"abc", "def", ""}));
  // A 10 MB line: reported once as 201 bytes (refused for its length), the
  // rest dropped, and the next line is whole.
  lines.clear();
  split.Feed("\n", collect);  // ends "xyz"
  const std::string huge(10 * 1024 * 1024, 'A');
  split.Feed(huge, collect);
  split.Feed(huge + "\nnext\n", collect);
  ASSERT_EQ(lines.size(), 3u);
  EXPECT_EQ(lines[0], "xyz");
  EXPECT_EQ(lines[1].size(), 201u);
  EXPECT_EQ(ParseSbsLine(lines[1]).index(), 1u);  // refused
  EXPECT_EQ(lines[2], "next");
}

TEST(SbsAggregator, CombinesNewestPositionAndVelocityWithTheirTimes) {
  SbsAggregator agg;
  EXPECT_FALSE(agg.Add(Parsed(Msg(1, "EIN123  ,,,,,,,,,,,0")), 100).has_value());
  EXPECT_FALSE(agg.Add(Parsed(Msg(4, ",,420,90,,,0,,,,,0")), 200).has_value());
  const auto report = agg.Add(Parsed(Msg(3, ",37000,,,51.5,-0.5,,,0,0,0,0")), 300);
  ASSERT_TRUE(report.has_value());
  EXPECT_EQ(report->callsign, "EIN123");
  EXPECT_EQ(report->latitude_deg, 51.5);
  EXPECT_EQ(report->position_ns, 300);
  EXPECT_EQ(report->ground_speed_kt, 420.0);
  EXPECT_EQ(report->velocity_ns, 200);
  EXPECT_EQ(report->altitude_ft, 37000.0);
  // A newer velocity then a newer position: both newest, each with its time.
  agg.Add(Parsed(Msg(4, ",,430,95,,,0,,,,,0")), 400);
  const auto next = agg.Add(Parsed(Msg(3, ",37100,,,51.6,-0.5,,,0,0,0,0")), 500);
  EXPECT_EQ(next->ground_speed_kt, 430.0);
  EXPECT_EQ(next->velocity_ns, 400);
  EXPECT_EQ(next->position_ns, 500);
  // Another aircraft does not mix in.
  const auto other = agg.Add(Parsed(Msg(3, ",5000,,,52,-1,,,0,0,0,0", "ABCDEF")), 600);
  EXPECT_EQ(other->callsign, "");
  EXPECT_FALSE(other->ground_speed_kt.has_value());
  EXPECT_EQ(agg.size(), 2u);
  agg.Expire(550);
  EXPECT_EQ(agg.size(), 1u);
}

}  // namespace
}  // namespace wellclear::feeds
