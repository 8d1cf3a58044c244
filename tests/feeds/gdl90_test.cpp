// GDL 90 (560-1058-00 Rev A) as Stratux and portable receivers send it on
// UDP port 4000: framing, FCS, the spec's own examples, round trips through
// the test encoder, and the decoder's counters.
#include "wellclear/feeds/gdl90.hpp"

#include <algorithm>
#include <cmath>
#include <gtest/gtest.h>
#include <random>
#include <string>
#include <vector>

#include "gdl90_encoder.hpp"

namespace wellclear::feeds {
namespace {

namespace enc = gdl90_encoder;
using Bytes = std::vector<std::uint8_t>;

constexpr double kSemicircle = 180.0 / 8388608.0;  // §3.5.1.3 LSB, degrees

Gdl90Message Decoded(const Bytes& frame_with_flags) {
  // ParseGdl90Frame takes what lies between the flags.
  EXPECT_GE(frame_with_flags.size(), 2u);
  EXPECT_EQ(frame_with_flags.front(), kGdl90Flag);
  EXPECT_EQ(frame_with_flags.back(), kGdl90Flag);
  const std::span<const std::uint8_t> inner(frame_with_flags.data() + 1,
                                            frame_with_flags.size() - 2);
  auto r = ParseGdl90Frame(inner);
  if (auto* e = std::get_if<Gdl90Error>(&r)) {
    ADD_FAILURE() << "refused: " << e->message;
    return {};
  }
  return std::get<Gdl90Message>(r);
}

Gdl90Reject Refused(const Bytes& inner) {
  auto r = ParseGdl90Frame(inner);
  if (std::holds_alternative<Gdl90Message>(r)) {
    ADD_FAILURE() << "accepted";
    return Gdl90Reject::kOversize;
  }
  return std::get<Gdl90Error>(r).reason;
}

// The §3.5.2 example: over Salem OR, Table 12's bytes 1–28.
const Bytes kSpecTrafficExample = {0x14, 0x00, 0xAB, 0x45, 0x49, 0x1F, 0xEF, 0x15, 0xA8, 0x89,
                                   0x78, 0x0F, 0x09, 0xA9, 0x07, 0xB0, 0x01, 0x20, 0x01, 0x4E,
                                   0x38, 0x32, 0x35, 0x56, 0x20, 0x20, 0x20, 0x00};

Gdl90Traffic SpecExampleFields() {
  Gdl90Traffic t;
  t.address_type = 0;
  t.address = 052642511;  // §3.5.2 gives it in octal
  t.latitude_deg = 44.90708;
  t.longitude_deg = -122.99488;
  t.pressure_altitude_ft = 5000.0;
  t.track_type = Gdl90TrackType::kTrueTrack;
  t.airborne = true;
  t.nic = 10;
  t.nacp = 9;
  t.horizontal_velocity_kt = 123.0;
  t.vertical_velocity_fpm = 64.0;
  t.track_deg = 45.0;
  t.emitter_category = 1;
  t.callsign = "N825V";
  return t;
}

// A decoder that keeps what it hands out.
struct Harness {
  std::vector<AircraftReport> reports;
  std::vector<std::pair<Gdl90Error, std::int64_t>> rejects;
  Gdl90Decoder decoder{[this](const AircraftReport& r) { reports.push_back(r); },
                       [this](const Gdl90Error& e, std::int64_t n) { rejects.emplace_back(e, n); }};
  void Feed(const Bytes& datagram, StampNs t = 1'000) { decoder.Feed(datagram, t); }
  std::int64_t Rejected(Gdl90Reject r) const {
    return decoder.counters().rejected[static_cast<std::size_t>(r)];
  }
};

Gdl90Traffic Traffic(std::uint32_t address, double lat, double lon) {
  Gdl90Traffic t;
  t.address = address;
  t.latitude_deg = lat;
  t.longitude_deg = lon;
  t.pressure_altitude_ft = 1500.0;
  t.track_type = Gdl90TrackType::kTrueTrack;
  t.track_deg = 90.0;
  t.horizontal_velocity_kt = 80.0;
  t.vertical_velocity_fpm = -128.0;
  t.airborne = true;
  t.nic = 8;
  t.nacp = 9;
  t.callsign = "TEST1";
  return t;
}

// --- §2.2 framing and FCS -------------------------------------------------

TEST(Gdl90Crc, SpecHeartbeatExampleCarriesItsFcsLeastSignificantByteFirst) {
  // Given §2.2.4's heartbeat, flags included.
  const Bytes frame = {0x7E, 0x00, 0x81, 0x41, 0xDB, 0xD0, 0x08, 0x02, 0xB3, 0x8B, 0x7E};
  // Then the FCS of id + data is 0x8BB3, by the table and bit by bit.
  const std::span<const std::uint8_t> message(frame.data() + 1, 7);
  EXPECT_EQ(Gdl90Crc(message), 0x8BB3);
  EXPECT_EQ(enc::Crc(message), 0x8BB3);
  // And the encoder frames the same bytes.
  EXPECT_EQ(enc::Frame(message), frame);
}

TEST(Gdl90Crc, TableAndBitwiseAgreeOnRandomMessages) {
  std::mt19937 rng(7);
  for (int n = 0; n < 200; ++n) {
    Bytes m(1 + rng() % 60);
    for (auto& b : m) b = static_cast<std::uint8_t>(rng());
    ASSERT_EQ(Gdl90Crc(m), enc::Crc(m));
  }
}

TEST(Gdl90Heartbeat, SpecExampleDecodesToItsStatusTimeAndCounts) {
  const Bytes frame = {0x7E, 0x00, 0x81, 0x41, 0xDB, 0xD0, 0x08, 0x02, 0xB3, 0x8B, 0x7E};
  const Gdl90Message m = Decoded(frame);
  ASSERT_EQ(m.id, 0);
  const auto& h = std::get<Gdl90Heartbeat>(m.body);
  EXPECT_TRUE(h.gps_position_valid);  // status 1 = 0x81: bit 7 ...
  EXPECT_TRUE(h.uat_initialized);     // ... and bit 0
  EXPECT_FALSE(h.maintenance_required);
  EXPECT_TRUE(h.csa_requested);                  // status 2 = 0x41: bit 6 ...
  EXPECT_TRUE(h.utc_ok);                         // ... and bit 0; bit 7 (time bit 16) clear
  EXPECT_EQ(h.seconds_since_midnight, 0xD0DBu);  // LS byte first: 14:51:07Z
  EXPECT_EQ(h.uplink_count, 1);                  // 0x08 >> 3
  EXPECT_EQ(h.basic_long_count, 2);
}

TEST(Gdl90Heartbeat, SpecCountExampleAndTimeBit16) {
  // §3.1.4: 4 uplinks and 567 basic/long give bytes 6, 7 = 0x22, 0x37.
  Gdl90Heartbeat h;
  h.uplink_count = 4;
  h.basic_long_count = 567;
  h.seconds_since_midnight = 86399;  // 23:59:59Z needs bit 16
  h.utc_ok = true;
  const Bytes m = enc::HeartbeatMessage(h);
  EXPECT_EQ(m[5], 0x22);
  EXPECT_EQ(m[6], 0x37);
  EXPECT_EQ(m[2] & 0x80, 0x80);
  const auto back = std::get<Gdl90Heartbeat>(Decoded(enc::EncodeHeartbeat(h)).body);
  EXPECT_EQ(back.uplink_count, 4);
  EXPECT_EQ(back.basic_long_count, 567);
  EXPECT_EQ(back.seconds_since_midnight, 86399u);
  EXPECT_TRUE(back.utc_ok);
  EXPECT_FALSE(back.gps_position_valid);
}

TEST(Gdl90Heartbeat, TimeStampIsTheNearestInstantWithThatTimeOfDay) {
  const StampNs day = 20'000LL * 86'400 * kNsPerSecond;  // 2024-10-04 00:00:00Z
  // Received 0.3 s into the second the heartbeat names.
  EXPECT_EQ(Gdl90TimeOfDayToStampNs(53467, day + 53467 * kNsPerSecond + 300'000'000),
            day + 53467 * kNsPerSecond);
  // 23:59:59 received just after midnight is yesterday's; 00:00:00
  // received just before midnight is tomorrow's.
  EXPECT_EQ(Gdl90TimeOfDayToStampNs(86399, day + kNsPerSecond), day - kNsPerSecond);
  EXPECT_EQ(Gdl90TimeOfDayToStampNs(0, day - 500'000'000), day);
}

TEST(Gdl90Framing, FlagAndEscapeInsideAMessageAreStuffedAndRestored) {
  // §2.2.1's examples: id 2 with second byte 0x7E starts "7E 02 7D 5E",
  // id 3 with 0x7D starts "7E 03 7D 5D".
  const Bytes two = enc::Frame(Bytes{0x02, 0x7E});
  EXPECT_EQ(Bytes(two.begin(), two.begin() + 4), (Bytes{0x7E, 0x02, 0x7D, 0x5E}));
  const Bytes three = enc::Frame(Bytes{0x03, 0x7D});
  EXPECT_EQ(Bytes(three.begin(), three.begin() + 4), (Bytes{0x7E, 0x03, 0x7D, 0x5D}));
  // Given a traffic report whose address and position bytes are 0x7E and 0x7D.
  Gdl90Traffic t = Traffic(0x7E7D7E, 0x3F7E7D * kSemicircle, 0x7E7E7D * kSemicircle);
  const Bytes frame = enc::EncodeTrafficReport(t);
  // Then the frame holds no flag but its two ends ...
  EXPECT_EQ(std::count(frame.begin(), frame.end(), kGdl90Flag), 2);
  EXPECT_GT(frame.size(), 30u);  // 28 + FCS + flags, and the escapes
  // ... and decodes to the same fields.
  const auto back = std::get<Gdl90Traffic>(Decoded(frame).body);
  EXPECT_EQ(back.address, 0x7E7D7Eu);
  EXPECT_NEAR(*back.latitude_deg, 0x3F7E7D * kSemicircle, 1e-12);
  EXPECT_NEAR(*back.longitude_deg, 0x7E7E7D * kSemicircle, 1e-12);
}

TEST(Gdl90Framing, BadEscapesShortFramesAndBadFcsAreRefused) {
  Gdl90Heartbeat hb;
  hb.utc_ok = true;
  hb.seconds_since_midnight = 12345;
  Bytes good = enc::HeartbeatMessage(hb);
  const std::uint16_t fcs = enc::Crc(good);
  good.push_back(static_cast<std::uint8_t>(fcs));
  good.push_back(static_cast<std::uint8_t>(fcs >> 8));
  ASSERT_TRUE(std::holds_alternative<Gdl90Message>(ParseGdl90Frame(good)));

  Bytes escape_last = good;
  escape_last.push_back(0x7D);
  EXPECT_EQ(Refused(escape_last), Gdl90Reject::kEscape);
  Bytes escape_other = good;
  escape_other.insert(escape_other.begin() + 1, {0x7D, 0x41});  // 0x41 ^ 0x20 = 0x61
  EXPECT_EQ(Refused(escape_other), Gdl90Reject::kEscape);
  EXPECT_EQ(Refused({}), Gdl90Reject::kTooShort);
  EXPECT_EQ(Refused({0x00, 0x00}), Gdl90Reject::kTooShort);
  EXPECT_EQ(Refused({0x7D, 0x5E, 0x12}), Gdl90Reject::kTooShort);  // 2 bytes unstuffed
  Bytes flipped = good;
  flipped[3] ^= 0x01;
  EXPECT_EQ(Refused(flipped), Gdl90Reject::kCrc);
  Bytes fcs_swapped = good;
  std::swap(fcs_swapped[7], fcs_swapped[8]);  // FCS most significant byte first
  EXPECT_EQ(Refused(fcs_swapped), Gdl90Reject::kCrc);
  EXPECT_EQ(Refused(Bytes(kGdl90MaxFrame + 1, 0x00)), Gdl90Reject::kOversize);
}

TEST(Gdl90Framing, UnknownIdsAndWrongLengthsAreRefusedKnownOthersIgnored) {
  auto frame_inner = [](Bytes message) {
    Bytes f = enc::Frame(message);
    return Bytes(f.begin() + 1, f.end() - 1);
  };
  EXPECT_EQ(Refused(frame_inner({0x05, 0x01, 0x02})), Gdl90Reject::kUnknownId);
  EXPECT_EQ(Refused(frame_inner({0x80})), Gdl90Reject::kUnknownId);  // §2.2.2: MSB is zero
  EXPECT_EQ(Refused(frame_inner({0x00, 0x81, 0x41})), Gdl90Reject::kLength);
  Bytes long_traffic = kSpecTrafficExample;
  long_traffic.push_back(0);
  EXPECT_EQ(Refused(frame_inner(long_traffic)), Gdl90Reject::kLength);
  EXPECT_EQ(Refused(frame_inner({0x0B, 0x00, 0xC8, 0x00})), Gdl90Reject::kLength);
  // Uplink data (id 7, 436 bytes), a Basic report, Stratux's 0xCC heartbeat:
  // valid messages not decoded.
  Bytes uplink(436, 0x55);
  uplink[0] = 7;
  for (const Bytes& m : {uplink, Bytes(22, 30), Bytes{0xCC, 0x06}, Bytes{0x65, 0x00, 0x01}}) {
    auto r = ParseGdl90Frame(frame_inner(m));
    ASSERT_TRUE(std::holds_alternative<Gdl90Message>(r)) << int(m[0]);
    EXPECT_TRUE(std::holds_alternative<std::monostate>(std::get<Gdl90Message>(r).body));
  }
}

// --- §3.5 traffic report fields --------------------------------------------

TEST(Gdl90Traffic, SpecExampleDecodesToItsValues) {
  auto r = DecodeGdl90Message(kSpecTrafficExample);
  ASSERT_TRUE(std::holds_alternative<Gdl90Message>(r));
  const auto& t = std::get<Gdl90Traffic>(std::get<Gdl90Message>(r).body);
  EXPECT_EQ(t.alert_status, 0);
  EXPECT_EQ(t.address_type, 0);  // ADS-B with ICAO address
  EXPECT_EQ(t.address, 052642511u);
  EXPECT_EQ(t.address, 0xAB4549u);
  // The example's bytes truncate toward zero (44.90708° is 2092821.6 LSB,
  // sent as 2092821 = 0x1FEF15), so they are within one LSB, not a half.
  EXPECT_NEAR(*t.latitude_deg, 44.90708, kSemicircle);
  EXPECT_NEAR(*t.longitude_deg, -122.99488, kSemicircle);
  EXPECT_DOUBLE_EQ(*t.latitude_deg, 0x1FEF15 * kSemicircle);
  EXPECT_EQ(t.pressure_altitude_ft, 5000.0);
  EXPECT_TRUE(t.airborne);
  EXPECT_FALSE(t.extrapolated);
  EXPECT_EQ(t.track_type, Gdl90TrackType::kTrueTrack);
  EXPECT_EQ(t.nic, 10);
  EXPECT_EQ(t.nacp, 9);
  EXPECT_EQ(t.horizontal_velocity_kt, 123.0);
  EXPECT_EQ(t.vertical_velocity_fpm, 64.0);
  EXPECT_EQ(t.track_deg, 45.0);
  EXPECT_EQ(t.emitter_category, 1);  // light
  EXPECT_EQ(t.callsign, "N825V");    // "N825V   " with its padding removed
  EXPECT_FALSE(t.callsign_dropped);
  EXPECT_EQ(t.emergency_code, 0);
}

TEST(Gdl90Traffic, EncoderWritesTheSpecExampleBytes) {
  // Given the example's values (position as its bytes hold it: the encoder
  // rounds where the example truncated).
  Gdl90Traffic t = SpecExampleFields();
  t.latitude_deg = 0x1FEF15 * kSemicircle;
  t.longitude_deg = (0xA88978 - 0x1000000) * kSemicircle;
  EXPECT_EQ(enc::ReportMessage(t, 20), kSpecTrafficExample);
  // The stated values round to within one LSB of those bytes.
  const Bytes rounded = enc::ReportMessage(SpecExampleFields(), 20);
  EXPECT_EQ(rounded[7], 0x16);   // 2092821.6 rounds up
  EXPECT_EQ(rounded[10], 0x77);  // -5731976.9 rounds down
}

TEST(Gdl90Traffic, SpecExampleBecomesAnAircraftReport) {
  Harness h;
  h.Feed(enc::Frame(kSpecTrafficExample), 42);
  ASSERT_EQ(h.reports.size(), 1u);
  const AircraftReport& r = h.reports[0];
  EXPECT_EQ(r.icao, "AB4549");
  EXPECT_EQ(r.callsign, "N825V");
  EXPECT_NEAR(r.latitude_deg, 44.90708, kSemicircle);
  EXPECT_NEAR(r.longitude_deg, -122.99488, kSemicircle);
  EXPECT_EQ(r.position_ns, 42);
  EXPECT_EQ(r.altitude_ft, 5000.0);
  EXPECT_EQ(r.ground_speed_kt, 123.0);
  EXPECT_EQ(r.track_deg, 45.0);
  EXPECT_EQ(r.vertical_rate_fpm, 64.0);
  EXPECT_EQ(r.velocity_ns, 42);
  EXPECT_EQ(r.on_ground, false);
}

TEST(Gdl90Traffic, SpecLatitudeLongitudeExamples) {
  // §3.5.1.3's table, both ways.
  const std::vector<std::pair<std::uint32_t, double>> examples = {
      {0x000000, 0.0},          {0x000001, kSemicircle},
      {0xFFFFFF, -kSemicircle}, {0x200000, 45.0},
      {0xE00000, -45.0},        {0x400000, 90.0},
      {0x800000, -180},         {0x7FFFFF, 180 - kSemicircle}};
  for (const auto& [raw, degrees] : examples) {
    EXPECT_EQ(enc::Semicircles(degrees), raw) << degrees;
    Bytes m = kSpecTrafficExample;
    m[8] = static_cast<std::uint8_t>(raw >> 16);  // longitude takes every value
    m[9] = static_cast<std::uint8_t>(raw >> 8);
    m[10] = static_cast<std::uint8_t>(raw);
    const auto t = std::get<Gdl90Traffic>(std::get<Gdl90Message>(DecodeGdl90Message(m)).body);
    EXPECT_DOUBLE_EQ(*t.longitude_deg, degrees) << std::hex << raw;
  }
  EXPECT_EQ(enc::Semicircles(180.0), 0x800000u);  // +180 is -180
}

TEST(Gdl90Traffic, SpecAltitudeAndVerticalVelocityExamples) {
  auto decode = [](unsigned altitude, unsigned vertical) {
    Bytes m = kSpecTrafficExample;
    m[11] = static_cast<std::uint8_t>(altitude >> 4);
    m[12] = static_cast<std::uint8_t>(((altitude & 0xF) << 4) | (m[12] & 0x0F));
    m[15] = static_cast<std::uint8_t>((m[15] & 0xF0) | (vertical >> 8));
    m[16] = static_cast<std::uint8_t>(vertical & 0xFF);
    return std::get<Gdl90Traffic>(std::get<Gdl90Message>(DecodeGdl90Message(m)).body);
  };
  // §3.5.1.4
  EXPECT_EQ(decode(0x000, 0).pressure_altitude_ft, -1000.0);
  EXPECT_EQ(decode(0x028, 0).pressure_altitude_ft, 0.0);
  EXPECT_EQ(decode(0x050, 0).pressure_altitude_ft, 1000.0);
  EXPECT_EQ(decode(0xFFE, 0).pressure_altitude_ft, 101350.0);
  EXPECT_FALSE(decode(0xFFF, 0).pressure_altitude_ft.has_value());
  // §3.5.1.8
  EXPECT_EQ(decode(0x050, 0x000).vertical_velocity_fpm, 0.0);
  EXPECT_EQ(decode(0x050, 0x001).vertical_velocity_fpm, 64.0);
  EXPECT_EQ(decode(0x050, 0xFFF).vertical_velocity_fpm, -64.0);
  EXPECT_EQ(decode(0x050, 0x1FD).vertical_velocity_fpm, 32576.0);
  EXPECT_EQ(decode(0x050, 0x1FE).vertical_velocity_fpm, 32640.0);  // "> 32,576 climb"
  EXPECT_EQ(decode(0x050, 0xE03).vertical_velocity_fpm, -32576.0);
  EXPECT_EQ(decode(0x050, 0xE02).vertical_velocity_fpm, -32640.0);
  EXPECT_FALSE(decode(0x050, 0x800).vertical_velocity_fpm.has_value());
  EXPECT_FALSE(decode(0x050, 0x1FF).vertical_velocity_fpm.has_value());  // unused codes
  EXPECT_FALSE(decode(0x050, 0xE01).vertical_velocity_fpm.has_value());
}

TEST(Gdl90Traffic, UnavailableSpeedTrackAndCallsignCharacters) {
  Gdl90Traffic t = SpecExampleFields();
  t.horizontal_velocity_kt.reset();  // 0xFFF
  t.track_type = Gdl90TrackType::kInvalid;
  t.track_deg.reset();
  const auto back = std::get<Gdl90Traffic>(Decoded(enc::EncodeTrafficReport(t)).body);
  EXPECT_FALSE(back.horizontal_velocity_kt.has_value());
  EXPECT_FALSE(back.track_deg.has_value());
  // A call sign with a byte outside '0'–'9', 'A'–'Z', space ('-' allowed).
  Bytes m = kSpecTrafficExample;
  m[20] = 'a';
  auto bad = std::get<Gdl90Traffic>(std::get<Gdl90Message>(DecodeGdl90Message(m)).body);
  EXPECT_EQ(bad.callsign, "");
  EXPECT_TRUE(bad.callsign_dropped);
  m[20] = '-';
  auto dash = std::get<Gdl90Traffic>(std::get<Gdl90Message>(DecodeGdl90Message(m)).body);
  EXPECT_EQ(dash.callsign, "N-25V");
  std::fill(m.begin() + 19, m.begin() + 27, 0x20);
  EXPECT_EQ(std::get<Gdl90Traffic>(std::get<Gdl90Message>(DecodeGdl90Message(m)).body).callsign,
            "");
}

TEST(Gdl90Traffic, RandomReportsRoundTripWithinEachFieldsResolution) {
  std::mt19937 rng(2026);
  auto uniform = [&](double lo, double hi) {
    return std::uniform_real_distribution<double>(lo, hi)(rng);
  };
  auto pick = [&](int n) { return static_cast<int>(rng() % static_cast<unsigned>(n)); };
  const std::string chars = "0123456789ABCDEFGHIJKLMNOPQRSTUVWXYZ";
  for (int n = 0; n < 2000; ++n) {
    Gdl90Traffic t;
    t.alert_status = pick(2);
    t.address_type = static_cast<std::uint8_t>(pick(6));
    t.address = rng() & 0xFFFFFF;
    t.latitude_deg = uniform(-90.0, 90.0);
    t.longitude_deg = uniform(-180.0, 180.0 - kSemicircle);
    if (pick(10) > 0) t.pressure_altitude_ft = uniform(-1000.0, 101350.0);
    t.track_type = static_cast<Gdl90TrackType>(pick(4));
    t.extrapolated = pick(2) == 1;
    t.airborne = pick(2) == 1;
    t.nic = pick(12);
    t.nacp = pick(12);
    if (pick(10) > 0) t.horizontal_velocity_kt = uniform(0.0, 4094.0);
    if (pick(10) > 0) t.vertical_velocity_fpm = uniform(-32640.0, 32640.0);
    if (t.track_type != Gdl90TrackType::kInvalid) t.track_deg = uniform(0.0, 360.0);
    t.emitter_category = pick(40);
    for (int i = pick(9); i > 0; --i) t.callsign += chars[static_cast<std::size_t>(pick(36))];
    t.emergency_code = pick(7);

    const Gdl90Message m = Decoded(enc::EncodeTrafficReport(t));
    ASSERT_EQ(m.id, 20);
    const auto& b = std::get<Gdl90Traffic>(m.body);
    EXPECT_EQ(b.alert_status, t.alert_status);
    EXPECT_EQ(b.address_type, t.address_type);
    EXPECT_EQ(b.address, t.address);
    ASSERT_TRUE(b.latitude_deg && b.longitude_deg);  // 0,0 has probability ~0
    EXPECT_NEAR(*b.latitude_deg, *t.latitude_deg, kSemicircle / 2 + 1e-12);
    EXPECT_NEAR(*b.longitude_deg, *t.longitude_deg, kSemicircle / 2 + 1e-12);
    ASSERT_EQ(b.pressure_altitude_ft.has_value(), t.pressure_altitude_ft.has_value());
    if (t.pressure_altitude_ft) {
      EXPECT_NEAR(*b.pressure_altitude_ft, *t.pressure_altitude_ft, 12.5);
    }
    EXPECT_EQ(b.track_type, t.track_type);
    EXPECT_EQ(b.extrapolated, t.extrapolated);
    EXPECT_EQ(b.airborne, t.airborne);
    EXPECT_EQ(b.nic, t.nic);
    EXPECT_EQ(b.nacp, t.nacp);
    ASSERT_EQ(b.horizontal_velocity_kt.has_value(), t.horizontal_velocity_kt.has_value());
    if (t.horizontal_velocity_kt) {
      EXPECT_NEAR(*b.horizontal_velocity_kt, *t.horizontal_velocity_kt, 0.5);
    }
    ASSERT_EQ(b.vertical_velocity_fpm.has_value(), t.vertical_velocity_fpm.has_value());
    if (t.vertical_velocity_fpm) {
      EXPECT_NEAR(*b.vertical_velocity_fpm, *t.vertical_velocity_fpm, 32.0);
    }
    ASSERT_EQ(b.track_deg.has_value(), t.track_deg.has_value());
    if (t.track_deg) {
      // Angles: 360° is 0°.
      const double d = std::remainder(*b.track_deg - *t.track_deg, 360.0);
      EXPECT_LE(std::abs(d), 360.0 / 512.0 + 1e-9);
      EXPECT_LT(*b.track_deg, 360.0);
    }
    EXPECT_EQ(b.emitter_category, t.emitter_category);
    EXPECT_EQ(b.callsign, t.callsign.substr(0, 8));
    EXPECT_EQ(b.emergency_code, t.emergency_code);
  }
}

TEST(Gdl90Traffic, EncoderHoldsOutOfRangeValuesAsTheSpecSays) {
  Gdl90Traffic t = SpecExampleFields();
  t.horizontal_velocity_kt = 5000.0;   // §3.5.1.7: holds at 0xFFE
  t.vertical_velocity_fpm = -40000.0;  // §3.5.1.8: holds at -32640 (0xE02)
  t.pressure_altitude_ft = 120000.0;   // §3.5.1.4: 0xFFE is the highest valid code
  const auto b = std::get<Gdl90Traffic>(Decoded(enc::EncodeTrafficReport(t)).body);
  EXPECT_EQ(b.horizontal_velocity_kt, 4094.0);
  EXPECT_EQ(b.vertical_velocity_fpm, -32640.0);
  EXPECT_EQ(b.pressure_altitude_ft, 101350.0);
}

TEST(Gdl90Traffic, LatitudeBeyondNinetyIsRefused) {
  Bytes m = kSpecTrafficExample;
  m[5] = 0x40;  // 0x400001: 90° + LSB
  m[6] = 0x00;
  m[7] = 0x01;
  auto r = DecodeGdl90Message(m);
  ASSERT_TRUE(std::holds_alternative<Gdl90Error>(r));
  EXPECT_EQ(std::get<Gdl90Error>(r).reason, Gdl90Reject::kPosition);
  EXPECT_NE(std::get<Gdl90Error>(r).message.find("0x400001"), std::string::npos);
}

// --- §3.8 ownship geometric altitude ---------------------------------------

TEST(Gdl90GeoAltitude, SpecExamples) {
  auto decode = [](Bytes m) {
    return std::get<Gdl90GeoAltitude>(std::get<Gdl90Message>(DecodeGdl90Message(m)).body);
  };
  EXPECT_EQ(decode({0x0B, 0xFF, 0x38, 0x00, 0x0A}).altitude_ft, -1000.0);
  EXPECT_EQ(decode({0x0B, 0x00, 0x00, 0x00, 0x0A}).altitude_ft, 0.0);
  EXPECT_EQ(decode({0x0B, 0x00, 0xC8, 0x00, 0x0A}).altitude_ft, 1000.0);
  const auto none = decode({0x0B, 0, 0, 0xFF, 0xFF});  // warning, VFOM not available
  EXPECT_TRUE(none.vertical_warning);
  EXPECT_FALSE(none.vfom_m.has_value());
  const auto big = decode({0x0B, 0, 0, 0x7F, 0xFE});  // VFOM >= 32766 m
  EXPECT_FALSE(big.vertical_warning);
  EXPECT_EQ(big.vfom_m, 32766.0);
  EXPECT_EQ(decode({0x0B, 0, 0, 0x00, 0x0A}).vfom_m, 10.0);
  const auto warn = decode({0x0B, 0, 0, 0x80, 0x32});
  EXPECT_TRUE(warn.vertical_warning);
  EXPECT_EQ(warn.vfom_m, 50.0);
  // And the encoder writes those bytes.
  Gdl90GeoAltitude g;
  g.altitude_ft = -1000.0;
  g.vertical_warning = true;
  g.vfom_m = 50.0;
  EXPECT_EQ(enc::GeoAltitudeMessage(g), (Bytes{0x0B, 0xFF, 0x38, 0x80, 0x32}));
}

// --- the decoder -------------------------------------------------------------

TEST(Gdl90Decoder, SeveralMessagesInOneDatagramWithDoubleOrSharedFlags) {
  // Given what a receiver sends each second: heartbeat, ownship, geo
  // altitude, then traffic (§2.3), back to back with two flags between.
  Gdl90Heartbeat hb;
  hb.gps_position_valid = true;
  hb.utc_ok = true;
  hb.seconds_since_midnight = 3600;
  Gdl90Traffic own = Traffic(0xA00001, 45.0, -122.0);
  Gdl90GeoAltitude geo;
  geo.altitude_ft = 1650.0;
  geo.vfom_m = 10.0;
  const Bytes datagram = enc::Concat({enc::EncodeHeartbeat(hb), enc::EncodeOwnshipReport(own),
                                      enc::EncodeGeoAltitude(geo),
                                      enc::EncodeTrafficReport(Traffic(0xA00002, 45.01, -122.0)),
                                      enc::EncodeTrafficReport(Traffic(0xA00003, 45.02, -122.0))});
  Harness h;
  h.Feed(datagram, 7'000);
  // Then the traffic is reported, the ownship is not but is remembered.
  ASSERT_EQ(h.reports.size(), 2u);
  EXPECT_EQ(h.reports[0].icao, "A00002");
  EXPECT_EQ(h.reports[1].icao, "A00003");
  EXPECT_TRUE(h.rejects.empty());
  ASSERT_TRUE(h.decoder.heartbeat().has_value());
  EXPECT_TRUE(h.decoder.heartbeat()->gps_position_valid);
  EXPECT_EQ(h.decoder.heartbeat()->seconds_since_midnight, 3600u);
  EXPECT_EQ(h.decoder.heartbeat_ns(), 7'000);
  ASSERT_TRUE(h.decoder.ownship().has_value());
  EXPECT_EQ(h.decoder.ownship()->address, 0xA00001u);
  EXPECT_NEAR(*h.decoder.ownship()->latitude_deg, 45.0, 1e-9);
  EXPECT_EQ(h.decoder.ownship_ns(), 7'000);
  ASSERT_TRUE(h.decoder.ownship_geo_altitude().has_value());
  EXPECT_EQ(h.decoder.ownship_geo_altitude()->altitude_ft, 1650.0);
  const Gdl90Counters& c = h.decoder.counters();
  EXPECT_EQ(c.datagrams, 1);
  EXPECT_EQ(c.frames, 5);
  EXPECT_EQ(c.messages, 5);
  EXPECT_EQ(c.heartbeats, 1);
  EXPECT_EQ(c.ownship_reports, 1);
  EXPECT_EQ(c.geo_altitudes, 1);
  EXPECT_EQ(c.traffic_reports, 2);
  EXPECT_EQ(c.reports, 2);
  EXPECT_EQ(c.rejected_total(), 0);

  // One shared flag between messages works as well.
  Bytes shared = enc::EncodeTrafficReport(Traffic(0xA00004, 45.0, -121.0));
  Bytes second = enc::EncodeTrafficReport(Traffic(0xA00005, 45.0, -121.0));
  shared.insert(shared.end(), second.begin() + 1, second.end());
  h.Feed(shared);
  EXPECT_EQ(h.reports.size(), 4u);
  EXPECT_EQ(h.decoder.counters().rejected_total(), 0);
}

TEST(Gdl90Decoder, CrcAndStuffingErrorsAreCountedAndHandedOutTheStreamGoesOn) {
  Harness h;
  Bytes bad_crc = enc::EncodeTrafficReport(Traffic(0xA00002, 45.01, -122.0));
  bad_crc[10] ^= 0x04;
  const Bytes bad_escape = {0x7E, 0x14, 0x7D, 0x33, 0x01, 0x02, 0x03, 0x7E};
  const Bytes good = enc::EncodeTrafficReport(Traffic(0xA00003, 45.02, -122.0));
  h.Feed(enc::Concat({bad_crc, bad_escape, bad_crc, good}));
  EXPECT_EQ(h.reports.size(), 1u);
  EXPECT_EQ(h.Rejected(Gdl90Reject::kCrc), 2);
  EXPECT_EQ(h.Rejected(Gdl90Reject::kEscape), 1);
  ASSERT_EQ(h.rejects.size(), 3u);
  EXPECT_EQ(h.rejects[0].first.reason, Gdl90Reject::kCrc);
  EXPECT_EQ(h.rejects[0].second, 1);
  EXPECT_EQ(h.rejects[2].second, 2);  // the second CRC error: that reason's count
  EXPECT_NE(h.rejects[0].first.message.find("message id 20"), std::string::npos);
  EXPECT_EQ(h.decoder.counters().frames, 4);
  EXPECT_EQ(h.decoder.counters().messages, 1);
}

TEST(Gdl90Decoder, GarbageBeforeTheFirstFlagIsSkippedBetweenFlagsRefused) {
  Harness h;
  const Bytes good = enc::EncodeTrafficReport(Traffic(0xA00003, 45.02, -122.0));
  Bytes datagram = {'h', 'e', 'l', 'l', 'o'};  // before any flag: not a frame
  datagram.insert(datagram.end(), good.begin(), good.end());
  datagram.insert(datagram.end(), {0x01, 0x02, 0x03, 0x04, 0x05, 0x06, 0x07, 0x7E});
  datagram.insert(datagram.end(), {0x42, 0x7E});
  datagram.insert(datagram.end(), good.begin(), good.end());
  h.Feed(datagram);
  EXPECT_EQ(h.reports.size(), 2u);
  EXPECT_EQ(h.decoder.counters().skipped_bytes, 5);
  EXPECT_EQ(h.Rejected(Gdl90Reject::kCrc), 1);       // the 7 bytes
  EXPECT_EQ(h.Rejected(Gdl90Reject::kTooShort), 1);  // the 1 byte
}

TEST(Gdl90Decoder, AMessageSplitAcrossDatagramsIsPutBackTogether) {
  Harness h;
  const Bytes frame = enc::EncodeTrafficReport(Traffic(0xA00003, 45.02, -122.0));
  for (std::size_t cut = 1; cut < frame.size(); ++cut) {
    h.Feed(Bytes(frame.begin(), frame.begin() + static_cast<long>(cut)));
    h.Feed(Bytes(frame.begin() + static_cast<long>(cut), frame.end()));
  }
  EXPECT_EQ(h.reports.size(), frame.size() - 1);
  EXPECT_EQ(h.decoder.counters().rejected_total(), 0);
}

TEST(Gdl90Decoder, ATruncatedMessageIsRefusedAndTheNextDatagramDecodes) {
  Harness h;
  const Bytes frame = enc::EncodeTrafficReport(Traffic(0xA00003, 45.02, -122.0));
  // A datagram cut short after 15 bytes, then a whole one.
  h.Feed(Bytes(frame.begin(), frame.begin() + 15));
  EXPECT_TRUE(h.rejects.empty());  // still open: it may go on
  h.Feed(frame);
  EXPECT_EQ(h.reports.size(), 1u);
  EXPECT_EQ(h.Rejected(Gdl90Reject::kCrc), 1);  // closed by the next flag
  // A truncated message inside a datagram (its end flag present).
  Bytes cut(frame.begin(), frame.begin() + 20);
  cut.push_back(kGdl90Flag);
  h.Feed(cut);
  EXPECT_EQ(h.decoder.counters().rejected_total(), 2);
  // After Restart a partial frame is forgotten, not glued to the next.
  h.Feed(Bytes(frame.begin(), frame.begin() + 15));
  h.decoder.Restart();
  h.Feed(frame);
  EXPECT_EQ(h.reports.size(), 2u);
  EXPECT_EQ(h.decoder.counters().rejected_total(), 2);
}

TEST(Gdl90Decoder, AnEndlessFrameIsReportedOnceAndNotBuffered) {
  Harness h;
  h.Feed(Bytes{kGdl90Flag});
  const Bytes chunk(64 * 1024, 0x55);
  for (int i = 0; i < 160; ++i) h.Feed(chunk);  // 10 MB without a flag
  h.Feed(enc::EncodeTrafficReport(Traffic(0xA00003, 45.02, -122.0)));
  EXPECT_EQ(h.Rejected(Gdl90Reject::kOversize), 1);
  EXPECT_EQ(h.reports.size(), 1u);
}

TEST(Gdl90Decoder, NoPositionAndTheOwnshipsShadowAreNotTraffic) {
  Harness h;
  Gdl90Traffic no_fix = Traffic(0xA00002, 0.0, 0.0);
  no_fix.latitude_deg.reset();  // sent as 0, 0 (§3.5.1.3)
  no_fix.longitude_deg.reset();
  Gdl90Traffic own = Traffic(0xA00001, 45.0, -122.0);
  Gdl90Traffic shadow = Traffic(0xA00001, 45.0, -122.0);
  shadow.address_type = static_cast<std::uint8_t>(Gdl90AddressType::kTisbIcao);
  h.Feed(enc::Concat({enc::EncodeTrafficReport(no_fix), enc::EncodeOwnshipReport(own),
                      enc::EncodeTrafficReport(shadow)}));
  EXPECT_TRUE(h.reports.empty());
  EXPECT_EQ(h.Rejected(Gdl90Reject::kNoPosition), 1);
  EXPECT_EQ(h.Rejected(Gdl90Reject::kOwnshipShadow), 1);
  // An ownship without a fix is kept, without a position.
  Gdl90Traffic own_no_fix = own;
  own_no_fix.latitude_deg.reset();
  own_no_fix.longitude_deg.reset();
  h.Feed(enc::EncodeOwnshipReport(own_no_fix));
  ASSERT_TRUE(h.decoder.ownship().has_value());
  EXPECT_FALSE(h.decoder.ownship()->latitude_deg.has_value());
  EXPECT_EQ(h.decoder.counters().ownship_reports, 2);
}

TEST(Gdl90Decoder, AddressTypesGiveIcaoHexOrATildeId) {
  EXPECT_EQ(Gdl90TargetId(0, 0xAB4549), "AB4549");   // ADS-B, ICAO
  EXPECT_EQ(Gdl90TargetId(2, 0x00ab45), "00AB45");   // TIS-B, ICAO
  EXPECT_EQ(Gdl90TargetId(1, 0xF00000), "~F00000");  // self-assigned
  EXPECT_EQ(Gdl90TargetId(3, 0x123456), "~123456");  // TIS-B track file
  EXPECT_EQ(Gdl90TargetId(6, 0x123456), "~123456");  // reserved (Stratux: ADS-R)
  Harness h;
  Gdl90Traffic t = Traffic(0x3C6DD4, 50.0, 8.0);
  t.address_type = static_cast<std::uint8_t>(Gdl90AddressType::kAdsbSelfAssigned);
  h.Feed(enc::EncodeTrafficReport(t));
  ASSERT_EQ(h.reports.size(), 1u);
  EXPECT_EQ(h.reports[0].icao, "~3C6DD4");
}

TEST(Gdl90Decoder, VelocityNeedsASpeedAndATrueDirection) {
  auto report = [](Gdl90Traffic t) { return ToAircraftReport(t, 5); };
  const Gdl90Traffic base = Traffic(0xA00003, 45.02, -122.0);
  const AircraftReport track = report(base);
  EXPECT_EQ(track.ground_speed_kt, 80.0);
  EXPECT_EQ(track.track_deg, 90.0);
  EXPECT_EQ(track.vertical_rate_fpm, -128.0);
  EXPECT_EQ(track.velocity_ns, 5);
  EXPECT_EQ(track.altitude_ft, 1500.0);
  Gdl90Traffic heading = base;
  heading.track_type = Gdl90TrackType::kTrueHeading;
  EXPECT_EQ(report(heading).track_deg, 90.0);
  Gdl90Traffic magnetic = base;
  magnetic.track_type = Gdl90TrackType::kMagneticHeading;
  EXPECT_FALSE(report(magnetic).ground_speed_kt.has_value());
  EXPECT_EQ(report(magnetic).velocity_ns, 0);
  Gdl90Traffic no_speed = base;
  no_speed.horizontal_velocity_kt.reset();
  EXPECT_FALSE(report(no_speed).track_deg.has_value());
  Gdl90Traffic no_climb = base;
  no_climb.vertical_velocity_fpm.reset();
  EXPECT_FALSE(report(no_climb).vertical_rate_fpm.has_value());
  EXPECT_EQ(report(no_climb).ground_speed_kt, 80.0);
  Gdl90Traffic ground = base;
  ground.airborne = false;
  ground.pressure_altitude_ft.reset();
  EXPECT_EQ(report(ground).on_ground, true);
  EXPECT_FALSE(report(ground).altitude_ft.has_value());
}

// §3.5.1.6: NIC and NACp ("i", "a") reach the report, whose NACp gives the
// tracker's σ as every ADS-B feed's does.
TEST(Gdl90Decoder, NicAndNacpGoIntoTheReport) {
  Gdl90Traffic t = Traffic(0xA00004, 45.02, -122.0);
  t.nic = 8;
  t.nacp = 9;
  Harness h;
  h.Feed(enc::EncodeTrafficReport(t));
  ASSERT_EQ(h.reports.size(), 1u);
  EXPECT_EQ(h.reports[0].nic, 8);
  EXPECT_EQ(h.reports[0].nac_p, 9);
  EXPECT_FALSE(h.reports[0].mlat);
}

TEST(Gdl90Decoder, IgnoredAndRefusedIdsAndDroppedCallsignsAreCounted) {
  Harness h;
  Bytes bad_callsign = kSpecTrafficExample;
  bad_callsign[19] = 0x14;  // a control character in place of a space
  h.Feed(enc::Concat(
      {enc::Frame(Bytes{0xCC, 0x06}), enc::Frame(Bytes{0x05, 0x00}), enc::Frame(bad_callsign)}));
  const Gdl90Counters& c = h.decoder.counters();
  EXPECT_EQ(c.ignored, 1);
  EXPECT_EQ(h.Rejected(Gdl90Reject::kUnknownId), 1);
  EXPECT_EQ(c.callsigns_dropped, 1);
  ASSERT_EQ(h.reports.size(), 1u);  // the position still counts
  EXPECT_EQ(h.reports[0].callsign, "");
}

TEST(Gdl90Decoder, StringViewFeedAndRejectNames) {
  Harness h;
  h.decoder.Feed(enc::AsChars(enc::Frame(kSpecTrafficExample)), 9);
  EXPECT_EQ(h.reports.size(), 1u);
  EXPECT_STREQ(Gdl90RejectName(Gdl90Reject::kCrc), "crc");
  EXPECT_STREQ(Gdl90RejectName(Gdl90Reject::kOwnshipShadow), "ownship_shadow");
  for (int r = 0; r < kGdl90RejectCount; ++r) {
    EXPECT_STRNE(Gdl90RejectName(static_cast<Gdl90Reject>(r)), "unknown");
  }
}

}  // namespace
}  // namespace wellclear::feeds
