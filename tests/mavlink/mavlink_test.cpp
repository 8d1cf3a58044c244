// The MAVLink 2 codec against the serialization guide
// (https://mavlink.io/en/guide/serialization.html) and the message
// definitions (mavlink/mavlink message_definitions/v1.0, minimal.xml,
// standard.xml, common.xml).

#include <algorithm>
#include <cstdint>
#include <gtest/gtest.h>
#include <string>
#include <string_view>
#include <vector>

#include "sample_messages.hpp"

#include "wellclear/mavlink/codec.hpp"

namespace wellclear::mavlink {
namespace {

using Bytes = std::vector<std::uint8_t>;

Bytes FromHex(std::string_view hex) {
  Bytes bytes;
  for (std::size_t i = 0; i + 1 < hex.size(); i += 2) {
    bytes.push_back(
        static_cast<std::uint8_t>(std::stoi(std::string(hex.substr(i, 2)), nullptr, 16)));
  }
  return bytes;
}

std::vector<Received> ParseAll(Parser& parser, const Bytes& bytes) {
  std::vector<Received> out;
  parser.Parse(bytes, [&](const Received& r) { out.push_back(r); });
  parser.Finish();
  while (auto r = parser.Next()) out.push_back(*r);
  return out;
}

template <class Msg>
Bytes EncodeOne(const Msg& msg, std::uint8_t sequence = 1) {
  Bytes out;
  Encode(FrameHeader{sequence, 1, 1}, msg, out);
  return out;
}

// Re-derives the checksum's bitwise form (crc_accumulate() of the MAVLink C
// library) independently of the codec's table.
std::uint16_t X25(std::string_view bytes, std::uint16_t crc = 0xFFFF) {
  for (const char c : bytes) {
    std::uint8_t tmp = static_cast<std::uint8_t>(c) ^ static_cast<std::uint8_t>(crc & 0xFF);
    tmp ^= static_cast<std::uint8_t>(tmp << 4);
    crc = static_cast<std::uint16_t>((crc >> 8) ^ (tmp << 8) ^ (tmp << 3) ^ (tmp >> 4));
  }
  return crc;
}

TEST(Crc16Mcrf4xx, GivenTheStandardCheckStringThenItIs0x6F91) {
  EXPECT_EQ(X25("123456789"), 0x6F91);
  EXPECT_EQ(Crc16(std::string_view("123456789")), 0x6F91);
  const Bytes digits = {'1', '2', '3', '4', '5', '6', '7', '8', '9'};
  EXPECT_EQ(Crc16(digits), 0x6F91);
}

// A message as the XML declares it: (type, name, array length), extension
// fields after "|". The test sorts them into wire order itself.
struct XmlField {
  std::string type;
  std::string name;
  int array_length = 0;
  bool extension = false;
};

std::size_t TypeSize(const std::string& type) {
  if (type == "uint64_t" || type == "int64_t" || type == "double") return 8;
  if (type == "uint32_t" || type == "int32_t" || type == "float") return 4;
  if (type == "uint16_t" || type == "int16_t") return 2;
  return 1;
}

std::uint8_t CrcExtraFromXml(const std::string& name, std::vector<XmlField> fields) {
  std::erase_if(fields, [](const XmlField& f) { return f.extension; });
  std::stable_sort(fields.begin(), fields.end(), [](const XmlField& a, const XmlField& b) {
    return TypeSize(a.type) > TypeSize(b.type);
  });
  std::uint16_t crc = X25(name + " ");
  for (const XmlField& f : fields) {
    crc = X25(f.type + " " + f.name + " ", crc);
    if (f.array_length != 0) crc = X25(std::string(1, static_cast<char>(f.array_length)), crc);
  }
  return static_cast<std::uint8_t>((crc & 0xFF) ^ (crc >> 8));
}

std::size_t LengthFromXml(const std::vector<XmlField>& fields, bool with_extensions) {
  std::size_t length = 0;
  for (const XmlField& f : fields) {
    if (f.extension && !with_extensions) continue;
    length += TypeSize(f.type) * static_cast<std::size_t>(std::max(1, f.array_length));
  }
  return length;
}

template <class Msg>
void ExpectDefinition(const std::vector<XmlField>& xml, std::uint8_t crc_extra_from_node) {
  SCOPED_TRACE(std::string(Msg::kName));
  EXPECT_EQ(CrcExtraFromXml(std::string(Msg::kName), xml), Msg::kCrcExtra);
  EXPECT_EQ(kComputedCrcExtra<Msg>, Msg::kCrcExtra);
  // node-mavlink 2.3.0 (mavlink-mappings 1.0.21) MAGIC_NUMBER of the id.
  EXPECT_EQ(Msg::kCrcExtra, crc_extra_from_node);
  EXPECT_EQ(kBaseLength<Msg>, LengthFromXml(xml, false));
  EXPECT_EQ(kFullLength<Msg>, LengthFromXml(xml, true));
}

TEST(Definitions, GivenTheXmlFieldListsThenCrcExtraAndLengthsMatchTheCodec) {
  const bool e = true;  // extension
  // uint8_t_mavlink_version hashes as uint8_t.
  ExpectDefinition<Heartbeat>({{"uint8_t", "type"},
                               {"uint8_t", "autopilot"},
                               {"uint8_t", "base_mode"},
                               {"uint32_t", "custom_mode"},
                               {"uint8_t", "system_status"},
                               {"uint8_t", "mavlink_version"}},
                              50);
  ExpectDefinition<SysStatus>({{"uint32_t", "onboard_control_sensors_present"},
                               {"uint32_t", "onboard_control_sensors_enabled"},
                               {"uint32_t", "onboard_control_sensors_health"},
                               {"uint16_t", "load"},
                               {"uint16_t", "voltage_battery"},
                               {"int16_t", "current_battery"},
                               {"int8_t", "battery_remaining"},
                               {"uint16_t", "drop_rate_comm"},
                               {"uint16_t", "errors_comm"},
                               {"uint16_t", "errors_count1"},
                               {"uint16_t", "errors_count2"},
                               {"uint16_t", "errors_count3"},
                               {"uint16_t", "errors_count4"},
                               {"uint32_t", "onboard_control_sensors_present_extended", 0, e},
                               {"uint32_t", "onboard_control_sensors_enabled_extended", 0, e},
                               {"uint32_t", "onboard_control_sensors_health_extended", 0, e}},
                              124);
  ExpectDefinition<LocalPositionNed>({{"uint32_t", "time_boot_ms"},
                                      {"float", "x"},
                                      {"float", "y"},
                                      {"float", "z"},
                                      {"float", "vx"},
                                      {"float", "vy"},
                                      {"float", "vz"}},
                                     185);
  ExpectDefinition<GlobalPositionInt>({{"uint32_t", "time_boot_ms"},
                                       {"int32_t", "lat"},
                                       {"int32_t", "lon"},
                                       {"int32_t", "alt"},
                                       {"int32_t", "relative_alt"},
                                       {"int16_t", "vx"},
                                       {"int16_t", "vy"},
                                       {"int16_t", "vz"},
                                       {"uint16_t", "hdg"}},
                                      104);
  ExpectDefinition<GpsGlobalOrigin>({{"int32_t", "latitude"},
                                     {"int32_t", "longitude"},
                                     {"int32_t", "altitude"},
                                     {"uint64_t", "time_usec", 0, e}},
                                    39);
  ExpectDefinition<CommandLong>({{"uint8_t", "target_system"},
                                 {"uint8_t", "target_component"},
                                 {"uint16_t", "command"},
                                 {"uint8_t", "confirmation"},
                                 {"float", "param1"},
                                 {"float", "param2"},
                                 {"float", "param3"},
                                 {"float", "param4"},
                                 {"float", "param5"},
                                 {"float", "param6"},
                                 {"float", "param7"}},
                                152);
  ExpectDefinition<CommandAck>({{"uint16_t", "command"},
                                {"uint8_t", "result"},
                                {"uint8_t", "progress", 0, e},
                                {"int32_t", "result_param2", 0, e},
                                {"uint8_t", "target_system", 0, e},
                                {"uint8_t", "target_component", 0, e}},
                               143);
  const std::vector<XmlField> target_tail = {
      {"uint16_t", "type_mask"}, {"float", "x"},   {"float", "y"},   {"float", "z"},
      {"float", "vx"},           {"float", "vy"},  {"float", "vz"},  {"float", "afx"},
      {"float", "afy"},          {"float", "afz"}, {"float", "yaw"}, {"float", "yaw_rate"}};
  std::vector<XmlField> set_target = {{"uint32_t", "time_boot_ms"},
                                      {"uint8_t", "target_system"},
                                      {"uint8_t", "target_component"},
                                      {"uint8_t", "coordinate_frame"}};
  set_target.insert(set_target.end(), target_tail.begin(), target_tail.end());
  ExpectDefinition<SetPositionTargetLocalNed>(set_target, 143);
  std::vector<XmlField> target = {{"uint32_t", "time_boot_ms"}, {"uint8_t", "coordinate_frame"}};
  target.insert(target.end(), target_tail.begin(), target_tail.end());
  ExpectDefinition<PositionTargetLocalNed>(target, 140);
  ExpectDefinition<HomePosition>({{"int32_t", "latitude"},
                                  {"int32_t", "longitude"},
                                  {"int32_t", "altitude"},
                                  {"float", "x"},
                                  {"float", "y"},
                                  {"float", "z"},
                                  {"float", "q", 4},
                                  {"float", "approach_x"},
                                  {"float", "approach_y"},
                                  {"float", "approach_z"},
                                  {"uint64_t", "time_usec", 0, e}},
                                 104);
  ExpectDefinition<ExtendedSysState>({{"uint8_t", "vtol_state"}, {"uint8_t", "landed_state"}}, 130);
  ExpectDefinition<AdsbVehicle>({{"uint32_t", "ICAO_address"},
                                 {"int32_t", "lat"},
                                 {"int32_t", "lon"},
                                 {"uint8_t", "altitude_type"},
                                 {"int32_t", "altitude"},
                                 {"uint16_t", "heading"},
                                 {"uint16_t", "hor_velocity"},
                                 {"int16_t", "ver_velocity"},
                                 {"char", "callsign", 9},
                                 {"uint8_t", "emitter_type"},
                                 {"uint8_t", "tslc"},
                                 {"uint16_t", "flags"},
                                 {"uint16_t", "squawk"}},
                                184);
}

// Frames written by node-mavlink 2.3.0 (MavLinkProtocolV1/V2.serialize) for
// HEARTBEAT{type 2, autopilot 12, base_mode 0x81, custom_mode 0x40000,
// system_status 4, mavlink_version 3}, sequence 7, system 1, component 1.
constexpr std::string_view kNodeHeartbeatV1 = "fe090701010000000400020c810403a029";
constexpr std::string_view kNodeHeartbeatV2 = "fd09000007010100000000000400020c810403fe28";
const Heartbeat kNodeHeartbeat{.type = 2,
                               .autopilot = 12,
                               .base_mode = 0x81,
                               .custom_mode = 0x40000,
                               .system_status = 4,
                               .mavlink_version = 3};

TEST(Encode, GivenAHeartbeatThenTheBytesAreThoseAnotherImplementationWrites) {
  Bytes v2;
  Encode(FrameHeader{7, 1, 1}, kNodeHeartbeat, v2);
  EXPECT_EQ(v2, FromHex(kNodeHeartbeatV2));
  Bytes v1;
  EncodeV1(FrameHeader{7, 1, 1}, kNodeHeartbeat, v1);
  EXPECT_EQ(v1, FromHex(kNodeHeartbeatV1));
}

TEST(Parser, GivenAMavlink1HeartbeatThenItIsDecodedAndCounted) {
  Parser parser;
  const auto received = ParseAll(parser, FromHex(kNodeHeartbeatV1));
  ASSERT_EQ(received.size(), 1U);
  EXPECT_EQ(received[0].header.version, 1);
  EXPECT_EQ(received[0].header.sequence, 7);
  EXPECT_EQ(received[0].header.system_id, 1);
  EXPECT_EQ(received[0].header.component_id, 1);
  EXPECT_EQ(received[0].header.message_id, 0U);
  EXPECT_EQ(std::get<Heartbeat>(received[0].message), kNodeHeartbeat);
  EXPECT_EQ(parser.stats().mavlink1, 1U);
  EXPECT_EQ(parser.stats().messages, 1U);
}

template <class Tuple>
void ExpectRoundTrips(const Tuple& messages, bool expect_truncated) {
  std::apply(
      [&](const auto&... msg) {
        (
            [&](const auto& m) {
              using Msg = std::remove_cvref_t<decltype(m)>;
              SCOPED_TRACE(std::string(Msg::kName));
              const Bytes frame = EncodeOne(m, 42);
              const std::size_t wire_payload = frame.size() - kHeaderLengthV2 - kChecksumLength;
              EXPECT_EQ(frame[1], wire_payload);
              if (expect_truncated) {
                EXPECT_LT(wire_payload, kFullLength<Msg>);
              } else {
                EXPECT_EQ(wire_payload, kFullLength<Msg>);
              }
              Parser parser;
              const auto received = ParseAll(parser, frame);
              ASSERT_EQ(received.size(), 1U);
              EXPECT_EQ(received[0].header.version, 2);
              EXPECT_EQ(received[0].header.sequence, 42);
              EXPECT_EQ(received[0].header.message_id, Msg::kId);
              EXPECT_EQ(received[0].header.payload_length, wire_payload);
              ASSERT_TRUE(std::holds_alternative<Msg>(received[0].message));
              EXPECT_EQ(std::get<Msg>(received[0].message), m);
              // And MAVLink 1 (no extensions): the base fields survive.
              Bytes v1;
              EncodeV1(FrameHeader{42, 1, 1}, m, v1);
              Parser parser_v1;
              const auto received_v1 = ParseAll(parser_v1, v1);
              ASSERT_EQ(received_v1.size(), 1U);
              EXPECT_EQ(received_v1[0].header.version, 1);
              EXPECT_EQ(v1.size(), kHeaderLengthV1 + kBaseLength<Msg> + kChecksumLength);
            }(msg),
            ...);
      },
      messages);
}

TEST(RoundTrip, GivenEveryMessageWithNoTrailingZerosThenItComesBackWhole) {
  ExpectRoundTrips(testing::Full(), false);
}

TEST(RoundTrip, GivenEveryMessageWithTrailingZerosThenItIsTruncatedAndComesBackWhole) {
  ExpectRoundTrips(testing::TrailingZeros(), true);
}

TEST(Truncation, GivenZerosAtTheEndThenOnlyTheBytesUpToTheLastNonZeroAreSent) {
  // COMMAND_ACK: command (2) + result (1) when every extension is zero.
  EXPECT_EQ(EncodeOne(CommandAck{.command = 400, .result = 0})[1], 2);
  EXPECT_EQ(EncodeOne(CommandAck{.command = 400, .result = 4})[1], 3);
  EXPECT_EQ(EncodeOne(CommandAck{.command = 400, .result = 4, .target_component = 1})[1], 10);
  // An all-zero payload keeps its first byte.
  const Bytes zero = EncodeOne(ExtendedSysState{});
  EXPECT_EQ(zero[1], 1);
  EXPECT_EQ(zero.size(), kHeaderLengthV2 + 1 + kChecksumLength);
  // A zero inside the payload is sent.
  EXPECT_EQ(EncodeOne(ExtendedSysState{.vtol_state = 0, .landed_state = 1})[1], 2);
  EXPECT_EQ(EncodeOne(ExtendedSysState{.vtol_state = 1, .landed_state = 0})[1], 1);
}

TEST(ZeroExtension, GivenATruncatedPayloadThenTheMissingFieldsReadAsZero) {
  // A GPS_GLOBAL_ORIGIN of MAVLink 1 length (12 bytes) carried in MAVLink 2.
  const Bytes frame = EncodeOne(GpsGlobalOrigin{.latitude = 1, .longitude = 2, .altitude = -3});
  EXPECT_EQ(frame[1], 12);
  Parser parser;
  const auto received = ParseAll(parser, frame);
  ASSERT_EQ(received.size(), 1U);
  const auto& origin = std::get<GpsGlobalOrigin>(received[0].message);
  EXPECT_EQ(origin.altitude, -3);
  EXPECT_EQ(origin.time_usec, 0U);
  // A payload longer than this codec knows (a newer dialect's extension)
  // decodes the known fields.
  Bytes longer = {kStxV2, 3, 0, 0, 0, 1, 1, 245, 0, 0, 3, 2, 0xAA};
  const std::uint16_t crc = CrcAccumulate(ExtendedSysState::kCrcExtra,
                                          Crc16(std::span<const std::uint8_t>(longer).subspan(1)));
  longer.push_back(static_cast<std::uint8_t>(crc & 0xFF));
  longer.push_back(static_cast<std::uint8_t>(crc >> 8));
  Parser parser_long;
  const auto long_received = ParseAll(parser_long, longer);
  ASSERT_EQ(long_received.size(), 1U);
  EXPECT_EQ(std::get<ExtendedSysState>(long_received[0].message),
            (ExtendedSysState{.vtol_state = 3, .landed_state = 2}));
}

Bytes ThreeFrames() {
  Bytes stream;
  const auto [heartbeat, sys_status, local, global, origin, command, ack, set_target, target, home,
              extended, adsb] = testing::Full();
  Encode(FrameHeader{0, 1, 1}, local, stream);
  Encode(FrameHeader{1, 1, 1}, adsb, stream);
  Encode(FrameHeader{2, 1, 1}, ack, stream);
  return stream;
}

TEST(Parser, GivenGarbageBeforeAndBetweenFramesThenEveryFrameIsFoundAndTheGarbageCounted) {
  const Bytes frames = ThreeFrames();
  const Bytes garbage = {0x00, 0x55, kStxV2, 0x01, 0x02, kStxV1, 0xFF, 0x13};
  Bytes stream = garbage;
  stream.insert(stream.end(), frames.begin(), frames.end());
  stream.insert(stream.end(), garbage.begin(), garbage.end());
  stream.insert(stream.end(), frames.begin(), frames.end());
  Parser parser;
  const auto received = ParseAll(parser, stream);
  ASSERT_EQ(received.size(), 6U);
  for (std::size_t i = 0; i < received.size(); ++i) {
    EXPECT_EQ(received[i].header.sequence, i % 3) << i;
  }
  EXPECT_GT(parser.stats().bytes_discarded + parser.stats().bad_crc + parser.stats().unknown_id +
                parser.stats().truncated,
            0U);
  EXPECT_EQ(parser.stats().messages, 6U);
}

TEST(Parser, GivenAStreamFedByteByByteThenTheSameMessagesComeOut) {
  Bytes stream = {0x42, 0x43};
  const Bytes frames = ThreeFrames();
  stream.insert(stream.end(), frames.begin(), frames.end());
  stream.push_back(0x00);
  stream.insert(stream.end(), frames.begin(), frames.end());
  Parser whole;
  const auto expected = ParseAll(whole, stream);
  ASSERT_EQ(expected.size(), 6U);
  Parser bytewise;
  std::vector<Received> received;
  for (const std::uint8_t byte : stream) {
    bytewise.Parse(std::span<const std::uint8_t>(&byte, 1),
                   [&](const Received& r) { received.push_back(r); });
  }
  ASSERT_EQ(received.size(), expected.size());
  for (std::size_t i = 0; i < received.size(); ++i) {
    EXPECT_EQ(received[i].message, expected[i].message);
    EXPECT_EQ(received[i].header.sequence, expected[i].header.sequence);
  }
  EXPECT_EQ(bytewise.stats().bytes_discarded, whole.stats().bytes_discarded);
}

TEST(Parser, GivenACorruptedFrameThenItIsCountedAndTheNextOneStillDecodes) {
  Bytes stream = ThreeFrames();
  stream[15] ^= 0x01;  // inside the first frame's payload
  Parser parser;
  const auto received = ParseAll(parser, stream);
  ASSERT_EQ(received.size(), 2U);
  EXPECT_EQ(received[0].header.sequence, 1);
  EXPECT_EQ(received[1].header.sequence, 2);
  EXPECT_EQ(parser.stats().bad_crc, 1U);
  // A flipped checksum byte is a bad checksum too.
  Bytes frame = EncodeOne(kNodeHeartbeat);
  frame.back() ^= 0x80;
  Parser parser2;
  EXPECT_TRUE(ParseAll(parser2, frame).empty());
  EXPECT_EQ(parser2.stats().bad_crc, 1U);
}

TEST(Parser, GivenAStreamThatEndsInsideAFrameThenTheFrameIsCountedTruncated) {
  Bytes stream = ThreeFrames();
  stream.resize(stream.size() - 4);
  Parser parser;
  const auto received = ParseAll(parser, stream);
  EXPECT_EQ(received.size(), 2U);
  EXPECT_EQ(parser.stats().truncated, 1U);
  // Before Finish() the partial frame is only pending, not counted.
  Parser waiting;
  waiting.Parse(stream, [](const Received&) {});
  EXPECT_EQ(waiting.stats().truncated, 0U);
}

// A frame with incompat_flags 0x01, its checksum made right, and 13 bytes
// of signature (link id, timestamp, signature) after it.
Bytes Signed(Bytes frame) {
  frame[2] = kIncompatFlagSigned;
  const std::size_t checked = frame.size() - kChecksumLength;
  std::uint16_t crc = Crc16(std::span<const std::uint8_t>(frame).subspan(1, checked - 1));
  crc = CrcAccumulate(Heartbeat::kCrcExtra, crc);
  frame[checked] = static_cast<std::uint8_t>(crc & 0xFF);
  frame[checked + 1] = static_cast<std::uint8_t>(crc >> 8);
  for (std::uint8_t i = 0; i < kSignatureLength; ++i)
    frame.push_back(static_cast<std::uint8_t>(0xF0 + i));
  return frame;
}

TEST(Parser, GivenASignedFrameThenItIsSkippedAndCountedAndTheNextFrameDecodes) {
  Bytes stream = Signed(EncodeOne(kNodeHeartbeat, 5));
  const Bytes after = EncodeOne(kNodeHeartbeat, 6);
  stream.insert(stream.end(), after.begin(), after.end());
  Parser parser;
  const auto received = ParseAll(parser, stream);
  ASSERT_EQ(received.size(), 1U);
  EXPECT_EQ(received[0].header.sequence, 6);
  EXPECT_EQ(parser.stats().signed_skipped, 1U);
  EXPECT_EQ(parser.stats().bad_crc, 0U);
  // A signed frame with a bad checksum is a bad checksum, not skipped whole.
  Bytes bad = Signed(EncodeOne(kNodeHeartbeat, 5));
  bad[12] ^= 0xFF;
  Parser parser_bad;
  EXPECT_TRUE(ParseAll(parser_bad, bad).empty());
  EXPECT_EQ(parser_bad.stats().bad_crc, 1U);
  EXPECT_EQ(parser_bad.stats().signed_skipped, 0U);
}

TEST(Parser, GivenAnUnknownIncompatFlagThenTheFrameIsDiscarded) {
  Bytes frame = EncodeOne(kNodeHeartbeat);
  frame[2] = 0x02;
  const std::size_t checked = frame.size() - kChecksumLength;
  const std::uint16_t crc = CrcAccumulate(
      Heartbeat::kCrcExtra, Crc16(std::span<const std::uint8_t>(frame).subspan(1, checked - 1)));
  frame[checked] = static_cast<std::uint8_t>(crc & 0xFF);
  frame[checked + 1] = static_cast<std::uint8_t>(crc >> 8);
  Parser parser;
  EXPECT_TRUE(ParseAll(parser, frame).empty());
  EXPECT_EQ(parser.stats().incompatible, 1U);
}

TEST(Parser, GivenAnUnknownMessageIdThenItIsSkippedByItsLengthAndCounted) {
  // PARAM_VALUE (22) is not in Message: 25 payload bytes skipped whole, even
  // though they contain an STX.
  Bytes stream = {kStxV2, 25, 0, 0, 9, 1, 1, 22, 0, 0};
  for (int i = 0; i < 25; ++i) stream.push_back(kStxV2);
  stream.push_back(0x12);
  stream.push_back(0x34);
  const Bytes after = EncodeOne(kNodeHeartbeat, 10);
  stream.insert(stream.end(), after.begin(), after.end());
  Parser parser;
  const auto received = ParseAll(parser, stream);
  ASSERT_EQ(received.size(), 1U);
  EXPECT_EQ(received[0].header.sequence, 10);
  EXPECT_EQ(parser.stats().unknown_id, 1U);
  EXPECT_EQ(parser.stats().bad_crc, 0U);
}

TEST(Parser, GivenEveryPrefixOfAStreamThenItNeverReturnsMoreThanTheWholeAndNeverFails) {
  const Bytes stream = ThreeFrames();
  for (std::size_t cut = 0; cut <= stream.size(); ++cut) {
    Parser parser;
    parser.Feed(std::span<const std::uint8_t>(stream).first(cut));
    std::size_t count = 0;
    while (parser.Next()) ++count;
    parser.Feed(std::span<const std::uint8_t>(stream).subspan(cut));
    while (parser.Next()) ++count;
    EXPECT_EQ(count, 3U) << "split at " << cut;
  }
}

TEST(Encode, GivenASpanShorterThanTheLargestFrameThenItThrows) {
  std::array<std::uint8_t, 20> small{};
  EXPECT_THROW(Encode(FrameHeader{}, LocalPositionNed{}, std::span<std::uint8_t>(small)),
               std::length_error);
  std::array<std::uint8_t, kMaxEncodedLength<LocalPositionNed>> exact{};
  EXPECT_EQ(Encode(FrameHeader{}, LocalPositionNed{.vz = 1}, std::span<std::uint8_t>(exact)),
            exact.size());
}

}  // namespace
}  // namespace wellclear::mavlink
