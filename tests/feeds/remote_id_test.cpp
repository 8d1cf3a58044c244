// Broadcast Remote ID (ASTM F3411-22a / ASD-STAN prEN 4709-002, "Open Drone
// ID"): each field's coding against the reference implementation
// opendroneid-core-c (commit beb5639; its opendroneid.h / opendroneid.c
// rules and its tests' vectors), message packs, our UDP framing, the
// per-drone decoder, and a drone flying a known path.
#include "wellclear/feeds/remote_id.hpp"

#include <chrono>
#include <cmath>
#include <gtest/gtest.h>
#include <numbers>
#include <random>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

namespace wellclear::feeds {
namespace {

using Bytes = std::vector<std::uint8_t>;

Bytes B(const RemoteIdMessageBytes& m) { return Bytes(m.begin(), m.end()); }

Bytes WithText(std::initializer_list<std::uint8_t> head, const std::string& text,
               std::size_t total) {
  Bytes m(head);
  m.insert(m.end(), text.begin(), text.end());
  m.resize(total, 0x00);
  return m;
}

// --- Reference vectors ------------------------------------------------------
//
// opendroneid-core-c test/test_inout.c, test_InOut(): its inputs, and the
// bytes that program prints under "Encoded Data" (the test prints rather than
// asserts them; they were taken by building and running it at beb5639).
const Bytes kInOutBasicId = WithText({0x02, 0x22}, "12345678901234567890", 25);
const Bytes kInOutLocation = {0x12, 0x26, 0x24, 0x16, 0x0a, 0x42, 0xbf, 0x24, 0x1b,
                              0x6e, 0xd1, 0xb4, 0xb6, 0x98, 0x08, 0xac, 0x08, 0x70,
                              0x08, 0x6b, 0x53, 0x15, 0x0e, 0x02, 0x00};
const Bytes kInOutAuth0 =
    WithText({0x22, 0x10, 0x01, 0x28, 0x00, 0x3f, 0xab, 0x01}, "12345678901234567", 25);
const Bytes kInOutAuth1 = WithText({0x22, 0x11}, "12345678901234567890123", 25);
const Bytes kInOutSelfId = WithText({0x32, 0x00}, "DronesRUS: Real Estate", 25);
const Bytes kInOutSystem = {0x42, 0x04, 0xa6, 0xbf, 0x24, 0x1b, 0xd2, 0xd1, 0xb4,
                            0xb6, 0x23, 0x00, 0x07, 0x31, 0x09, 0x23, 0x08, 0x24,
                            0xf9, 0x07, 0x00, 0x3f, 0xab, 0x01, 0x00};
const Bytes kInOutOperatorId = WithText({0x52, 0x00}, "98765432100123456789", 25);

RemoteIdLocation InOutLocation() {
  RemoteIdLocation l;
  l.status = RemoteIdStatus::kAirborne;
  l.direction_deg = 215.7;
  l.speed_mps = 5.4;
  l.vertical_speed_mps = 5.25;
  l.latitude_deg = 45.539309;
  l.longitude_deg = -122.966389;
  l.pressure_altitude_m = 100;
  l.geodetic_altitude_m = 110;
  l.height_type = RemoteIdHeightType::kAboveGround;
  l.height_m = 80;
  l.horizontal_accuracy = RemoteIdHorizontalAccuracyFor(2.5);  // createEnumHorizontalAccuracy(2.5f)
  l.vertical_accuracy = RemoteIdVerticalAccuracyFor(0.5);
  l.baro_accuracy = RemoteIdVerticalAccuracyFor(1.5);
  l.speed_accuracy = RemoteIdSpeedAccuracyFor(0.5);
  l.timestamp_accuracy = RemoteIdTimestampAccuracyFor(0.2);
  l.timestamp_s = 360.52;
  return l;
}

RemoteIdSystem InOutSystem() {
  RemoteIdSystem s;
  s.operator_location_type = RemoteIdOperatorLocationType::kTakeoff;
  s.classification_type = RemoteIdClassificationType::kEu;
  s.operator_latitude_deg = 45.539309 + 0.00001;
  s.operator_longitude_deg = -122.966389 + 0.00001;
  s.area_count = 35;
  s.area_radius_m = 75;
  s.area_ceiling_m = 176.9;
  s.area_floor_m = 41.7;
  s.category_eu = 2;  // ODID_CATEGORY_EU_SPECIFIC
  s.class_eu = 4;     // ODID_CLASS_EU_CLASS_3
  s.operator_altitude_m = 20.5;
  s.timestamp_s = 28000000;
  return s;
}

template <typename T>
T DecodedAs(const Bytes& m) {
  auto r = DecodeRemoteIdMessage(m);
  if (auto* e = std::get_if<RemoteIdError>(&r)) {
    ADD_FAILURE() << "refused: " << e->message;
    return {};
  }
  const auto* body = std::get_if<T>(&std::get<RemoteIdMessage>(r).body);
  if (body == nullptr) {
    ADD_FAILURE() << "another message type";
    return {};
  }
  return *body;
}

RemoteIdReject Refused(const Bytes& m) {
  auto r = DecodeRemoteIdMessage(m);
  if (std::holds_alternative<RemoteIdMessage>(r)) {
    ADD_FAILURE() << "accepted";
    return RemoteIdReject::kDroneLimit;
  }
  return std::get<RemoteIdError>(r).reason;
}

std::vector<std::string> Dropped(const Bytes& m) {
  auto r = DecodeRemoteIdMessage(m);
  if (auto* e = std::get_if<RemoteIdError>(&r)) {
    ADD_FAILURE() << "refused: " << e->message;
    return {};
  }
  return std::get<RemoteIdMessage>(r).dropped_fields;
}

RemoteIdLocation Located(double lat, double lon) {
  RemoteIdLocation l;
  l.status = RemoteIdStatus::kAirborne;
  l.latitude_deg = lat;
  l.longitude_deg = lon;
  return l;
}

TEST(RemoteIdReference, TestInOutMessagesEncodeToTheReferenceBytes) {
  RemoteIdBasicId b;
  b.id_type = RemoteIdIdType::kCaaRegistration;
  b.ua_type = RemoteIdUaType::kHelicopterOrMultirotor;
  b.uas_id = "12345678901234567890";
  EXPECT_EQ(B(EncodeRemoteId(b)), kInOutBasicId);
  EXPECT_EQ(B(EncodeRemoteId(InOutLocation())), kInOutLocation);
  EXPECT_EQ(B(EncodeRemoteId(RemoteIdSelfId{0, "DronesRUS: Real Estate"})), kInOutSelfId);
  EXPECT_EQ(B(EncodeRemoteId(InOutSystem())), kInOutSystem);
  EXPECT_EQ(B(EncodeRemoteId(RemoteIdOperatorId{0, "98765432100123456789"})), kInOutOperatorId);
}

TEST(RemoteIdReference, TestInOutLocationDecodesToTheReferenceValues) {
  // What test_InOut's decodeLocationMessage prints for these bytes.
  const auto l = DecodedAs<RemoteIdLocation>(kInOutLocation);
  EXPECT_EQ(l.status, RemoteIdStatus::kAirborne);
  EXPECT_EQ(l.direction_deg, 216.0);     // 215.7 rounded: byte 36 + 180 (E/W bit)
  EXPECT_EQ(l.speed_mps, 5.5);           // 22 × 0.25
  EXPECT_EQ(l.vertical_speed_mps, 5.0);  // (int)(5.25 / 0.5) = 10, truncated
  EXPECT_DOUBLE_EQ(*l.latitude_deg, 45.539309);
  EXPECT_DOUBLE_EQ(*l.longitude_deg, -122.966389);
  EXPECT_EQ(l.pressure_altitude_m, 100.0);
  EXPECT_EQ(l.geodetic_altitude_m, 110.0);
  EXPECT_EQ(l.height_type, RemoteIdHeightType::kAboveGround);
  EXPECT_EQ(l.height_m, 80.0);
  EXPECT_EQ(l.horizontal_accuracy, RemoteIdHorizontalAccuracy::k3M);  // 11
  EXPECT_EQ(l.vertical_accuracy, RemoteIdVerticalAccuracy::k1M);      // 6
  EXPECT_EQ(l.baro_accuracy, RemoteIdVerticalAccuracy::k3M);          // 5
  EXPECT_EQ(l.speed_accuracy, RemoteIdSpeedAccuracy::k1Mps);          // 3
  EXPECT_EQ(l.timestamp_s, 360.5);                                    // roundf(3605.2)
  EXPECT_EQ(l.timestamp_accuracy, 2);                                 // 0.2 s
}

TEST(RemoteIdReference, TestInOutOtherMessagesDecodeToTheirInputs) {
  const auto b = DecodedAs<RemoteIdBasicId>(kInOutBasicId);
  EXPECT_EQ(b.id_type, RemoteIdIdType::kCaaRegistration);
  EXPECT_EQ(b.ua_type, RemoteIdUaType::kHelicopterOrMultirotor);
  EXPECT_EQ(b.uas_id, "12345678901234567890");  // all 20 bytes, no NUL
  const auto s = DecodedAs<RemoteIdSystem>(kInOutSystem);
  EXPECT_EQ(s.operator_location_type, RemoteIdOperatorLocationType::kTakeoff);
  EXPECT_EQ(s.classification_type, RemoteIdClassificationType::kEu);
  EXPECT_DOUBLE_EQ(*s.operator_latitude_deg, 45.539319);
  EXPECT_DOUBLE_EQ(*s.operator_longitude_deg, -122.966379);
  EXPECT_EQ(s.area_count, 35);
  EXPECT_EQ(s.area_radius_m, 70);      // 75 / 10 = 7 (integer division), × 10
  EXPECT_EQ(s.area_ceiling_m, 176.5);  // (int)(1176.9 / 0.5) = 2353 → 176.5
  EXPECT_EQ(s.area_floor_m, 41.5);     // 2083 → 41.5
  EXPECT_EQ(s.category_eu, 2);
  EXPECT_EQ(s.class_eu, 4);
  EXPECT_EQ(s.operator_altitude_m, 20.5);
  EXPECT_EQ(s.timestamp_s, 28000000u);
  EXPECT_EQ(DecodedAs<RemoteIdSelfId>(kInOutSelfId).description, "DronesRUS: Real Estate");
  EXPECT_EQ(DecodedAs<RemoteIdOperatorId>(kInOutOperatorId).operator_id, "98765432100123456789");
  // Authentication pages are not decoded, but they are valid messages.
  for (const Bytes& auth : {kInOutAuth0, kInOutAuth1}) {
    auto r = DecodeRemoteIdMessage(auth);
    ASSERT_TRUE(std::holds_alternative<RemoteIdMessage>(r));
    EXPECT_EQ(std::get<RemoteIdMessage>(r).type, RemoteIdMessageType::kAuthentication);
    EXPECT_TRUE(std::holds_alternative<std::monostate>(std::get<RemoteIdMessage>(r).body));
  }
}

TEST(RemoteIdReference, BeaconTestPackHeaderBasicIdAndLocationFlags) {
  // opendroneid-core-c test/unit_odid_wifi_beacon.cpp, TEST(ODID,
  // beacon_transport_build_frame): a pack of Basic ID {hybrid lift, serial
  // number, "USS-Enterprise"}, Location {airborne, direction 0.25°, speed 62
  // m/s, vertical 62 m/s} and System {timestamp 0x12345678}; its
  // expectedBuffer from index 68 (the pack) holds these bytes.
  RemoteIdBasicId b;
  b.id_type = RemoteIdIdType::kSerialNumber;
  b.ua_type = RemoteIdUaType::kHybridLift;
  b.uas_id = "USS-Enterprise";
  RemoteIdLocation l;  // the test's other fields are 0, as a C initializer leaves them
  l.status = RemoteIdStatus::kAirborne;
  l.direction_deg = 0.25;
  l.speed_mps = 62.0;
  l.vertical_speed_mps = 62.0;
  RemoteIdSystem s;
  s.timestamp_s = 0x12345678;
  const std::vector<RemoteIdMessageBytes> messages = {EncodeRemoteId(b), EncodeRemoteId(l),
                                                      EncodeRemoteId(s)};
  const Bytes pack = EncodeRemoteIdPack(messages);
  Bytes expected = {0xf2, 0x19, 0x03};
  const Bytes basic_id = WithText({0x02, 0x14}, "USS-Enterprise", 25);
  expected.insert(expected.end(), basic_id.begin(), basic_id.end());
  expected.insert(expected.end(), {0x12, 0x20});
  ASSERT_EQ(pack.size(), 3u + 3 * 25);
  EXPECT_EQ(Bytes(pack.begin(), pack.begin() + static_cast<long>(expected.size())), expected);
}

// --- Location fields, one by one ------------------------------------------

TEST(RemoteIdLocationField, DirectionIsWholeDegreesWithAnEastWestBit) {
  struct Case {
    std::optional<double> deg;
    std::uint8_t byte;
    int east_west;
    std::optional<double> back;
  };
  const std::vector<Case> cases = {
      {0.0, 0, 0, 0.0},       {179.0, 179, 0, 179.0},
      {179.4, 179, 0, 179.0}, {179.5, 0, 1, 180.0},  // roundf: half away from zero
      {180.0, 0, 1, 180.0},   {359.0, 179, 1, 359.0},
      {359.5, 0, 0, 0.0},  // 360 is sent as 0
      {360.0, 0, 0, 0.0},     {-90.0, 90, 1, 270.0},
      {450.0, 90, 0, 90.0},   {std::nullopt, 181, 1, std::nullopt},  // INV_DIR 361 = 181 + 180
  };
  for (const Case& c : cases) {
    RemoteIdLocation l = Located(1.0, 2.0);
    l.direction_deg = c.deg;
    const auto m = EncodeRemoteId(l);
    EXPECT_EQ(m[2], c.byte) << c.deg.value_or(-1);
    EXPECT_EQ((m[1] >> 1) & 1, c.east_west) << c.deg.value_or(-1);
    EXPECT_EQ(DecodedAs<RemoteIdLocation>(B(m)).direction_deg, c.back) << c.deg.value_or(-1);
  }
  // Decoding what the encoder never sends: byte 180 with the E/W bit is
  // 360° = north; bytes 182–255 with it are no direction (dropped, message
  // kept); 200 without it is 200°.
  Bytes m = B(EncodeRemoteId(Located(1.0, 2.0)));
  m[1] |= 0x02;
  m[2] = 180;
  EXPECT_EQ(DecodedAs<RemoteIdLocation>(m).direction_deg, 0.0);
  m[2] = 182;
  EXPECT_EQ(DecodedAs<RemoteIdLocation>(m).direction_deg, std::nullopt);
  EXPECT_EQ(Dropped(m).size(), 1u);
  m[1] &= ~0x02;
  m[2] = 200;
  EXPECT_EQ(DecodedAs<RemoteIdLocation>(m).direction_deg, 200.0);
  EXPECT_TRUE(Dropped(m).empty());
}

TEST(RemoteIdLocationField, SpeedIsQuarterMetresThenThreeQuartersWithTheMultiplier) {
  struct Case {
    std::optional<double> mps;
    std::uint8_t byte;
    int multiplier;
    std::optional<double> back;
  };
  const std::vector<Case> cases = {
      {0.0, 0, 0, 0.0},         {5.4, 22, 0, 5.5},  // (int)(21.6 + 0.5)
      {5.374, 21, 0, 5.25},                         // 21.496 + 0.5 truncates to 21
      {5.375, 22, 0, 5.5},                          // 21.5 + 0.5: half rounds up
      {63.75, 255, 0, 63.75},    // the largest without the multiplier (255 × 0.25)
      {63.76, 0, 1, 63.75},      // past it: (0.01 / 0.75 + 0.5) → 0
      {64.5, 1, 1, 64.5},        // 63.75 + 0.75
      {254.25, 254, 1, 254.25},  // MAX_SPEED_H
      {254.9, 254, 1, 254.25},   // clamped: unclamped it would round to 255 = unknown
      {1000.0, 254, 1, 254.25}, {std::nullopt, 255, 1, std::nullopt},  // INV_SPEED_H 255 m/s
  };
  for (const Case& c : cases) {
    RemoteIdLocation l = Located(1.0, 2.0);
    l.speed_mps = c.mps;
    const auto m = EncodeRemoteId(l);
    EXPECT_EQ(m[3], c.byte) << c.mps.value_or(-1);
    EXPECT_EQ(m[1] & 1, c.multiplier) << c.mps.value_or(-1);
    EXPECT_EQ(DecodedAs<RemoteIdLocation>(B(m)).speed_mps, c.back) << c.mps.value_or(-1);
  }
  // A negative speed or NaN is a caller's bug (the reference: ODID_FAIL).
  RemoteIdLocation bad = Located(1.0, 2.0);
  bad.speed_mps = -0.1;
  EXPECT_THROW(EncodeRemoteId(bad), std::invalid_argument);
  bad.speed_mps = std::nan("");
  EXPECT_THROW(EncodeRemoteId(bad), std::invalid_argument);
}

TEST(RemoteIdLocationField, VerticalSpeedIsHalfMetresTruncatedAndClampedAtSixtyTwo) {
  struct Case {
    std::optional<double> mps;
    std::int8_t byte;
    std::optional<double> back;
  };
  const std::vector<Case> cases = {
      {0.0, 0, 0.0},
      {0.49, 0, 0.0},
      {5.25, 10, 5.0},  // truncates toward zero
      {-5.25, -10, -5.0},
      {62.0, 124, 62.0},
      {62.4, 124, 62.0},
      {100.0, 124, 62.0},
      {-62.0, -124, -62.0},
      {-62.9, -124, -62.0},
      {std::nullopt, 126, std::nullopt},  // INV_SPEED_V 63 m/s
  };
  for (const Case& c : cases) {
    RemoteIdLocation l = Located(1.0, 2.0);
    l.vertical_speed_mps = c.mps;
    const auto m = EncodeRemoteId(l);
    EXPECT_EQ(static_cast<std::int8_t>(m[4]), c.byte) << c.mps.value_or(-1);
    EXPECT_EQ(DecodedAs<RemoteIdLocation>(B(m)).vertical_speed_mps, c.back) << c.mps.value_or(-1);
  }
  // Codes beyond ±62 m/s other than 126 are no vertical speed: dropped.
  for (const int code : {125, 127, -125, -128}) {
    Bytes m = B(EncodeRemoteId(Located(1.0, 2.0)));
    m[4] = static_cast<std::uint8_t>(static_cast<std::int8_t>(code));
    EXPECT_EQ(DecodedAs<RemoteIdLocation>(m).vertical_speed_mps, std::nullopt) << code;
    EXPECT_EQ(Dropped(m).size(), 1u) << code;
  }
}

TEST(RemoteIdLocationField, LatitudeLongitudeAreInt32TenMillionthsLittleEndian) {
  RemoteIdLocation l = Located(90.0, 180.0);
  auto m = EncodeRemoteId(l);
  EXPECT_EQ(Bytes(m.begin() + 5, m.begin() + 13),
            (Bytes{0x00, 0xE9, 0xA4, 0x35, 0x00, 0xD2, 0x49, 0x6B}));  // 9e8, 1.8e9
  auto back = DecodedAs<RemoteIdLocation>(B(m));
  EXPECT_EQ(back.latitude_deg, 90.0);
  EXPECT_EQ(back.longitude_deg, 180.0);
  m = EncodeRemoteId(Located(-90.0, -180.0));
  EXPECT_EQ(Bytes(m.begin() + 5, m.begin() + 13),
            (Bytes{0x00, 0x17, 0x5B, 0xCA, 0x00, 0x2E, 0xB6, 0x94}));  // −9e8, −1.8e9
  back = DecodedAs<RemoteIdLocation>(B(m));
  EXPECT_EQ(back.latitude_deg, -90.0);
  EXPECT_EQ(back.longitude_deg, -180.0);
  // Rounded to the nearest 1e-7° (encodeLatLon's round()).
  m = EncodeRemoteId(Located(0.00000004, -0.00000006));
  EXPECT_EQ(static_cast<std::int32_t>(m[5] | m[6] << 8 | m[7] << 16 | m[8] << 24), 0);
  EXPECT_EQ(static_cast<std::int32_t>(m[9] | m[10] << 8 | m[11] << 16 | m[12] << 24), -1);
  back = DecodedAs<RemoteIdLocation>(B(m));
  EXPECT_EQ(back.latitude_deg, 0.0);  // on the equator: 0 with a longitude is a position
  EXPECT_DOUBLE_EQ(*back.longitude_deg, -1e-7);
  // Both empty ↔ 0, 0.
  RemoteIdLocation unknown = Located(0.0, 0.0);
  unknown.latitude_deg.reset();
  unknown.longitude_deg.reset();
  m = EncodeRemoteId(unknown);
  EXPECT_EQ(Bytes(m.begin() + 5, m.begin() + 13), Bytes(8, 0));
  back = DecodedAs<RemoteIdLocation>(B(m));
  EXPECT_FALSE(back.latitude_deg.has_value());
  EXPECT_FALSE(back.longitude_deg.has_value());
}

TEST(RemoteIdLocationField, PositionsBeyondTheGlobeAreRefusedBothWays) {
  auto with = [](std::int32_t lat, std::int32_t lon) {
    Bytes m = B(EncodeRemoteId(Located(1.0, 1.0)));
    for (int i = 0; i < 4; ++i) {
      m[5 + i] = static_cast<std::uint8_t>(static_cast<std::uint32_t>(lat) >> (8 * i));
      m[9 + i] = static_cast<std::uint8_t>(static_cast<std::uint32_t>(lon) >> (8 * i));
    }
    return m;
  };
  EXPECT_EQ(Refused(with(900'000'001, 0)), RemoteIdReject::kValue);
  EXPECT_EQ(Refused(with(-900'000'001, 0)), RemoteIdReject::kValue);
  EXPECT_EQ(Refused(with(0, 1'800'000'001)), RemoteIdReject::kValue);
  EXPECT_EQ(Refused(with(0, -2'147'483'647 - 1)), RemoteIdReject::kValue);
  EXPECT_EQ(DecodedAs<RemoteIdLocation>(with(900'000'000, -1'800'000'000)).latitude_deg, 90.0);
  for (const auto& [lat, lon] : std::vector<std::pair<double, double>>{
           {90.0000001, 0.0}, {-91.0, 0.0}, {0.0, 180.0000001}, {0.0, -181.0}, {NAN, 1.0}}) {
    EXPECT_THROW(EncodeRemoteId(Located(lat, lon)), std::invalid_argument) << lat << " " << lon;
  }
  RemoteIdLocation half = Located(1.0, 1.0);
  half.longitude_deg.reset();
  EXPECT_THROW(EncodeRemoteId(half), std::invalid_argument);
}

TEST(RemoteIdLocationField, AltitudesAreHalfMetresFromMinusOneThousandTruncated) {
  struct Case {
    std::optional<double> m;
    std::uint16_t code;
    std::optional<double> back;
  };
  const std::vector<Case> cases = {
      {-1000.0, 0, std::nullopt},  // MIN_ALT = INV_ALT: indistinguishable from unknown
      {-999.5, 1, -999.5},
      {-999.9, 0, std::nullopt},
      {0.0, 2000, 0.0},
      {-0.2, 1999, -0.5},  // truncation is a floor above −1000
      {100.3, 2200, 100.0},
      {100.49, 2200, 100.0},
      {100.5, 2201, 100.5},
      {31767.5, 65535, 31767.5},  // MAX_ALT
      {40000.0, 65535, 31767.5},
      {-2000.0, 0, std::nullopt},  // clamped
      {std::nullopt, 0, std::nullopt},
  };
  for (const Case& c : cases) {
    RemoteIdLocation l = Located(1.0, 2.0);
    l.pressure_altitude_m = c.m;
    l.geodetic_altitude_m = c.m;
    l.height_m = c.m;
    const auto m = EncodeRemoteId(l);
    for (const std::size_t at : {13u, 15u, 17u}) {
      EXPECT_EQ(m[at] | m[at + 1] << 8, c.code) << c.m.value_or(-1) << " at " << at;
    }
    const auto back = DecodedAs<RemoteIdLocation>(B(m));
    EXPECT_EQ(back.pressure_altitude_m, c.back) << c.m.value_or(-1);
    EXPECT_EQ(back.geodetic_altitude_m, c.back) << c.m.value_or(-1);
    EXPECT_EQ(back.height_m, c.back) << c.m.value_or(-1);
  }
}

TEST(RemoteIdLocationField, TimestampIsTenthsAfterTheHour) {
  struct Case {
    std::optional<double> s;
    std::uint16_t code;
    std::optional<double> back;
  };
  const std::vector<Case> cases = {
      {0.0, 0, 0.0},
      {0.25, 3, 0.3},  // roundf: half away from zero
      {0.24, 2, 0.2},
      {360.52, 3605, 360.5},
      {3599.9, 35999, 3599.9},
      {3600.0, 36000, 3600.0},  // MAX_TIMESTAMP
      {3650.0, 36000, 3600.0},
      {-3.0, 0, 0.0},                        // clamped
      {std::nullopt, 0xFFFF, std::nullopt},  // INV_TIMESTAMP
  };
  for (const Case& c : cases) {
    RemoteIdLocation l = Located(1.0, 2.0);
    l.timestamp_s = c.s;
    const auto m = EncodeRemoteId(l);
    EXPECT_EQ(m[21] | m[22] << 8, c.code) << c.s.value_or(-1);
    const auto back = DecodedAs<RemoteIdLocation>(B(m)).timestamp_s;
    ASSERT_EQ(back.has_value(), c.back.has_value()) << c.s.value_or(-1);
    if (back) {
      EXPECT_DOUBLE_EQ(*back, *c.back) << c.s.value_or(-1);
    }
  }
  Bytes m = B(EncodeRemoteId(Located(1.0, 2.0)));
  m[21] = 0xA1;  // 36001 = 0x8CA1
  m[22] = 0x8C;
  EXPECT_EQ(DecodedAs<RemoteIdLocation>(m).timestamp_s, std::nullopt);
  EXPECT_EQ(Dropped(m).size(), 1u);
}

TEST(RemoteIdLocationField, FlagsAndAccuracyNibblesSitWhereTheReferenceStructPutsThem) {
  RemoteIdLocation l = Located(1.0, 2.0);
  l.status = RemoteIdStatus::kSystemFailure;
  l.height_type = RemoteIdHeightType::kAboveGround;
  l.horizontal_accuracy = RemoteIdHorizontalAccuracy::k1M;  // 12
  l.vertical_accuracy = RemoteIdVerticalAccuracy::k150M;    // 1
  l.baro_accuracy = RemoteIdVerticalAccuracy::k10M;         // 4
  l.speed_accuracy = RemoteIdSpeedAccuracy::k03Mps;         // 4
  l.timestamp_accuracy = 15;
  l.direction_deg = 10.0;
  l.speed_mps = 1.0;
  const auto m = EncodeRemoteId(l);
  EXPECT_EQ(m[0], 0x12);  // type 1, protocol version 2
  EXPECT_EQ(m[1], 0x44);  // status 4 << 4 | height type << 2; E/W and multiplier 0
  EXPECT_EQ(m[19], 0x1C);
  EXPECT_EQ(m[20], 0x44);
  EXPECT_EQ(m[23], 0x0F);
  EXPECT_EQ(m[24], 0x00);
  const auto back = DecodedAs<RemoteIdLocation>(B(m));
  EXPECT_EQ(back.status, RemoteIdStatus::kSystemFailure);
  EXPECT_EQ(back.height_type, RemoteIdHeightType::kAboveGround);
  EXPECT_EQ(back.horizontal_accuracy, RemoteIdHorizontalAccuracy::k1M);
  EXPECT_EQ(back.vertical_accuracy, RemoteIdVerticalAccuracy::k150M);
  EXPECT_EQ(back.baro_accuracy, RemoteIdVerticalAccuracy::k10M);
  EXPECT_EQ(back.speed_accuracy, RemoteIdSpeedAccuracy::k03Mps);
  EXPECT_EQ(back.timestamp_accuracy, 15);
  // Enum values beyond their bits are a caller's bug.
  RemoteIdLocation bad = l;
  bad.status = static_cast<RemoteIdStatus>(16);
  EXPECT_THROW(EncodeRemoteId(bad), std::invalid_argument);
  bad = l;
  bad.height_type = static_cast<RemoteIdHeightType>(2);
  EXPECT_THROW(EncodeRemoteId(bad), std::invalid_argument);
  bad = l;
  bad.timestamp_accuracy = 16;
  EXPECT_THROW(EncodeRemoteId(bad), std::invalid_argument);
}

// --- Accuracy codes ---------------------------------------------------------

TEST(RemoteIdAccuracy, CodesStandForTheBoundsOfTheSpecTables) {
  const std::vector<std::pair<RemoteIdHorizontalAccuracy, double>> horizontal = {
      {RemoteIdHorizontalAccuracy::k10Nm, 18520.0}, {RemoteIdHorizontalAccuracy::k4Nm, 7408.0},
      {RemoteIdHorizontalAccuracy::k2Nm, 3704.0},   {RemoteIdHorizontalAccuracy::k1Nm, 1852.0},
      {RemoteIdHorizontalAccuracy::k05Nm, 926.0},   {RemoteIdHorizontalAccuracy::k03Nm, 555.6},
      {RemoteIdHorizontalAccuracy::k01Nm, 185.2},   {RemoteIdHorizontalAccuracy::k005Nm, 92.6},
      {RemoteIdHorizontalAccuracy::k30M, 30.0},     {RemoteIdHorizontalAccuracy::k10M, 10.0},
      {RemoteIdHorizontalAccuracy::k3M, 3.0},       {RemoteIdHorizontalAccuracy::k1M, 1.0}};
  for (const auto& [code, metres] : horizontal) {
    EXPECT_EQ(RemoteIdHorizontalAccuracyM(code), metres) << int(code);
    EXPECT_DOUBLE_EQ(*RemoteIdHorizontalSigmaM(code), metres / kRemoteIdCircular95);
  }
  // The nautical miles: 1 NM = 1852 m.
  EXPECT_DOUBLE_EQ(*RemoteIdHorizontalAccuracyM(RemoteIdHorizontalAccuracy::k4Nm), 4 * 1852.0);
  EXPECT_DOUBLE_EQ(*RemoteIdHorizontalAccuracyM(RemoteIdHorizontalAccuracy::k005Nm), 0.05 * 1852);
  const std::vector<std::pair<RemoteIdVerticalAccuracy, double>> vertical = {
      {RemoteIdVerticalAccuracy::k150M, 150.0}, {RemoteIdVerticalAccuracy::k45M, 45.0},
      {RemoteIdVerticalAccuracy::k25M, 25.0},   {RemoteIdVerticalAccuracy::k10M, 10.0},
      {RemoteIdVerticalAccuracy::k3M, 3.0},     {RemoteIdVerticalAccuracy::k1M, 1.0}};
  for (const auto& [code, metres] : vertical) {
    EXPECT_EQ(RemoteIdVerticalAccuracyM(code), metres) << int(code);
    EXPECT_DOUBLE_EQ(*RemoteIdVerticalSigmaM(code), metres / kRemoteIdLinear95);
  }
  const std::vector<std::pair<RemoteIdSpeedAccuracy, double>> speed = {
      {RemoteIdSpeedAccuracy::k10Mps, 10.0},
      {RemoteIdSpeedAccuracy::k3Mps, 3.0},
      {RemoteIdSpeedAccuracy::k1Mps, 1.0},
      {RemoteIdSpeedAccuracy::k03Mps, 0.3}};
  for (const auto& [code, mps] : speed) EXPECT_EQ(RemoteIdSpeedAccuracyMps(code), mps);
  // Unknown and reserved codes give no bound.
  EXPECT_FALSE(RemoteIdHorizontalAccuracyM(RemoteIdHorizontalAccuracy::kUnknown));
  EXPECT_FALSE(RemoteIdHorizontalAccuracyM(static_cast<RemoteIdHorizontalAccuracy>(13)));
  EXPECT_FALSE(RemoteIdHorizontalSigmaM(static_cast<RemoteIdHorizontalAccuracy>(15)));
  EXPECT_FALSE(RemoteIdVerticalAccuracyM(static_cast<RemoteIdVerticalAccuracy>(7)));
  EXPECT_FALSE(RemoteIdVerticalSigmaM(RemoteIdVerticalAccuracy::kUnknown));
  EXPECT_FALSE(RemoteIdSpeedAccuracyMps(static_cast<RemoteIdSpeedAccuracy>(5)));
  EXPECT_FALSE(RemoteIdSpeedSigmaMps(RemoteIdSpeedAccuracy::kUnknown));
  EXPECT_EQ(RemoteIdTimestampAccuracyS(1), 0.1);
  EXPECT_EQ(RemoteIdTimestampAccuracyS(15), 1.5);
  EXPECT_FALSE(RemoteIdTimestampAccuracyS(0));
}

TEST(RemoteIdAccuracy, SigmaPutsNinetyFivePercentInsideTheBound) {
  // Circular 2-D Gaussian with σ per axis: P(r < R) = 1 − exp(−R²/2σ²).
  const double s_h = *RemoteIdHorizontalSigmaM(RemoteIdHorizontalAccuracy::k10M);
  EXPECT_NEAR(1.0 - std::exp(-100.0 / (2 * s_h * s_h)), 0.95, 1e-12);
  // 1-D: P(|e| < b) = erf(b / (σ√2)).
  const double s_v = *RemoteIdVerticalSigmaM(RemoteIdVerticalAccuracy::k10M);
  EXPECT_NEAR(std::erf(10.0 / (s_v * std::sqrt(2.0))), 0.95, 1e-12);
  const double s_s = *RemoteIdSpeedSigmaMps(RemoteIdSpeedAccuracy::k1Mps);
  EXPECT_NEAR(1.0 - std::exp(-1.0 / (2 * s_s * s_s)), 0.95, 1e-12);
}

TEST(RemoteIdAccuracy, ValuesPickTheTightestBoundAboveThemLikeTheReference) {
  // createEnumHorizontalAccuracy: "≥ 1 → 3 m", "≥ 3 → 10 m", ..., "≥ 18520 → unknown".
  EXPECT_EQ(RemoteIdHorizontalAccuracyFor(0.5), RemoteIdHorizontalAccuracy::k1M);
  EXPECT_EQ(RemoteIdHorizontalAccuracyFor(1.0), RemoteIdHorizontalAccuracy::k3M);
  EXPECT_EQ(RemoteIdHorizontalAccuracyFor(2.5), RemoteIdHorizontalAccuracy::k3M);
  EXPECT_EQ(RemoteIdHorizontalAccuracyFor(3.0), RemoteIdHorizontalAccuracy::k10M);
  EXPECT_EQ(RemoteIdHorizontalAccuracyFor(92.6), RemoteIdHorizontalAccuracy::k01Nm);
  EXPECT_EQ(RemoteIdHorizontalAccuracyFor(7407.0), RemoteIdHorizontalAccuracy::k4Nm);
  EXPECT_EQ(RemoteIdHorizontalAccuracyFor(18519.0), RemoteIdHorizontalAccuracy::k10Nm);
  EXPECT_EQ(RemoteIdHorizontalAccuracyFor(18520.0), RemoteIdHorizontalAccuracy::kUnknown);
  EXPECT_EQ(RemoteIdHorizontalAccuracyFor(0.0), RemoteIdHorizontalAccuracy::kUnknown);
  EXPECT_EQ(RemoteIdHorizontalAccuracyFor(NAN), RemoteIdHorizontalAccuracy::kUnknown);
  EXPECT_EQ(RemoteIdVerticalAccuracyFor(0.5), RemoteIdVerticalAccuracy::k1M);
  EXPECT_EQ(RemoteIdVerticalAccuracyFor(1.5), RemoteIdVerticalAccuracy::k3M);
  EXPECT_EQ(RemoteIdVerticalAccuracyFor(149.0), RemoteIdVerticalAccuracy::k150M);
  EXPECT_EQ(RemoteIdVerticalAccuracyFor(150.0), RemoteIdVerticalAccuracy::kUnknown);
  EXPECT_EQ(RemoteIdSpeedAccuracyFor(0.5), RemoteIdSpeedAccuracy::k1Mps);
  EXPECT_EQ(RemoteIdSpeedAccuracyFor(0.3), RemoteIdSpeedAccuracy::k1Mps);
  EXPECT_EQ(RemoteIdSpeedAccuracyFor(0.29), RemoteIdSpeedAccuracy::k03Mps);
  EXPECT_EQ(RemoteIdSpeedAccuracyFor(10.0), RemoteIdSpeedAccuracy::kUnknown);
  // createEnumTimestampAccuracy: "> 0.1 → 0.2 s", ..., "> 1.5 → unknown".
  EXPECT_EQ(RemoteIdTimestampAccuracyFor(0.05), 1);
  EXPECT_EQ(RemoteIdTimestampAccuracyFor(0.1), 1);
  EXPECT_EQ(RemoteIdTimestampAccuracyFor(0.2), 2);
  EXPECT_EQ(RemoteIdTimestampAccuracyFor(0.21), 3);
  EXPECT_EQ(RemoteIdTimestampAccuracyFor(0.3), 3);
  EXPECT_EQ(RemoteIdTimestampAccuracyFor(0.7), 7);
  EXPECT_EQ(RemoteIdTimestampAccuracyFor(1.5), 15);
  EXPECT_EQ(RemoteIdTimestampAccuracyFor(1.51), 0);
  EXPECT_EQ(RemoteIdTimestampAccuracyFor(0.0), 0);
}

// --- Basic ID, Self-ID, System, Operator ID ----------------------------------

TEST(RemoteIdBasicIdField, TextIdsStopAtTheFirstNulAndMustBeAscii) {
  RemoteIdBasicId b;
  b.id_type = RemoteIdIdType::kSerialNumber;
  b.ua_type = RemoteIdUaType::kHelicopterOrMultirotor;
  b.uas_id = "1581F5FKD229400C";  // a CTA-2063-A serial: manufacturer code, length, serial
  Bytes m = B(EncodeRemoteId(b));
  EXPECT_EQ(m, WithText({0x02, 0x12}, "1581F5FKD229400C", 25));
  m[20] = 'X';  // after the NUL padding: not part of the ID (strncpy)
  EXPECT_EQ(DecodedAs<RemoteIdBasicId>(m).uas_id, "1581F5FKD229400C");
  m[5] = 0x07;  // a control character inside the text
  EXPECT_EQ(Refused(m), RemoteIdReject::kText);
  m[5] = 0xC3;
  EXPECT_EQ(Refused(m), RemoteIdReject::kText);
  b.uas_id = std::string(21, 'A');
  EXPECT_THROW(EncodeRemoteId(b), std::invalid_argument);
  b.uas_id = "bad\x01";
  EXPECT_THROW(EncodeRemoteId(b), std::invalid_argument);
  b.uas_id = "OK";
  b.id_type = static_cast<RemoteIdIdType>(16);
  EXPECT_THROW(EncodeRemoteId(b), std::invalid_argument);
}

TEST(RemoteIdBasicIdField, BinaryIdsKeepTheirBytesAndPrintAsUuidOrHex) {
  const std::string uuid = {'\x12', '\x3e', '\x45', '\x67', '\xe8', '\x9b', '\x12', '\xd3',
                            '\xa4', '\x56', '\x42', '\x66', '\x14', '\x17', '\x40', '\x01'};
  RemoteIdBasicId b;
  b.id_type = RemoteIdIdType::kUtmAssignedUuid;
  b.uas_id = uuid;
  const Bytes m = B(EncodeRemoteId(b));
  EXPECT_EQ(m[1], 0x30);
  const auto back = DecodedAs<RemoteIdBasicId>(m);
  EXPECT_EQ(back.uas_id, uuid);  // the padding NULs removed
  EXPECT_EQ(RemoteIdUasIdText(back), "123e4567-e89b-12d3-a456-426614174001");
  // A session ID: type byte 1 then the ID, printed as hex; NULs inside it stay.
  b.id_type = RemoteIdIdType::kSpecificSessionId;
  b.uas_id = std::string("\x01\x00\xAB", 3);
  const auto session = DecodedAs<RemoteIdBasicId>(B(EncodeRemoteId(b)));
  EXPECT_EQ(session.uas_id, b.uas_id);
  EXPECT_EQ(RemoteIdUasIdText(session), "0100AB");
}

TEST(RemoteIdSystemField, FieldsAndLimits) {
  RemoteIdSystem s;
  s.operator_location_type = RemoteIdOperatorLocationType::kFixed;
  s.classification_type = RemoteIdClassificationType::kEu;
  s.area_radius_m = 2550;  // MAX_AREA_RADIUS
  s.category_eu = 3;
  s.class_eu = 7;
  Bytes m = B(EncodeRemoteId(s));
  EXPECT_EQ(m[0], 0x42);
  EXPECT_EQ(m[1], 0x06);             // classification 1 << 2 | location type 2
  EXPECT_EQ(m[10] | m[11] << 8, 1);  // area count: default 1
  EXPECT_EQ(m[12], 255);
  EXPECT_EQ(m[17], 0x37);
  EXPECT_EQ(Bytes(m.begin() + 20, m.begin() + 24), Bytes(4, 0));  // no timestamp
  auto back = DecodedAs<RemoteIdSystem>(m);
  EXPECT_EQ(back.operator_location_type, RemoteIdOperatorLocationType::kFixed);
  EXPECT_EQ(back.area_radius_m, 2550);
  EXPECT_FALSE(back.operator_latitude_deg.has_value());  // 0, 0
  EXPECT_FALSE(back.area_ceiling_m.has_value());         // −1000 m = unknown
  EXPECT_FALSE(back.area_floor_m.has_value());
  EXPECT_FALSE(back.operator_altitude_m.has_value());
  EXPECT_FALSE(back.timestamp_s.has_value());  // 0: protocol < 2, or not set
  s.area_radius_m = 3000;                      // clamped
  EXPECT_EQ(EncodeRemoteId(s)[12], 255);
  s.area_radius_m = 19;  // truncated to tens (Radius / 10)
  EXPECT_EQ(EncodeRemoteId(s)[12], 1);
  // An operator beyond the globe is refused like a drone.
  m[2] = 0x01;
  m[3] = 0xE9;
  m[4] = 0xA4;
  m[5] = 0x35;  // 900000001
  EXPECT_EQ(Refused(m), RemoteIdReject::kValue);
  s.operator_location_type = static_cast<RemoteIdOperatorLocationType>(4);
  EXPECT_THROW(EncodeRemoteId(s), std::invalid_argument);
}

TEST(RemoteIdSystemField, TimestampCountsFrom2019InUtc) {
  using namespace std::chrono;
  const auto epoch = sys_days{year{2019} / January / 1};
  EXPECT_EQ(kRemoteIdEpoch2019UnixSeconds,
            duration_cast<seconds>(epoch.time_since_epoch()).count());
  EXPECT_EQ(
      RemoteIdSystemTimeToStampNs(86400 * 31),
      duration_cast<nanoseconds>((sys_days{year{2019} / February / 1}).time_since_epoch()).count());
}

TEST(RemoteIdOperatorIdField, TextAndType) {
  const Bytes m = B(EncodeRemoteId(RemoteIdOperatorId{201, "FIN87astrdge12k8"}));
  EXPECT_EQ(m, WithText({0x52, 201}, "FIN87astrdge12k8", 25));
  const auto o = DecodedAs<RemoteIdOperatorId>(m);
  EXPECT_EQ(o.operator_id_type, 201);
  EXPECT_EQ(o.operator_id, "FIN87astrdge12k8");
  EXPECT_THROW(EncodeRemoteId(RemoteIdOperatorId{0, std::string(21, '1')}), std::invalid_argument);
  EXPECT_THROW(EncodeRemoteId(RemoteIdSelfId{0, std::string(24, 'x')}), std::invalid_argument);
  EXPECT_EQ(B(EncodeRemoteId(RemoteIdSelfId{0, std::string(23, 'x')})).back(), 'x');
}

TEST(RemoteIdMessageHeader, TypesVersionsAndLength) {
  Bytes m = kInOutLocation;
  m[0] = 0x10;  // protocol version 0 (F3411-19): decoded the same
  auto r = DecodeRemoteIdMessage(m);
  ASSERT_TRUE(std::holds_alternative<RemoteIdMessage>(r));
  EXPECT_EQ(std::get<RemoteIdMessage>(r).protocol_version, 0);
  for (const std::uint8_t type : {6, 7, 10, 14}) {
    m[0] = static_cast<std::uint8_t>(type << 4 | 2);
    EXPECT_EQ(Refused(m), RemoteIdReject::kUnknownType) << int(type);
  }
  EXPECT_EQ(Refused(Bytes(24, 0)), RemoteIdReject::kMessageLength);
  EXPECT_EQ(Refused(Bytes(26, 0)), RemoteIdReject::kMessageLength);
  EXPECT_EQ(Refused({}), RemoteIdReject::kMessageLength);
}

// --- Message packs -----------------------------------------------------------

RemoteIdMessageBytes Message(const Bytes& b) {
  RemoteIdMessageBytes m{};
  std::copy(b.begin(), b.end(), m.begin());
  return m;
}

TEST(RemoteIdPackFormat, OneToNineMessagesRoundTrip) {
  std::vector<RemoteIdMessageBytes> all = {Message(kInOutBasicId),   Message(kInOutLocation),
                                           Message(kInOutAuth0),     Message(kInOutAuth1),
                                           Message(kInOutSelfId),    Message(kInOutSystem),
                                           Message(kInOutOperatorId)};
  RemoteIdBasicId serial{RemoteIdIdType::kSerialNumber, RemoteIdUaType::kHelicopterOrMultirotor,
                         "ABC"};
  all.push_back(EncodeRemoteId(serial));
  Bytes auth2 = kInOutAuth1;
  auth2[1] = 0x12;  // page 2
  all.push_back(Message(auth2));
  ASSERT_EQ(all.size(), kRemoteIdPackMaxMessages);
  for (std::size_t n = 1; n <= all.size(); ++n) {
    const Bytes pack = EncodeRemoteIdPack(std::span(all).first(n));
    ASSERT_EQ(pack.size(), 3 + 25 * n);
    EXPECT_EQ(pack[0], 0xF2);
    EXPECT_EQ(pack[1], 25);
    EXPECT_EQ(pack[2], n);
    auto r = DecodeRemoteIdPack(pack);
    ASSERT_TRUE(std::holds_alternative<RemoteIdPack>(r)) << n;
    const auto& messages = std::get<RemoteIdPack>(r).messages;
    ASSERT_EQ(messages.size(), n);
    for (std::size_t i = 0; i < n; ++i) {
      ASSERT_TRUE(std::holds_alternative<RemoteIdMessage>(messages[i]));
      EXPECT_EQ(static_cast<unsigned>(std::get<RemoteIdMessage>(messages[i]).type),
                all[i][0] >> 4u);
    }
  }
  // Ten do not fit (ODID_PACK_MAX_MESSAGES), nor does none.
  all.push_back(all[0]);
  EXPECT_THROW(EncodeRemoteIdPack(all), std::invalid_argument);
  EXPECT_THROW(EncodeRemoteIdPack({}), std::invalid_argument);
}

RemoteIdReject PackRefused(const Bytes& pack) {
  auto r = DecodeRemoteIdPack(pack);
  if (std::holds_alternative<RemoteIdPack>(r)) {
    ADD_FAILURE() << "accepted";
    return RemoteIdReject::kDroneLimit;
  }
  return std::get<RemoteIdError>(r).reason;
}

TEST(RemoteIdPackFormat, WrongSizeCountLengthAndContentAreRefused) {
  const std::vector<RemoteIdMessageBytes> two = {Message(kInOutBasicId), Message(kInOutLocation)};
  const Bytes good = EncodeRemoteIdPack(two);
  Bytes p = good;
  p[1] = 24;
  EXPECT_EQ(PackRefused(p), RemoteIdReject::kPackSize);
  p = good;
  p[2] = 0;
  EXPECT_EQ(PackRefused(p), RemoteIdReject::kPackCount);
  p = good;
  p[2] = 10;
  p.resize(3 + 25 * 10);  // even with the bytes for ten
  EXPECT_EQ(PackRefused(p), RemoteIdReject::kPackCount);
  p = good;
  p[2] = 3;
  EXPECT_EQ(PackRefused(p), RemoteIdReject::kPackLength);
  p = good;
  p.pop_back();
  EXPECT_EQ(PackRefused(p), RemoteIdReject::kPackLength);
  p = good;
  p.push_back(0);
  EXPECT_EQ(PackRefused(p), RemoteIdReject::kPackLength);
  EXPECT_EQ(PackRefused({0xF2, 25}), RemoteIdReject::kPackLength);
  // checkPackContent: no pack inside a pack, no undefined type, one Location.
  p = good;
  p[3] = 0xF2;
  EXPECT_EQ(PackRefused(p), RemoteIdReject::kPackContent);
  p = good;
  p[3] = 0x62;
  EXPECT_EQ(PackRefused(p), RemoteIdReject::kPackContent);
  const std::vector<RemoteIdMessageBytes> two_locations = {Message(kInOutLocation),
                                                           Message(kInOutLocation)};
  EXPECT_THROW(EncodeRemoteIdPack(two_locations), std::invalid_argument);
  p = good;
  std::copy(kInOutLocation.begin(), kInOutLocation.end(), p.begin() + 3);
  EXPECT_EQ(PackRefused(p), RemoteIdReject::kPackContent);
  for (const Bytes& twice : {kInOutSystem, kInOutSelfId, kInOutOperatorId}) {
    p = good;
    std::copy(twice.begin(), twice.end(), p.begin() + 3);
    std::copy(twice.begin(), twice.end(), p.begin() + 28);
    EXPECT_EQ(PackRefused(p), RemoteIdReject::kPackContent) << int(twice[0]);
  }
  // Two Basic IDs are fine (a serial number and a registration, say).
  p = good;
  std::copy(kInOutBasicId.begin(), kInOutBasicId.end(), p.begin() + 28);
  EXPECT_TRUE(std::holds_alternative<RemoteIdPack>(DecodeRemoteIdPack(p)));
}

// --- Our UDP framing and the decoder -----------------------------------------

const RemoteIdMac kMacA = {0xAA, 0xBB, 0xCC, 0x01, 0x02, 0x03};
const RemoteIdMac kMacB = {0x12, 0x34, 0x56, 0x21, 0x43, 0x65};

struct Harness {
  std::vector<RemoteIdReport> reports;
  std::vector<std::pair<RemoteIdError, std::int64_t>> rejects;
  RemoteIdDecoder decoder;
  explicit Harness(std::size_t max_drones = kRemoteIdDefaultMaxDrones)
      : decoder([this](const RemoteIdReport& r) { reports.push_back(r); },
                [this](const RemoteIdError& e, std::int64_t n) { rejects.emplace_back(e, n); },
                max_drones) {}
  void Feed(const Bytes& datagram, StampNs t = 1'000) { decoder.Feed(datagram, t); }
  void Send(const RemoteIdMac& mac, const RemoteIdMessageBytes& m, StampNs t = 1'000) {
    Feed(EncodeRemoteIdDatagram(mac, -70, m), t);
  }
  std::int64_t Rejected(RemoteIdReject r) const {
    return decoder.counters().rejected[static_cast<std::size_t>(r)];
  }
};

RemoteIdMessageBytes Serial(const std::string& id) {
  return EncodeRemoteId(
      RemoteIdBasicId{RemoteIdIdType::kSerialNumber, RemoteIdUaType::kHelicopterOrMultirotor, id});
}

TEST(RemoteIdDatagramFormat, MacRssiThenAMessageOrAPack) {
  const Bytes d = EncodeRemoteIdDatagram(kMacA, -87, Message(kInOutLocation));
  ASSERT_EQ(d.size(), 32u);
  EXPECT_EQ(Bytes(d.begin(), d.begin() + 7), (Bytes{0xAA, 0xBB, 0xCC, 0x01, 0x02, 0x03, 0xA9}));
  auto r = ParseRemoteIdDatagram(d);
  ASSERT_TRUE(std::holds_alternative<RemoteIdDatagram>(r));
  const auto& g = std::get<RemoteIdDatagram>(r);
  EXPECT_EQ(g.mac, kMacA);
  EXPECT_EQ(g.rssi_dbm, -87);
  EXPECT_FALSE(g.packed);
  EXPECT_EQ(RemoteIdMacText(g.mac), "AA:BB:CC:01:02:03");
  const std::vector<RemoteIdMessageBytes> two = {Message(kInOutBasicId), Message(kInOutLocation)};
  const Bytes dp = EncodeRemoteIdDatagram(kMacB, 127, EncodeRemoteIdPack(two));
  ASSERT_EQ(dp.size(), 7u + 3 + 50);
  auto rp = ParseRemoteIdDatagram(dp);
  ASSERT_TRUE(std::holds_alternative<RemoteIdDatagram>(rp));
  EXPECT_TRUE(std::get<RemoteIdDatagram>(rp).packed);
  EXPECT_EQ(std::get<RemoteIdDatagram>(rp).messages.size(), 2u);
  EXPECT_EQ(std::get<RemoteIdDatagram>(rp).rssi_dbm, 127);
  // Neither a message nor a pack.
  EXPECT_THROW(EncodeRemoteIdDatagram(kMacA, 0, Bytes(24, 0x12)), std::invalid_argument);
  EXPECT_THROW(EncodeRemoteIdDatagram(kMacA, 0, Bytes{0xF2, 25, 1}), std::invalid_argument);
}

TEST(RemoteIdDatagramFormat, ShortLongAndUnknownDatagramsAreRefusedByReason) {
  Harness h;
  const Bytes good = EncodeRemoteIdDatagram(kMacA, -60, Message(kInOutLocation));
  for (std::size_t n = 0; n < 8; ++n)
    h.Feed(Bytes(good.begin(), good.begin() + static_cast<long>(n)));
  EXPECT_EQ(h.Rejected(RemoteIdReject::kShortDatagram), 8);
  for (std::size_t n = 8; n < good.size(); ++n) {
    h.Feed(Bytes(good.begin(), good.begin() + static_cast<long>(n)));
  }
  Bytes longer = good;
  longer.push_back(0);
  h.Feed(longer);
  EXPECT_EQ(h.Rejected(RemoteIdReject::kMessageLength), 25);
  Bytes unknown = good;
  unknown[7] = 0x92;
  h.Feed(unknown);
  EXPECT_EQ(h.Rejected(RemoteIdReject::kUnknownType), 1);
  // A pack cut short at every length.
  const std::vector<RemoteIdMessageBytes> two = {Message(kInOutBasicId), Message(kInOutLocation)};
  const Bytes pack = EncodeRemoteIdDatagram(kMacA, -60, EncodeRemoteIdPack(two));
  for (std::size_t n = 8; n < pack.size(); ++n) {
    h.Feed(Bytes(pack.begin(), pack.begin() + static_cast<long>(n)));
  }
  EXPECT_EQ(h.Rejected(RemoteIdReject::kPackLength), static_cast<std::int64_t>(pack.size() - 8));
  EXPECT_TRUE(h.reports.empty());
  EXPECT_EQ(h.decoder.drone_count(), 0u);
  // The callback had each reason's running count.
  ASSERT_FALSE(h.rejects.empty());
  EXPECT_EQ(h.rejects.front().first.reason, RemoteIdReject::kShortDatagram);
  EXPECT_EQ(h.rejects.front().second, 1);
  EXPECT_EQ(h.rejects[7].second, 8);
  EXPECT_EQ(h.decoder.counters().datagrams, static_cast<std::int64_t>(h.rejects.size()));
}

TEST(RemoteIdDecoder, TheMacTiesALocationToItsBasicId) {
  Harness h;
  h.Send(kMacA, Serial("SERIAL-A"), 10);
  h.Send(kMacA, Message(kInOutLocation), 20);
  h.Send(kMacB, Message(kInOutLocation), 30);  // B sent no Basic ID
  ASSERT_EQ(h.reports.size(), 2u);
  EXPECT_EQ(h.reports[0].mac_text, "AA:BB:CC:01:02:03");
  EXPECT_EQ(h.reports[0].uas_id, "SERIAL-A");
  EXPECT_EQ(h.reports[0].id_type, 1);
  EXPECT_EQ(h.reports[0].ua_type, 2);
  EXPECT_EQ(h.reports[0].rssi_dbm, -70);
  EXPECT_EQ(h.reports[0].received_ns, 20);
  EXPECT_EQ(h.reports[0].protocol_version, 2);
  EXPECT_DOUBLE_EQ(*h.reports[0].location.latitude_deg, 45.539309);
  EXPECT_EQ(h.reports[1].mac, kMacB);
  EXPECT_EQ(h.reports[1].uas_id, "");
  EXPECT_EQ(h.reports[1].id_type, 0);
  EXPECT_EQ(h.decoder.drone_count(), 2u);
  EXPECT_EQ(h.decoder.counters().basic_ids, 1);
  EXPECT_EQ(h.decoder.counters().locations, 2);
  EXPECT_EQ(h.decoder.counters().reports, 2);
}

TEST(RemoteIdDecoder, APacksOtherMessagesAreAppliedBeforeItsLocation) {
  Harness h;
  // test_InOut's pack order puts Basic ID first; here the Location leads.
  const std::vector<RemoteIdMessageBytes> pack = {
      Message(kInOutLocation), Message(kInOutAuth0),  Message(kInOutAuth1),
      Message(kInOutSelfId),   Message(kInOutSystem), Message(kInOutOperatorId),
      Message(kInOutBasicId)};
  h.Feed(EncodeRemoteIdDatagram(kMacA, -50, EncodeRemoteIdPack(pack)), 77);
  ASSERT_EQ(h.reports.size(), 1u);
  const RemoteIdReport& r = h.reports[0];
  EXPECT_EQ(r.uas_id, "12345678901234567890");
  EXPECT_EQ(r.id_type, 2);
  ASSERT_TRUE(r.system.has_value());
  EXPECT_EQ(r.system->area_count, 35);
  EXPECT_EQ(r.operator_id, "98765432100123456789");
  ASSERT_TRUE(r.self_id.has_value());
  EXPECT_EQ(r.self_id->description, "DronesRUS: Real Estate");
  const RemoteIdCounters& c = h.decoder.counters();
  EXPECT_EQ(c.packs, 1);
  EXPECT_EQ(c.messages, 7);
  EXPECT_EQ(c.ignored, 2);  // the two authentication pages
  EXPECT_EQ(c.systems, 1);
  EXPECT_EQ(c.operator_ids, 1);
  EXPECT_EQ(c.self_ids, 1);
  EXPECT_EQ(c.rejected_total(), 0);
}

TEST(RemoteIdDecoder, ASerialNumberNamesTheDroneWhateverCameLast) {
  Harness h;
  h.Send(kMacA, Message(kInOutBasicId));  // CAA registration
  h.Send(kMacA, Serial("1581F5FKD229400C"));
  h.Send(kMacA, Message(kInOutBasicId));  // the registration again, newer
  h.Send(kMacA, Message(kInOutLocation));
  ASSERT_EQ(h.reports.size(), 1u);
  EXPECT_EQ(h.reports[0].uas_id, "1581F5FKD229400C");
  EXPECT_EQ(h.reports[0].id_type, 1);
  ASSERT_EQ(h.reports[0].basic_ids.size(), 2u);  // one per ID type
  EXPECT_EQ(h.reports[0].basic_ids[0].id_type, RemoteIdIdType::kCaaRegistration);
}

TEST(RemoteIdDecoder, ALocationWithoutPositionIsCountedNotReported) {
  Harness h;
  RemoteIdLocation l = Located(0.0, 0.0);
  l.latitude_deg.reset();
  l.longitude_deg.reset();
  h.Send(kMacA, EncodeRemoteId(l));
  EXPECT_TRUE(h.reports.empty());
  EXPECT_EQ(h.Rejected(RemoteIdReject::kNoPosition), 1);
  EXPECT_EQ(h.decoder.counters().locations, 1);
  // Any status with a position is reported; the report says which.
  for (const auto status : {RemoteIdStatus::kUndeclared, RemoteIdStatus::kGround,
                            RemoteIdStatus::kEmergency, RemoteIdStatus::kSystemFailure}) {
    RemoteIdLocation s = Located(47.0, 8.0);
    s.status = status;
    h.Send(kMacA, EncodeRemoteId(s));
    ASSERT_FALSE(h.reports.empty());
    EXPECT_EQ(h.reports.back().location.status, status);
  }
  EXPECT_EQ(h.reports.size(), 4u);
}

TEST(RemoteIdDecoder, ABadMessageInAPackIsRefusedAloneAndDroppedFieldsCounted) {
  Harness h;
  Bytes bad_text = kInOutOperatorId;
  bad_text[4] = 0x00;  // a NUL ends the text: fine ...
  bad_text[3] = 0x80;  // ... but a non-ASCII byte before it is not
  Bytes location = kInOutLocation;
  location[4] = 125;  // vertical speed 62.5 m/s: beyond ±62
  const std::vector<RemoteIdMessageBytes> pack = {Message(kInOutBasicId), Message(bad_text),
                                                  Message(location)};
  h.Feed(EncodeRemoteIdDatagram(kMacA, -50, EncodeRemoteIdPack(pack)));
  EXPECT_EQ(h.Rejected(RemoteIdReject::kText), 1);
  ASSERT_EQ(h.reports.size(), 1u);
  EXPECT_EQ(h.reports[0].uas_id, "12345678901234567890");
  EXPECT_FALSE(h.reports[0].operator_id.has_value());
  EXPECT_FALSE(h.reports[0].location.vertical_speed_mps.has_value());
  EXPECT_EQ(h.reports[0].location.speed_mps, 5.5);  // the rest of the Location stands
  EXPECT_EQ(h.decoder.counters().fields_dropped, 1);
}

TEST(RemoteIdDecoder, ExpireForgetsDronesNotHeardSince) {
  Harness h;
  h.Send(kMacA, Serial("A"), 100);
  h.Send(kMacB, Serial("B"), 200);
  h.decoder.Expire(150);
  EXPECT_EQ(h.decoder.drone_count(), 1u);
  EXPECT_EQ(h.decoder.counters().drones_expired, 1);
  h.Send(kMacA, Message(kInOutLocation), 300);  // A again: its Basic ID was forgotten
  h.Send(kMacB, Message(kInOutLocation), 300);
  ASSERT_EQ(h.reports.size(), 2u);
  EXPECT_EQ(h.reports[0].uas_id, "");
  EXPECT_EQ(h.reports[1].uas_id, "B");
  h.decoder.Expire(301);
  EXPECT_EQ(h.decoder.drone_count(), 0u);
}

TEST(RemoteIdDecoder, NewDronesBeyondTheLimitAreRefused) {
  Harness h(2);
  h.Send(kMacA, Serial("A"), 1);
  h.Send(kMacB, Serial("B"), 2);
  RemoteIdMac c = kMacA;
  c[5] = 0x99;
  h.Send(c, Message(kInOutLocation), 3);
  EXPECT_EQ(h.Rejected(RemoteIdReject::kDroneLimit), 1);
  EXPECT_TRUE(h.reports.empty());
  h.Send(kMacA, Message(kInOutLocation), 4);  // known drones go on
  EXPECT_EQ(h.reports.size(), 1u);
  h.decoder.Expire(3);  // B (heard at 2) goes
  h.Send(c, Message(kInOutLocation), 5);
  EXPECT_EQ(h.reports.size(), 2u);
}

TEST(RemoteIdDecoder, RandomAndTruncatedBytesAreCountedNeverACrash) {
  Harness h;
  std::mt19937 rng(21);
  const int n = 20000;
  for (int i = 0; i < n; ++i) {
    Bytes d(rng() % 260);
    for (auto& b : d) b = static_cast<std::uint8_t>(rng());
    // Half of them look like our framing, to get past the first checks.
    if (i % 2 == 0 && d.size() > 9) {
      d[7] = static_cast<std::uint8_t>((rng() % 2 ? 0xF0 : (rng() % 6) << 4) | 2);
      d[8] = 25;
      d[9] = static_cast<std::uint8_t>(1 + rng() % 9);
      if (d[7] >> 4 == 0xF) {
        d.resize(10 + 25u * d[9]);
      } else {
        d.resize(32);
      }
    }
    h.decoder.Feed(d, i);
  }
  const RemoteIdCounters& c = h.decoder.counters();
  EXPECT_EQ(c.datagrams, n);
  EXPECT_GT(c.rejected_total(), 0);
  EXPECT_GT(c.messages, 0);  // some got through
  EXPECT_LE(c.reports, c.locations);
  EXPECT_EQ(c.reports, static_cast<std::int64_t>(h.reports.size()));
  EXPECT_LE(h.decoder.drone_count(), kRemoteIdDefaultMaxDrones);
  for (const RemoteIdReport& r : h.reports) {
    EXPECT_LE(std::abs(*r.location.latitude_deg), 90.0);
    EXPECT_LE(std::abs(*r.location.longitude_deg), 180.0);
  }
}

TEST(RemoteIdDecoder, RejectNamesAreDistinct) {
  std::set<std::string> names;
  for (int r = 0; r < kRemoteIdRejectCount; ++r) {
    const std::string name = RemoteIdRejectName(static_cast<RemoteIdReject>(r));
    EXPECT_NE(name, "unknown");
    names.insert(name);
  }
  EXPECT_EQ(names.size(), static_cast<std::size_t>(kRemoteIdRejectCount));
  EXPECT_STREQ(RemoteIdRejectName(RemoteIdReject::kPackCount), "pack_count");
}

// --- Time ------------------------------------------------------------------

TEST(RemoteIdTime, TenthsAfterTheHourBecomeTheNearestInstant) {
  const StampNs hour = 480'000LL * 3600 * kNsPerSecond;  // a full UTC hour
  EXPECT_DOUBLE_EQ(RemoteIdSecondsAfterHour(hour + 1234'500'000'000), 1234.5);
  EXPECT_DOUBLE_EQ(RemoteIdSecondsAfterHour(hour - 100'000'000), 3599.9);
  // 3599.9 received 0.5 s after the hour is the previous hour's.
  EXPECT_EQ(RemoteIdTimeAfterHourToStampNs(3599.9, hour + 500'000'000), hour - 100'000'000);
  // 0.2 received just before the hour is the next hour's.
  EXPECT_EQ(RemoteIdTimeAfterHourToStampNs(0.2, hour - 300'000'000), hour + 200'000'000);
  EXPECT_EQ(RemoteIdTimeAfterHourToStampNs(1800.0, hour + 1801 * kNsPerSecond),
            hour + 1800 * kNsPerSecond);
}

// --- A drone on a known path -------------------------------------------------
//
// Given a drone flying a straight line at 12 m/s on track 060°, climbing at
// 1.5 m/s, sending a Location at 1 Hz across a full hour (its timestamps
// wrap), with measurement errors drawn from the σ that its stated accuracy
// codes stand for, then the decoded reports are within the stated 95 %
// bounds of the truth for ~95 % of the messages, and within the codec's
// quantisation of what was sent for all of them.

struct Truth {
  StampNs t_ns;
  double north_m, east_m, up_m, v_north, v_east, v_up;
};

constexpr double kEarthRadiusM = 6'371'000.0;
constexpr double kLat0 = 47.3977, kLon0 = 8.5456, kAlt0 = 480.0;

double Radians(double deg) { return deg * std::numbers::pi / 180.0; }

TEST(RemoteIdPath, StraightFlightDecodesWithinTheStatedAccuracy) {
  const StampNs hour = 480'000LL * 3600 * kNsPerSecond;
  const StampNs t0 = hour - 1800 * kNsPerSecond;  // half an hour before the hour
  const double track = Radians(60.0), speed = 12.0, climb = 1.5;
  const auto h_code = RemoteIdHorizontalAccuracy::k3M;
  const auto v_code = RemoteIdVerticalAccuracy::k3M;
  const auto s_code = RemoteIdSpeedAccuracy::k1Mps;
  const double h_sigma = *RemoteIdHorizontalSigmaM(h_code);
  const double v_sigma = *RemoteIdVerticalSigmaM(v_code);
  const double s_sigma = *RemoteIdSpeedSigmaMps(s_code);
  const double m_per_deg_lat = Radians(1.0) * kEarthRadiusM;
  const double m_per_deg_lon = m_per_deg_lat * std::cos(Radians(kLat0));

  std::mt19937_64 rng(2024);
  std::normal_distribution<double> unit(0.0, 1.0);
  Harness h;
  h.Send(kMacA, Serial("PATH-1"), t0 - kNsPerSecond);
  std::vector<Truth> truth;
  std::vector<RemoteIdLocation> sent;
  const int n = 3600;  // an hour at 1 Hz
  for (int i = 0; i < n; ++i) {
    Truth x{};
    x.t_ns = t0 + i * kNsPerSecond;
    x.v_north = speed * std::cos(track);
    x.v_east = speed * std::sin(track);
    x.v_up = climb;
    x.north_m = x.v_north * i;
    x.east_m = x.v_east * i;
    x.up_m = climb * i;
    truth.push_back(x);
    // The measurement: truth + errors of the stated accuracy.
    const double n_m = x.north_m + h_sigma * unit(rng), e_m = x.east_m + h_sigma * unit(rng);
    const double u_m = x.up_m + v_sigma * unit(rng);
    const double vn = x.v_north + s_sigma * unit(rng), ve = x.v_east + s_sigma * unit(rng);
    RemoteIdLocation l;
    l.status = RemoteIdStatus::kAirborne;
    l.latitude_deg = kLat0 + n_m / m_per_deg_lat;
    l.longitude_deg = kLon0 + e_m / m_per_deg_lon;
    l.geodetic_altitude_m = kAlt0 + u_m;
    l.speed_mps = std::hypot(vn, ve);
    l.direction_deg = std::atan2(ve, vn) * 180.0 / std::numbers::pi;
    l.vertical_speed_mps = climb;
    l.horizontal_accuracy = h_code;
    l.vertical_accuracy = v_code;
    l.speed_accuracy = s_code;
    l.timestamp_s = RemoteIdSecondsAfterHour(x.t_ns);
    l.timestamp_accuracy = RemoteIdTimestampAccuracyFor(0.1);
    sent.push_back(l);
    h.Send(kMacA, EncodeRemoteId(l), x.t_ns + 300'000'000);  // 0.3 s on the way
  }
  ASSERT_EQ(h.reports.size(), static_cast<std::size_t>(n));
  int h_inside = 0, v_inside = 0, s_inside = 0;
  for (int i = 0; i < n; ++i) {
    const RemoteIdReport& r = h.reports[static_cast<std::size_t>(i)];
    const RemoteIdLocation& got = r.location;
    const Truth& x = truth[static_cast<std::size_t>(i)];
    EXPECT_EQ(r.uas_id, "PATH-1");
    // The codec loses no more than its resolution of what was sent.
    const RemoteIdLocation& s = sent[static_cast<std::size_t>(i)];
    EXPECT_NEAR(*got.latitude_deg, *s.latitude_deg, 0.5e-7);
    EXPECT_NEAR(*got.longitude_deg, *s.longitude_deg, 0.5e-7);
    EXPECT_LE(*s.geodetic_altitude_m - *got.geodetic_altitude_m, 0.5);  // truncated
    EXPECT_GE(*s.geodetic_altitude_m - *got.geodetic_altitude_m, 0.0);
    EXPECT_NEAR(*got.speed_mps, *s.speed_mps, 0.125);
    EXPECT_EQ(got.vertical_speed_mps, 1.5);
    // The time of applicability, across the hour, to the timestamp's 0.1 s.
    const StampNs at = RemoteIdTimeAfterHourToStampNs(*got.timestamp_s, r.received_ns);
    EXPECT_LE(std::abs(at - x.t_ns), 50'000'000) << i;
    // Against the truth, in the stated accuracies (decoded back from the message).
    const double dn = (*got.latitude_deg - kLat0) * m_per_deg_lat - x.north_m;
    const double de = (*got.longitude_deg - kLon0) * m_per_deg_lon - x.east_m;
    const double du = (*got.geodetic_altitude_m - kAlt0) - x.up_m;
    const double d = Radians(*got.direction_deg);
    const double dvn = *got.speed_mps * std::cos(d) - x.v_north;
    const double dve = *got.speed_mps * std::sin(d) - x.v_east;
    const double h_bound = *RemoteIdHorizontalAccuracyM(got.horizontal_accuracy);
    const double v_bound = *RemoteIdVerticalAccuracyM(got.vertical_accuracy);
    const double s_bound = *RemoteIdSpeedAccuracyMps(got.speed_accuracy);
    h_inside += std::hypot(dn, de) < h_bound;
    // The altitude code truncates: the decoded value is the lower edge of
    // its 0.5 m cell, so the truth lies up to 0.5 m higher than the error
    // bound alone would put it (and with truths on that grid, as here, a
    // plain |du| < bound would count the cell below −bound out: 92 %).
    v_inside += du > -(v_bound + 0.5) && du < v_bound;
    s_inside += std::hypot(dvn, dve) < s_bound;
    // Far outside (P < 1e-6 each) would mean a wrong σ or a broken field.
    EXPECT_LT(std::hypot(dn, de), 2.5 * h_bound) << i;
    EXPECT_LT(std::abs(du), 2.5 * v_bound) << i;
  }
  // 95 % ± 4 standard errors of a fraction over 3600 (0.0036); a σ taken
  // as bound / 1.96 for the horizontal would put only 85 % inside.
  EXPECT_NEAR(h_inside / double(n), 0.95, 0.015);
  EXPECT_NEAR(v_inside / double(n), 0.95, 0.015);
  // The speed adds its 0.25 m/s and 1° quantisation to the 1 m/s bound.
  EXPECT_NEAR(s_inside / double(n), 0.95, 0.02);
}

}  // namespace
}  // namespace wellclear::feeds
