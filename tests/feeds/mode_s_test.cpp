// Mode S / ADS-B decoding: published frames (The 1090 MHz Riddle, pyModeS
// test suite) decode to their published values; encoder round trips.
#include "wellclear/feeds/mode_s.hpp"

#include <cmath>
#include <gtest/gtest.h>
#include <random>
#include <string>
#include <vector>

#include "mode_s_encoder.hpp"

namespace wellclear::feeds {
namespace {

namespace enc = encoder;

std::vector<std::uint8_t> FromHex(const std::string& hex) {
  std::vector<std::uint8_t> out;
  for (std::size_t i = 0; i + 1 < hex.size(); i += 2) {
    out.push_back(static_cast<std::uint8_t>(std::stoi(hex.substr(i, 2), nullptr, 16)));
  }
  return out;
}

double DistanceM(LatLon a, LatLon b) { return DistanceNm(a, b) * 1852.0; }

// Half the 17-bit CPR cell at `lat` (DO-260B A.1.7: Dlat/2^17 by
// Dlon/2^17), the most a decoded position may be off: ≈ 3.7 m at the
// equator, growing towards ±87° where a longitude zone spans 180–360°.
double CprToleranceM(double lat, bool odd) {
  const double m_per_deg = 1852.0 * 60.0;
  const double dlat = 360.0 / (odd ? 59 : 60),
               dlon = 360.0 / std::max(CprNl(lat) - (odd ? 1 : 0), 1);
  const double half_lat_m = dlat / 131072.0 / 2 * m_per_deg;
  const double half_lon_m = dlon / 131072.0 / 2 * m_per_deg * std::cos(lat * M_PI / 180);
  return std::hypot(half_lat_m, half_lon_m) * 1.05 + 0.1;
}

constexpr StampNs kT0 = 1'700'000'000 * kNsPerSecond;

// A decoder that keeps every report and reject.
struct Harness {
  explicit Harness(ModeSConfig config = {})
      : decoder(
            config, [this](const AircraftReport& r) { reports.push_back(r); },
            [this](const ModeSError& e, std::int64_t) { rejects.push_back(e.reason); }) {}
  void Feed(std::span<const std::uint8_t> frame, StampNs t, bool mlat = false) {
    decoder.Decode(frame, t, mlat);
  }
  void Feed(const std::string& hex, StampNs t) {
    const auto bytes = FromHex(hex);
    decoder.Decode(bytes, t);
  }
  std::int64_t Count(ModeSReject r) const { return decoder.counters().count(r); }
  /// The frame `hex` at `t`, then what the decoder keeps of `address`.
  const ModeSAircraft* Heard(const std::string& hex, StampNs t, std::uint32_t address) {
    Feed(hex, t);
    return decoder.Aircraft(address);
  }
  ModeSDecoder decoder;
  std::vector<AircraftReport> reports;
  std::vector<ModeSReject> rejects;
};

// --- CRC ---------------------------------------------------------------------

TEST(ModeSCrc, PublishedFramesHaveZeroResidual) {
  for (const char* hex : {"8D4840D6202CC371C32CE0576098", "8D40621D58C382D690C8AC2863A7",
                          "8D40621D58C386435CC412692AD6", "8D485020994409940838175B284F",
                          "8D406B902015A678D4D220AA4BDA", "8DA05F219B06B6AF189400CBC33F"}) {
    EXPECT_EQ(ModeSResidual(FromHex(hex)), 0u) << hex;
  }
}

TEST(ModeSCrc, EverySingleBitFlipIsDetected) {
  const auto good = FromHex("8D4840D6202CC371C32CE0576098");
  for (std::size_t bit = 0; bit < 112; ++bit) {
    auto bad = good;
    bad[bit / 8] ^= static_cast<std::uint8_t>(0x80 >> (bit % 8));
    EXPECT_NE(ModeSResidual(bad), 0u) << "bit " << bit;
  }
}

TEST(ModeSCrc, TableCrcMatchesTheEncodersBitwiseDivision) {
  std::mt19937 rng(1);
  for (int n = 0; n < 1000; ++n) {
    std::vector<std::uint8_t> data(1 + rng() % 11);
    for (auto& b : data) b = static_cast<std::uint8_t>(rng());
    EXPECT_EQ(ModeSCrc(data), enc::Crc24(data));
  }
}

TEST(ModeSCrc, CorruptedFrameIsDroppedAndCounted) {
  Harness h;
  auto bad = FromHex("8D4840D6202CC371C32CE0576098");
  bad[6] ^= 0x04;
  h.Feed(bad, kT0);
  EXPECT_EQ(h.Count(ModeSReject::kBadCrc), 1);
  EXPECT_EQ(h.decoder.aircraft(), 0u);  // a bad frame creates no aircraft
}

// --- Identification ----------------------------------------------------------

TEST(ModeSIdentification, RiddleExampleIsKlm1023) {
  Harness h;
  h.Feed("8D4840D6202CC371C32CE0576098", kT0);
  const ModeSAircraft* a = h.decoder.Aircraft(0x4840D6);
  ASSERT_NE(a, nullptr);
  EXPECT_EQ(a->report.callsign, "KLM1023");
  EXPECT_EQ(a->report.icao, "4840D6");
  EXPECT_EQ(a->category, 4 * 8 + 0);
  EXPECT_TRUE(h.reports.empty());  // no position yet, no report
}

TEST(ModeSIdentification, PyModeSExampleIsEzy85mh) {
  Harness h;
  h.Feed("8D406B902015A678D4D220AA4BDA", kT0);
  EXPECT_EQ(h.decoder.Aircraft(0x406B90)->report.callsign, "EZY85MH");
}

TEST(ModeSIdentification, CharacterOutsideTheSetIsRefused) {
  Harness h;
  std::uint64_t me = 0;
  enc::PutBits(me, 1, 5, 4);
  enc::PutBits(me, 9, 14, 0);  // code 0 is no character
  h.Feed(enc::EncodeExtendedSquitter(0xABCDEF, me), kT0);
  EXPECT_EQ(h.Count(ModeSReject::kBadCallsign), 1);
}

// --- Airborne position -------------------------------------------------------

TEST(ModeSPosition, RiddlePairDecodesGlobally) {
  // The Riddle, "Airborne position": the even frame is the newer one.
  Harness h;
  h.Feed("8D40621D58C386435CC412692AD6", kT0);                 // odd
  h.Feed("8D40621D58C382D690C8AC2863A7", kT0 + kNsPerSecond);  // even, newer
  ASSERT_EQ(h.reports.size(), 1u);
  EXPECT_NEAR(h.reports[0].latitude_deg, 52.2572, 1e-4);
  EXPECT_NEAR(h.reports[0].longitude_deg, 3.91937, 1e-5);
  EXPECT_EQ(h.reports[0].altitude_ft, 38000.0);
  EXPECT_EQ(h.reports[0].on_ground, false);
  EXPECT_EQ(h.reports[0].position_ns, kT0 + kNsPerSecond);
  EXPECT_EQ(h.Count(ModeSReject::kCprNoPair), 1);  // the first frame alone
}

TEST(ModeSPosition, PyModeSPairOddNewer) {
  Harness h;
  h.Feed("8D40058B58C901375147EFD09357", kT0);                 // even
  h.Feed("8D40058B58C904A87F402D3B8C59", kT0 + kNsPerSecond);  // odd, newer
  ASSERT_EQ(h.reports.size(), 1u);
  EXPECT_NEAR(h.reports[0].latitude_deg, 49.81755, 1e-3);
  EXPECT_NEAR(h.reports[0].longitude_deg, 6.08442, 1e-3);
  EXPECT_EQ(h.reports[0].altitude_ft, 39000.0);
}

TEST(ModeSPosition, PairOlderThanTenSecondsIsNoPair) {
  Harness h;
  h.Feed("8D40058B58C901375147EFD09357", kT0);
  h.Feed("8D40058B58C904A87F402D3B8C59", kT0 + 11 * kNsPerSecond);
  EXPECT_TRUE(h.reports.empty());
  EXPECT_EQ(h.Count(ModeSReject::kCprNoPair), 2);
}

TEST(ModeSPosition, LocalDecodeAgainstReference) {
  // pyModeS test_cpr: reference 49.0, 6.0 → 49.82410, 6.06785 (even frame).
  ModeSConfig config;
  config.reference = LatLon{49.0, 6.0};
  Harness h(config);
  h.Feed("8D40058B58C901375147EFD09357", kT0);
  ASSERT_EQ(h.reports.size(), 1u);
  EXPECT_NEAR(h.reports[0].latitude_deg, 49.82410, 1e-3);
  EXPECT_NEAR(h.reports[0].longitude_deg, 6.06785, 1e-3);
}

TEST(ModeSPosition, LocalDecodeNearAZoneBoundary) {
  // pyModeS "numerical challenge": reference close to (360/59)·5.
  const auto f = FromHex("8D06A15358BF17FF7D4A84B47B95");
  std::uint64_t me = 0;
  for (int i = 4; i < 11; ++i) me = (me << 8) | f[static_cast<std::size_t>(i)];
  const auto lat = static_cast<std::uint32_t>((me >> 17) & 0x1FFFF);
  const auto lon = static_cast<std::uint32_t>(me & 0x1FFFF);
  const bool odd = ((me >> 34) & 1) != 0;
  const LatLon p = CprLocal(lat, lon, odd, {30.508474576271183, 7.2 * 5.0 + 3e-15}, false);
  EXPECT_NEAR(p.latitude_deg, 30.50540, 1e-3);
  EXPECT_NEAR(p.longitude_deg, 33.44787, 1e-3);
}

TEST(ModeSPosition, LocalDecodeBeyondReferenceRangeIsRefused) {
  ModeSConfig config;
  config.reference = LatLon{48.0, 6.0};  // ≈ 110 NM south of the aircraft
  config.reference_range_nm = 100.0;
  Harness h(config);
  h.Feed("8D40058B58C901375147EFD09357", kT0);
  EXPECT_TRUE(h.reports.empty());
  EXPECT_EQ(h.Count(ModeSReject::kCprTooFar), 1);
}

TEST(ModeSPosition, AltitudeCodesFromPyModeS) {
  // pyModeS test_bds05, negative and small altitudes (25 ft coding).
  const std::vector<std::pair<std::string, int>> cases = {
      {"8d484fde5803b647ecec4fcdd74f", -325}, {"8d4845575803c647bcec2a980abc", -300},
      {"8d3424d25803d64c18ee03351f89", -275}, {"8d4401e458058645a8ea90496290", 0},
      {"8d346355580596459cea86756acc", 25},   {"8d346355580b064116e70a269f97", 1000},
      {"8d343386581f06318ad4fecab734", 5000}, {"8D40058B58C901375147EFD09357", 39000}};
  for (const auto& [hex, feet] : cases) {
    const auto f = FromHex(hex);
    const std::uint32_t ac12 = ((std::uint32_t{f[5]} << 4) | (f[6] >> 4)) & 0xFFF;
    EXPECT_EQ(DecodeAltitudeCode12Ft(ac12), feet) << hex;
  }
}

TEST(ModeSPosition, NlAtKnownLatitudes) {
  EXPECT_EQ(CprNl(0.0), 59);
  EXPECT_EQ(CprNl(-0.1), 59);
  EXPECT_EQ(CprNl(45.0), 42);
  EXPECT_EQ(CprNl(80.0), 10);
  EXPECT_EQ(CprNl(87.0), 2);
  EXPECT_EQ(CprNl(-87.0), 2);
  EXPECT_EQ(CprNl(87.5), 1);
  // Table and closed formula agree everywhere on a fine grid.
  for (double lat = -89.9; lat < 90.0; lat += 0.0137) EXPECT_EQ(CprNl(lat), enc::Nl(lat)) << lat;
}

TEST(ModeSPosition, PairStraddlingAnNlBoundaryIsRefused) {
  // Even frame just south of the NL 59/58 transition (10.4704713°), odd
  // frame 0.01° north of it: the latitudes fall into different NL zones.
  Harness h;
  const double boundary = 10.47047130;
  h.Feed(enc::EncodeAirbornePosition(0x111111, boundary - 0.005, 20.0, 5000, false), kT0);
  h.Feed(enc::EncodeAirbornePosition(0x111111, boundary + 0.005, 20.0, 5000, true),
         kT0 + kNsPerSecond);
  EXPECT_TRUE(h.reports.empty());
  EXPECT_EQ(h.Count(ModeSReject::kCprNlMismatch), 1);
}

TEST(ModeSPosition, JumpIsRefusedAndThreeInARowResetTheTrack) {
  Harness h;
  const std::uint32_t icao = 0x222222;
  StampNs t = kT0;
  auto pair = [&](double lat, double lon) {
    h.Feed(enc::EncodeAirbornePosition(icao, lat, lon, 10000, false), t += kNsPerSecond / 2);
    h.Feed(enc::EncodeAirbornePosition(icao, lat, lon, 10000, true), t += kNsPerSecond / 2);
  };
  pair(50.0, 8.0);  // one report (the odd frame completes the pair)
  ASSERT_EQ(h.reports.size(), 1u);
  // 11 s later 1° of latitude (60 NM) farther: far beyond 1000 kt. The
  // first frame decodes locally against the old position, the next ones as
  // pairs among themselves; each is refused.
  t += 11 * kNsPerSecond;
  h.Feed(enc::EncodeAirbornePosition(icao, 51.0, 8.0, 10000, false), t += kNsPerSecond / 2);
  EXPECT_EQ(h.Count(ModeSReject::kPositionJump), 1);
  h.Feed(enc::EncodeAirbornePosition(icao, 51.0, 8.0, 10000, true), t += kNsPerSecond / 2);
  h.Feed(enc::EncodeAirbornePosition(icao, 51.0, 8.0, 10000, false), t += kNsPerSecond / 2);
  EXPECT_EQ(h.Count(ModeSReject::kPositionJump), 3);
  EXPECT_EQ(h.reports.size(), 1u);
  // After three refusals in a row the old position is forgotten.
  h.Feed(enc::EncodeAirbornePosition(icao, 51.0, 8.0, 10000, true), t += kNsPerSecond / 2);
  ASSERT_EQ(h.reports.size(), 2u);
  EXPECT_NEAR(h.reports[1].latitude_deg, 51.0, 1e-4);
}

TEST(ModeSPosition, GnssHeightIsMarked) {
  Harness h;
  h.Feed(
      enc::EncodeAirbornePosition(0x333333, 40.0, -75.0, 12525, false, enc::AltitudeSource::kGnss),
      kT0);
  h.Feed(
      enc::EncodeAirbornePosition(0x333333, 40.0, -75.0, 12525, true, enc::AltitudeSource::kGnss),
      kT0 + 1);
  ASSERT_EQ(h.reports.size(), 1u);
  EXPECT_EQ(h.reports[0].altitude_ft, 12525.0);
  EXPECT_TRUE(h.decoder.Aircraft(0x333333)->altitude_is_gnss);
}

TEST(ModeSPosition, MissingAltitudeIsRefused) {
  Harness h;
  std::uint64_t me = 0;
  enc::PutBits(me, 1, 5, 11);
  enc::PutBits(me, 23, 39, 1234);
  h.Feed(enc::EncodeExtendedSquitter(0x444444, me), kT0);
  EXPECT_EQ(h.Count(ModeSReject::kBadAltitude), 1);
}

// --- Surface position --------------------------------------------------------

TEST(ModeSSurface, RefusedUnlessAllowed) {
  Harness h;
  h.Feed("903a23ff426a4e65f7487a775d17", kT0);
  EXPECT_EQ(h.Count(ModeSReject::kSurfaceRejected), 1);
  EXPECT_TRUE(h.reports.empty());
}

TEST(ModeSSurface, AllowedDecodesAgainstReference) {
  // pyModeS test_cpr: DF18 surface frame at LFBO, reference 43.63, 1.37.
  ModeSConfig config;
  config.allow_surface = true;
  config.reference = LatLon{43.63, 1.37};
  Harness h(config);
  h.Feed("903a23ff426a4e65f7487a775d17", kT0);
  ASSERT_EQ(h.reports.size(), 1u);
  EXPECT_NEAR(h.reports[0].latitude_deg, 43.62646, 1e-3);
  EXPECT_NEAR(h.reports[0].longitude_deg, 1.37476, 1e-3);
  EXPECT_EQ(h.reports[0].on_ground, true);
  EXPECT_FALSE(h.reports[0].altitude_ft.has_value());
}

TEST(ModeSSurface, EncoderRoundTripWithSpeedAndTrack) {
  ModeSConfig config;
  config.allow_surface = true;
  config.reference = LatLon{-33.9, 151.2};
  Harness h(config);
  h.Feed(enc::EncodeSurfacePosition(0x7C0001, -33.94, 151.17, 17.0, 90.0, true), kT0);
  ASSERT_EQ(h.reports.size(), 1u);
  EXPECT_LT(DistanceM({h.reports[0].latitude_deg, h.reports[0].longitude_deg}, {-33.94, 151.17}),
            2.0);  // surface CPR resolution ≈ 1.3 m
  EXPECT_EQ(h.reports[0].ground_speed_kt, 17.0);
  EXPECT_EQ(h.reports[0].track_deg, 90.0);
}

// --- Velocity ----------------------------------------------------------------

TEST(ModeSVelocity, RiddleGroundSpeedExample) {
  Harness h;
  h.Feed("8D485020994409940838175B284F", kT0);
  const ModeSAircraft* a = h.decoder.Aircraft(0x485020);
  ASSERT_NE(a, nullptr);
  EXPECT_NEAR(*a->report.ground_speed_kt, 159.2, 0.1);  // √(9² + 159²); published 159
  EXPECT_NEAR(*a->report.track_deg, 182.88, 0.01);
  EXPECT_EQ(a->report.vertical_rate_fpm, -832.0);
  EXPECT_EQ(a->vertical_rate_is_baro, false);  // GNSS
  EXPECT_EQ(a->gnss_minus_baro_ft, 550.0);
  EXPECT_EQ(a->report.velocity_ns, kT0);
  EXPECT_TRUE(h.reports.empty());  // velocity alone is no new position
}

// Subtypes 3–4, airspeed and heading ([B] §2.2.3.2.6.3–4; ICAO Doc 9871
// §A.2.3.5.3–4 has the same fields): heading status bit 14, heading bits
// 15–24 in 360/1024°, airspeed type bit 25 (1 TAS), airspeed bits 26–35 as
// (field − 1) kt (×4 in subtype 4), then the vertical rate and the GNSS −
// baro difference as in subtypes 1–2.
TEST(ModeSVelocity, RiddleAirspeedExampleGivesHeadingTasAndVerticalRate) {
  // The Riddle's "Airborne velocity" subtype 3 example: heading field 694
  // → 243.984375°, TAS field 376 → 375 kt, VrSrc 1 (baro), down, rate field
  // 37 → (37 − 1) · 64 = 2304 ft/min, difference field 0 (not available).
  Harness h;
  h.Feed(enc::EncodeAirborneVelocity(0xA05F21, 100, 100, 0), kT0 - 1);  // an older ground velocity
  const ModeSAircraft* a = h.Heard("8DA05F219B06B6AF189400CBC33F", kT0, 0xA05F21);
  ASSERT_NE(a, nullptr);
  EXPECT_EQ(h.decoder.counters().rejected_total(), 0);
  EXPECT_EQ(a->heading_deg, 243.984375);
  EXPECT_EQ(a->airspeed_kt, 375.0);
  EXPECT_EQ(a->airspeed_is_true, true);
  EXPECT_EQ(a->airspeed_ns, kT0);
  EXPECT_EQ(a->report.vertical_rate_fpm, -2304.0);
  EXPECT_EQ(a->vertical_rate_is_baro, true);
  EXPECT_FALSE(a->gnss_minus_baro_ft.has_value());
  // An airspeed is no ground velocity: the older one is no longer current,
  // the vertical rate is, from this frame's time.
  EXPECT_FALSE(a->report.ground_speed_kt.has_value());
  EXPECT_FALSE(a->report.track_deg.has_value());
  EXPECT_EQ(a->report.velocity_ns, kT0);
}

TEST(ModeSVelocity, SupersonicAirspeedSubtypeByHand) {
  // Written bit by bit: TC 19, subtype 4; heading status 1, heading field
  // 256 → 90°; IAS (bit 25 = 0), airspeed field 101 → (101 − 1) · 4 = 400
  // kt; VrSrc 0 (GNSS), up, rate field 17 → 1024 ft/min; difference sign 1
  // (GNSS below baro), field 5 → −100 ft. Parity from CRC-24.
  std::uint64_t me = 0;
  enc::PutBits(me, 1, 5, 19);
  enc::PutBits(me, 6, 8, 4);
  enc::PutBits(me, 14, 14, 1);
  enc::PutBits(me, 15, 24, 256);
  enc::PutBits(me, 26, 35, 101);
  enc::PutBits(me, 38, 46, 17);
  enc::PutBits(me, 49, 49, 1);
  enc::PutBits(me, 50, 56, 5);
  const enc::LongFrame frame = enc::EncodeExtendedSquitter(0x3C6DD4, me);
  EXPECT_EQ(enc::Hex(frame), "8D3C6DD49C05000CA04485C649EA");  // computed by hand (Python)
  Harness h;
  h.Feed(frame, kT0);
  const ModeSAircraft* a = h.decoder.Aircraft(0x3C6DD4);
  ASSERT_NE(a, nullptr);
  EXPECT_EQ(a->heading_deg, 90.0);
  EXPECT_EQ(a->airspeed_kt, 400.0);
  EXPECT_EQ(a->airspeed_is_true, false);
  EXPECT_EQ(a->report.vertical_rate_fpm, 1024.0);
  EXPECT_EQ(a->vertical_rate_is_baro, false);
  EXPECT_EQ(a->gnss_minus_baro_ft, -100.0);
  // The difference makes the next barometric position geometric.
  const auto position = enc::EncodeAirbornePosition(0x3C6DD4, 48.35, 11.78, 3000, false);
  ModeSConfig with_reference;
  with_reference.reference = LatLon{48.35, 11.78};
  Harness placed(with_reference);
  placed.Feed(frame, kT0);
  placed.Feed(position, kT0 + 1);
  ASSERT_EQ(placed.reports.size(), 1u);
  EXPECT_EQ(placed.reports[0].gnss_minus_baro_ft, -100.0);
  EXPECT_EQ(placed.reports[0].vertical_rate_fpm, 1024.0);
}

TEST(ModeSVelocity, AirspeedSubtypeWithoutHeadingOrWithNothing) {
  Harness h;
  // Subtype 3, heading status 0, TAS field 251 → 250 kt, rate not
  // available, difference field 9 → +200 ft.
  const ModeSAircraft* a = h.Heard("8D3C6DD49B00009F600009EC20B2", kT0, 0x3C6DD4);
  ASSERT_NE(a, nullptr);
  EXPECT_FALSE(a->heading_deg.has_value());
  EXPECT_EQ(a->airspeed_kt, 250.0);
  EXPECT_FALSE(a->report.vertical_rate_fpm.has_value());
  EXPECT_EQ(a->gnss_minus_baro_ft, 200.0);
  // Subtype 3 with every field "not available": nothing to take.
  h.Feed("8D3C6DD49B0000000000001180C8", kT0 + 1);
  EXPECT_EQ(h.Count(ModeSReject::kNoVelocity), 1);
  EXPECT_EQ(a->airspeed_kt, 250.0);
}

TEST(ModeSVelocity, VerticalRateSignsFromPyModeS) {
  const std::vector<std::pair<std::string, double>> cases = {
      {"8d3461cf9908388930080f948ea1", 64.0},
      {"8d3461cf9908558e100c1071eb67", 128.0},
      {"8d3461cf99085a8f10400f80e6ac", 960.0},
      {"8d394c0f990c4932780838866883", -64.0}};
  for (const auto& [hex, rate] : cases) {
    Harness h;
    h.Feed(hex, kT0);
    const auto f = FromHex(hex);
    const std::uint32_t address = (std::uint32_t{f[1]} << 16) | (f[2] << 8) | f[3];
    EXPECT_EQ(h.decoder.Aircraft(address)->report.vertical_rate_fpm, rate) << hex;
  }
}

TEST(ModeSVelocity, SupersonicTimesFour) {
  Harness h;
  h.Feed(enc::EncodeAirborneVelocity(0x555555, 1200, -400, 0), kT0);
  const ModeSAircraft* a = h.decoder.Aircraft(0x555555);
  EXPECT_NEAR(*a->report.ground_speed_kt, std::hypot(1200.0, 400.0), 1e-9);
  EXPECT_NEAR(*a->report.track_deg, std::atan2(1200.0, -400.0) * 180.0 / M_PI, 1e-9);
}

// --- Operational status ------------------------------------------------------

TEST(ModeSStatus, NicSupplementAndNacpAreStored) {
  Harness h;
  h.Feed(enc::EncodeOperationalStatus(0x666666, 2, 1, 10, 3, 1), kT0);
  const ModeSAircraft* a = h.decoder.Aircraft(0x666666);
  ASSERT_NE(a, nullptr);
  EXPECT_EQ(a->adsb_version, 2);
  EXPECT_EQ(a->nic_supplement_a, 1);
  EXPECT_EQ(a->nac_p, 10);
  EXPECT_EQ(a->sil, 3);
  EXPECT_EQ(a->nic_baro, 1);
}

// NIC and NACp reach the report: NACp from the status, NIC from the
// position's type code and the supplements (A from the status, B from the
// position's bit 8).
TEST(ModeSStatus, NicAndNacpGoIntoTheReport) {
  ModeSConfig config;
  config.reference = LatLon{48.35, 11.78};
  Harness h(config);
  // Before any status (version unknown): no categories.
  h.Feed(enc::EncodeAirbornePosition(0x666666, 48.35, 11.78, 3000, false), kT0);
  ASSERT_EQ(h.reports.size(), 1u);
  EXPECT_FALSE(h.reports[0].nic.has_value());
  EXPECT_FALSE(h.reports[0].nac_p.has_value());
  EXPECT_FALSE(h.reports[0].mlat);
  h.Feed(enc::EncodeOperationalStatus(0x666666, 2, 0, 10, 3, 1), kT0 + 1);
  h.Feed(enc::EncodeAirbornePosition(0x666666, 48.35, 11.78, 3000, true), kT0 + 2);  // TC 11
  ASSERT_EQ(h.reports.size(), 2u);
  EXPECT_EQ(h.reports[1].nac_p, 10);
  EXPECT_EQ(h.reports[1].nic, 8);  // TC 11 with A = 0: Rc < 0.1 NM
  EXPECT_EQ(PositionNic(11, 1, 1), 9);
  EXPECT_EQ(PositionNic(9, 0, 0), 11);
  EXPECT_EQ(PositionNic(20, 0, 0), 11);
  EXPECT_EQ(PositionNic(16, 1, 0), 2);
  EXPECT_EQ(PositionNic(18, 0, 0), 0);
  EXPECT_EQ(PositionNic(7, 1, 0), 9);
  EXPECT_FALSE(PositionNic(19, 0, 0).has_value());
}

// --- DF18 control field ------------------------------------------------------

TEST(ModeSDf18, IcaoControlFieldsOnly) {
  Harness h;
  const std::uint64_t me = 0;
  h.Feed(enc::EncodeIdentification(0x777777, "ABC"), kT0);  // make sure ME is legal
  auto frame_for = [&](int cf) {
    auto id = enc::EncodeIdentification(0x777777, "ABC");
    std::uint64_t m = 0;
    for (int i = 4; i < 11; ++i) m = (m << 8) | id[static_cast<std::size_t>(i)];
    return enc::EncodeExtendedSquitter(0x777777, m + me, 18, cf);
  };
  h.Feed(frame_for(0), kT0);
  h.Feed(frame_for(6), kT0);
  for (int cf : {1, 2, 3, 4, 5, 7}) h.Feed(frame_for(cf), kT0);
  EXPECT_EQ(h.Count(ModeSReject::kNonIcao), 6);
  EXPECT_EQ(h.decoder.counters().decoded, 3);
}

// --- DF4/5/20/21 -------------------------------------------------------------

TEST(ModeSReplies, AltitudeAndIdentityOnlyForKnownAircraft) {
  Harness h;
  const std::uint32_t icao = 0x400940;
  const auto df4 = enc::EncodeSurveillanceReply(4, icao, 0x1030);  // pyModeS: 25000 ft
  h.Feed(df4, kT0);
  EXPECT_EQ(h.Count(ModeSReject::kUnknownAddress), 1);
  h.Feed(enc::EncodeIdentification(icao, "TEST1"), kT0);
  h.Feed(df4, kT0 + 1);
  EXPECT_EQ(h.decoder.Aircraft(icao)->report.altitude_ft, 25000.0);
  h.Feed(enc::EncodeSurveillanceReply(20, icao, enc::EncodeAltitude13(31025)), kT0 + 2);
  EXPECT_EQ(h.decoder.Aircraft(icao)->report.altitude_ft, 31025.0);
  h.Feed(enc::EncodeSurveillanceReply(5, icao, 0x0808), kT0 + 3);  // pyModeS: 1200
  EXPECT_EQ(h.decoder.Aircraft(icao)->squawk, 1200);
  h.Feed(enc::EncodeSurveillanceReply(21, icao, 0x0AA2), kT0 + 4);  // pyModeS: 7500
  EXPECT_EQ(h.decoder.Aircraft(icao)->squawk, 7500);
  EXPECT_TRUE(h.reports.empty());
}

TEST(ModeSReplies, PublishedDf4AndDf5) {
  // pyModeS test_surv: 20001718029FCD → 36000 ft; 2A00516D492B80 → squawk 0356.
  for (const auto& [hex, check] : std::vector<std::pair<std::string, int>>{
           {"20001718029FCD", 36000}, {"2A00516D492B80", 356}}) {
    const auto frame = FromHex(hex);
    const std::uint32_t address = ModeSResidual(frame);
    Harness h;
    h.Feed(enc::EncodeIdentification(address, "KNOWN"), kT0);
    h.Feed(frame, kT0 + 1);
    const ModeSAircraft* a = h.decoder.Aircraft(address);
    if (frame[0] >> 3 == 4) {
      EXPECT_EQ(a->report.altitude_ft, check);
    } else {
      EXPECT_EQ(a->squawk, check);
    }
  }
}

TEST(ModeSReplies, GillhamRoundTrip) {
  for (int feet = -1200; feet <= 126700; feet += 100) {
    EXPECT_EQ(DecodeAltitudeCode13Ft(enc::EncodeGillham13(feet)), feet) << feet;
  }
  EXPECT_FALSE(DecodeAltitudeCode13Ft(0).has_value());
  EXPECT_FALSE(DecodeAltitudeCode13Ft(0x40).has_value());  // M bit: metric
}

TEST(ModeSReplies, IdentityRoundTrip) {
  for (int squawk = 0; squawk <= 7777; ++squawk) {
    if (squawk % 10 > 7 || squawk / 10 % 10 > 7 || squawk / 100 % 10 > 7) continue;
    EXPECT_EQ(DecodeIdentityCode(enc::EncodeIdentity13(squawk)), squawk);
  }
}

// --- Other refusals, expiry --------------------------------------------------

TEST(ModeSDecoder, LengthDfAndTypeCodeRefusals) {
  Harness h;
  const std::vector<std::uint8_t> five(5, 0);
  h.Feed(five, kT0);
  h.Feed(FromHex("5D4CA2D4000000"), kT0);  // DF11
  h.Feed(FromHex("4D4CA2D4000000"), kT0);  // DF9
  h.Feed(FromHex("8D4840D6202CC3"), kT0);  // DF17 in 7 bytes
  std::uint64_t me = 0;
  enc::PutBits(me, 1, 5, 28);  // emergency/priority status
  h.Feed(enc::EncodeExtendedSquitter(0x888888, me), kT0);
  EXPECT_EQ(h.Count(ModeSReject::kLength), 2);
  EXPECT_EQ(h.Count(ModeSReject::kUnusedDf), 1);
  EXPECT_EQ(h.Count(ModeSReject::kUnknownDf), 1);
  EXPECT_EQ(h.Count(ModeSReject::kUnusedTypeCode), 1);
  EXPECT_EQ(h.decoder.counters().frames, 5);
  EXPECT_EQ(h.decoder.counters().rejected_total(), 5);
  EXPECT_STREQ(ModeSRejectName(ModeSReject::kBadCrc), "bad_crc");
  EXPECT_STREQ(ModeSRejectName(ModeSReject::kMlat), "mlat_rejected");
}

TEST(ModeSDecoder, MlatFramesAreMarkedAndOptionallyRefused) {
  Harness h;
  h.Feed(enc::EncodeAirbornePosition(0x999999, 10, 10, 1000, false), kT0, true);
  h.Feed(enc::EncodeAirbornePosition(0x999999, 10, 10, 1000, true), kT0 + 1, true);
  ASSERT_EQ(h.reports.size(), 1u);
  EXPECT_TRUE(h.decoder.Aircraft(0x999999)->position_is_mlat);
  EXPECT_EQ(h.decoder.counters().mlat, 2);
  // The report says so (the tracker makes it a plot of source MLAT), and
  // carries no integrity or accuracy category: they are the aircraft's,
  // not the multilateration server's.
  EXPECT_TRUE(h.reports[0].mlat);
  h.Feed(enc::EncodeOperationalStatus(0x999999, 2, 1, 10, 3, 1), kT0 + 2);
  h.Feed(enc::EncodeAirbornePosition(0x999999, 10, 10, 1000, false), kT0 + 3, true);
  ASSERT_EQ(h.reports.size(), 2u);
  EXPECT_TRUE(h.reports[1].mlat);
  EXPECT_FALSE(h.reports[1].nac_p.has_value());
  EXPECT_FALSE(h.reports[1].nic.has_value());
  // Its own ADS-B next: no longer MLAT, with its categories.
  h.Feed(enc::EncodeAirbornePosition(0x999999, 10, 10, 1000, true), kT0 + 4);
  ASSERT_EQ(h.reports.size(), 3u);
  EXPECT_FALSE(h.reports[2].mlat);
  EXPECT_EQ(h.reports[2].nac_p, 10);
  ModeSConfig no_mlat;
  no_mlat.accept_mlat = false;
  Harness refusing(no_mlat);
  refusing.Feed(enc::EncodeAirbornePosition(0x999999, 10, 10, 1000, false), kT0, true);
  EXPECT_EQ(refusing.Count(ModeSReject::kMlat), 1);
}

TEST(ModeSDecoder, ExpireForgetsSilentAircraft) {
  Harness h;
  h.Feed(enc::EncodeIdentification(0x000001, "OLD"), kT0);
  h.Feed(enc::EncodeIdentification(0x000002, "NEW"), kT0 + 10 * kNsPerSecond);
  h.decoder.Expire(kT0 + 5 * kNsPerSecond);
  EXPECT_EQ(h.decoder.Aircraft(0x000001), nullptr);
  EXPECT_NE(h.decoder.Aircraft(0x000002), nullptr);
}

// --- Round trips through the encoder -----------------------------------------

TEST(ModeSRoundTrip, ManyRandomAircraft) {
  std::mt19937 rng(20240601);
  std::uniform_real_distribution<double> lat_dist(-86.9, 86.9), lon_dist(-180.0, 180.0);
  std::uniform_int_distribution<int> alt_dist(-40, 2000), speed_dist(-600, 600), vr_dist(-100, 100),
      char_dist(0, 36), len_dist(1, 8);
  const std::string charset = "ABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789 ";
  Harness h;
  int nl_mismatches = 0;
  for (int k = 0; k < 5000; ++k) {
    const auto icao = static_cast<std::uint32_t>(0x100000 + k);
    double lat = lat_dist(rng);
    // Every tenth aircraft sits within 100 m of an NL transition latitude.
    if (k % 10 == 0) {
      const int nl = 2 + k / 10 % 58;
      const double t =
          std::acos(std::sqrt((1 - std::cos(M_PI / 30)) / (1 - std::cos(2 * M_PI / nl)))) * 180 /
          M_PI;
      lat = (k % 20 == 0 ? 1 : -1) * (t + (static_cast<int>(rng() % 2001) - 1000) * 1e-6);
    }
    const double lon = lon_dist(rng);
    const double alt = alt_dist(rng) * 25.0;
    std::string callsign;
    for (int n = len_dist(rng); n > 0; --n)
      callsign += charset[static_cast<std::size_t>(char_dist(rng))];
    while (!callsign.empty() && callsign.back() == ' ') callsign.pop_back();
    const int east = speed_dist(rng), north = speed_dist(rng), vr = vr_dist(rng) * 64;
    const bool gnss = k % 3 == 0;
    const auto source = gnss ? enc::AltitudeSource::kGnss : enc::AltitudeSource::kBaro;

    const std::size_t before = h.reports.size();
    const StampNs t = kT0 + k * kNsPerSecond;
    h.Feed(enc::EncodeIdentification(icao, callsign), t);
    h.Feed(enc::EncodeAirborneVelocity(icao, east, north, vr, k % 2 == 0), t);
    h.Feed(enc::EncodeAirbornePosition(icao, lat, lon, alt, k % 2 == 0, source), t);
    h.Feed(enc::EncodeAirbornePosition(icao, lat, lon, alt, k % 2 != 0, source),
           t + kNsPerSecond / 2);
    const ModeSAircraft* a = h.decoder.Aircraft(icao);
    ASSERT_NE(a, nullptr);
    EXPECT_EQ(a->report.callsign, callsign);
    EXPECT_NEAR(*a->report.ground_speed_kt, std::hypot(east, north), 1e-9);
    if (east != 0 || north != 0) {
      double track = std::atan2(east, north) * 180 / M_PI;
      if (track < 0) track += 360;
      EXPECT_NEAR(*a->report.track_deg, track, 1e-9);
    }
    EXPECT_EQ(a->report.vertical_rate_fpm, vr);
    EXPECT_EQ(a->vertical_rate_is_baro, k % 2 == 0);
    if (h.reports.size() == before) {
      // Only a pair straddling an NL transition may fail, and it must say so.
      EXPECT_EQ(h.rejects.back(), ModeSReject::kCprNlMismatch) << lat;
      EXPECT_LT(std::fabs(CprNl(lat + 0.001) - CprNl(lat - 0.001)), 2) << lat;
      EXPECT_NE(CprNl(lat + 0.001), CprNl(lat - 0.001)) << lat;
      ++nl_mismatches;
      continue;
    }
    const AircraftReport& r = h.reports.back();
    EXPECT_LT(DistanceM({r.latitude_deg, r.longitude_deg}, {lat, lon}),
              CprToleranceM(lat, k % 2 != 0))
        << "lat " << lat << " lon " << lon;
    if (std::fabs(lat) < 60) {
      EXPECT_LT(DistanceM({r.latitude_deg, r.longitude_deg}, {lat, lon}), 5.0);
    }
    EXPECT_EQ(r.altitude_ft, alt);
    EXPECT_EQ(a->altitude_is_gnss, gnss);

    // Then a single frame 0.5 s later decodes locally against that position.
    const double lat2 = lat + 0.001, lon2 = lon + 0.001 > 180 ? lon - 359.999 : lon + 0.001;
    h.Feed(enc::EncodeAirbornePosition(icao, lat2, lon2, alt, k % 2 == 0, source),
           t + kNsPerSecond + 20 * kNsPerSecond);  // pair window passed: local decode
    ASSERT_GT(h.reports.size(), before + 1) << lat;
    EXPECT_LT(
        DistanceM({h.reports.back().latitude_deg, h.reports.back().longitude_deg}, {lat2, lon2}),
        CprToleranceM(lat2, k % 2 == 0));
  }
  EXPECT_LT(nl_mismatches, 100);
  EXPECT_EQ(h.Count(ModeSReject::kCprNoPair), 5000);  // the first frame of each pair
}

TEST(ModeSRoundTrip, ReferenceLocalDecodeBothHemispheres) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> offset(-2.0, 2.0);
  for (const LatLon ref : {LatLon{52.0, 4.0}, LatLon{-33.9, 151.2}, LatLon{0.1, -179.9},
                           LatLon{64.1, -21.9}, LatLon{-54.8, -68.3}}) {
    ModeSConfig config;
    config.reference = ref;
    Harness h(config);
    for (int k = 0; k < 200; ++k) {
      const double lat = ref.latitude_deg + offset(rng);
      double lon = ref.longitude_deg + offset(rng);
      if (lon < -180) lon += 360;
      h.Feed(enc::EncodeAirbornePosition(0x200000 + k, lat, lon, 3000, k % 2 == 0), kT0 + k);
      ASSERT_EQ(h.reports.size(), static_cast<std::size_t>(k + 1));
      EXPECT_LT(
          DistanceM({h.reports.back().latitude_deg, h.reports.back().longitude_deg}, {lat, lon}),
          5.0);
    }
  }
}

}  // namespace
}  // namespace wellclear::feeds
