// What the feeds carry beyond single lines: SBS-1 lines written back
// (FormatSbsLine), a stream decoded and counted (SbsDecoder), capture files,
// the reconnect backoff, and the TCP line transport over a real loopback
// socket.
#include <chrono>
#include <gtest/gtest.h>
#include <string>
#include <thread>
#include <vector>

#include "parsed.hpp"

#include "wellclear/feeds/backoff.hpp"
#include "wellclear/feeds/capture.hpp"
#include "wellclear/feeds/sbs.hpp"

namespace wellclear::feeds {
namespace {

using namespace std::chrono_literals;

constexpr StampNs kNoon = 1'797'336'000'123'000'000;  // 2026-12-15 12:00:00.123 UTC

TEST(FormatSbsLine, EveryTransmissionTypeParsesBackToItsFields) {
  SbsMessage all;
  all.icao = "3C6DD4";
  all.callsign = "DLH4AB";
  all.altitude_ft = 2500;
  all.ground_speed_kt = 120.5;
  all.track_deg = 271.3;
  all.latitude_deg = 48.123456;
  all.longitude_deg = -11.654321;
  all.vertical_rate_fpm = -640;
  all.squawk = 7000;
  all.alert = false;
  all.emergency = true;
  all.spi = false;
  all.on_ground = false;
  for (int type = 1; type <= 8; ++type) {
    all.transmission_type = type;
    const std::string line = FormatSbsLine(all, kNoon);
    SCOPED_TRACE(line);
    const SbsMessage back = Parsed(line);
    EXPECT_EQ(back.transmission_type, type);
    EXPECT_EQ(back.icao, "3C6DD4");
    // Exactly the fields the type carries come back (sbs.hpp's table).
    EXPECT_EQ(back.callsign.has_value(), type == 1);
    EXPECT_EQ(back.altitude_ft.has_value(), type == 2 || type == 3 || (type >= 5 && type <= 7));
    EXPECT_EQ(back.ground_speed_kt.has_value(), type == 2 || type == 4);
    EXPECT_EQ(back.latitude_deg.has_value(), type == 2 || type == 3);
    EXPECT_EQ(back.vertical_rate_fpm.has_value(), type == 4);
    EXPECT_EQ(back.squawk.has_value(), type == 6);
    if (back.callsign) {
      EXPECT_EQ(*back.callsign, "DLH4AB");
    }
    if (back.altitude_ft) {
      EXPECT_EQ(*back.altitude_ft, 2500);
    }
    if (back.ground_speed_kt) {
      EXPECT_NEAR(*back.ground_speed_kt, 120.5, 0.05);
    }
    if (back.track_deg) {
      EXPECT_NEAR(*back.track_deg, 271.3, 0.05);
    }
    if (back.latitude_deg) {
      EXPECT_NEAR(*back.latitude_deg, 48.123456, 5e-7);
      EXPECT_NEAR(*back.longitude_deg, -11.654321, 5e-7);
    }
    if (back.vertical_rate_fpm) {
      EXPECT_EQ(*back.vertical_rate_fpm, -640);
    }
    if (back.squawk) {
      EXPECT_EQ(*back.squawk, 7000);
    }
    if (back.emergency) {
      EXPECT_TRUE(*back.emergency);
    }
  }
}

TEST(FormatSbsLine, WritesTheGenerationTimeInUtc) {
  SbsMessage m;
  m.transmission_type = 8;
  m.icao = "ABCDEF";
  m.on_ground = true;
  EXPECT_EQ(FormatSbsLine(m, kNoon),
            "MSG,8,1,1,ABCDEF,1,2026/12/15,12:00:00.123,2026/12/15,12:00:00.123,,,,,,,,,,,,-1");
}

TEST(SbsDecoder, CombinesAStreamCutAnywhereAndCountsEachRefusal) {
  std::vector<AircraftReport> reports;
  std::vector<std::pair<SbsReject, std::int64_t>> refusals;
  SbsDecoder decoder(
      [&](const AircraftReport& r) { reports.push_back(r); },
      [&](const SbsError& e, std::int64_t n) { refusals.emplace_back(e.reason, n); });
  SbsMessage m;
  m.icao = "4CA2D6";
  m.transmission_type = 1;
  m.callsign = "EIN123";
  std::string stream = FormatSbsLine(m, kNoon) + "\r\n";
  m = {};
  m.icao = "4CA2D6";
  m.transmission_type = 3;
  m.altitude_ft = 1000;
  m.latitude_deg = 53.4;
  m.longitude_deg = -6.2;
  stream += FormatSbsLine(m, kNoon) + "\n";
  stream += "garbage\n\nMSG,3,1,1,XYZ,1,,,,,,,,,,,,,,,,\n";  // length, empty, field count
  stream += std::string(1000, 'x') + "\n";                   // too long
  // Byte by byte: a TCP stream may split anywhere.
  for (char c : stream) decoder.Feed(std::string_view(&c, 1), kNoon + 5);

  ASSERT_EQ(reports.size(), 1U);
  EXPECT_EQ(reports[0].icao, "4CA2D6");
  EXPECT_EQ(reports[0].callsign, "EIN123");
  EXPECT_EQ(reports[0].position_ns, kNoon + 5);
  const SbsCounters& c = decoder.counters();
  EXPECT_EQ(c.lines, 6);
  EXPECT_EQ(c.messages, 2);
  EXPECT_EQ(c.reports, 1);
  EXPECT_EQ(c.rejected[static_cast<std::size_t>(SbsReject::kLength)], 2);
  EXPECT_EQ(c.rejected[static_cast<std::size_t>(SbsReject::kEmpty)], 1);
  EXPECT_EQ(c.rejected[static_cast<std::size_t>(SbsReject::kAddress)], 1);
  EXPECT_EQ(c.rejected_total(), 4);
  ASSERT_EQ(refusals.size(), 4U);
  EXPECT_EQ(refusals[0], std::make_pair(SbsReject::kLength, std::int64_t{1}));
  EXPECT_EQ(refusals[3], std::make_pair(SbsReject::kLength, std::int64_t{2}));
}

TEST(Capture, LinesRoundTripWithExactNanoseconds) {
  const std::string sbs =
      "MSG,8,1,1,ABCDEF,1,2026/12/15,12:00:00.123,2026/12/15,12:00:00.123,,,,,,,,,,,,0";
  const std::string line = FormatCaptureLine(kNoon + 7, sbs);
  EXPECT_EQ(line.substr(0, 21), "1797336000.123000007 ");
  const std::string text = line + "\r\n";  // the parsed line is a view into it
  const auto parsed = ParseCaptureLine(text);
  ASSERT_TRUE(parsed.ok()) << parsed.error().message;
  ASSERT_TRUE(parsed.value().has_value());
  EXPECT_EQ(parsed.value()->receive_ns, kNoon + 7);
  EXPECT_EQ(parsed.value()->sbs, sbs);

  const auto short_fraction = ParseCaptureLine("12.5 MSG");
  ASSERT_TRUE(short_fraction.ok());
  EXPECT_EQ(short_fraction.value()->receive_ns, 12'500'000'000);
  const auto whole = ParseCaptureLine("12 MSG");
  ASSERT_TRUE(whole.ok());
  EXPECT_EQ(whole.value()->receive_ns, 12'000'000'000);
}

TEST(Capture, CommentsAreSkippedAndBadTimesNamed) {
  for (const char* comment : {"", "   ", "# recorded at EDDM", "\r\n"}) {
    const auto r = ParseCaptureLine(comment);
    ASSERT_TRUE(r.ok()) << comment;
    EXPECT_FALSE(r.value().has_value()) << comment;
  }
  for (const char* bad : {"MSG,3,1", "-5.0 MSG", "12.x MSG", "12.1234567890 MSG", "1e9 MSG",
                          "99999999999999999999 MSG", "12. MSG"}) {
    const auto r = ParseCaptureLine(bad);
    ASSERT_FALSE(r.ok()) << bad;
    EXPECT_NE(r.error().message.find("receive time"), std::string::npos) << r.error().message;
  }
}

TEST(Capture, DueTimesScaleWithTheSpeed) {
  EXPECT_EQ(CaptureDueNs(10'000, 0, 500, 1.0), 10'500);
  EXPECT_EQ(CaptureDueNs(10'000, 0, 500, 10.0), 1'500);
  EXPECT_EQ(CaptureDueNs(0, 0, 500, 4.0), 500);
}

TEST(Backoff, DoublesUpToTheCapAndResets) {
  Backoff b(0.5, 3.0);
  EXPECT_DOUBLE_EQ(b.Next(), 0.5);
  EXPECT_DOUBLE_EQ(b.Next(), 1.0);
  EXPECT_DOUBLE_EQ(b.Next(), 2.0);
  EXPECT_DOUBLE_EQ(b.Next(), 3.0);
  EXPECT_DOUBLE_EQ(b.Next(), 3.0);
  b.Reset();
  EXPECT_DOUBLE_EQ(b.Next(), 0.5);
}

}  // namespace
}  // namespace wellclear::feeds
