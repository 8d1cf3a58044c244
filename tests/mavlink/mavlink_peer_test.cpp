// Our codec against another implementation: npm's node-mavlink 2.3.0
// (installed by tests/mavlink/peer/setup.sh, driven by peer.js with the
// machine's node). Byte for byte and field for field, both directions, for
// every message of the codec, with and without payload truncation; then
// corrupted and truncated streams fed to both.
//
// Where node-mavlink departs from the MAVLink serialization guide the test
// says so and checks that the departure is exactly the known one:
//   1. an all-zero payload is sent with length 0 (the guide and the C
//      library keep the first byte: `while (length > 1 && ...)`);
//   2. MAVLink 1 frames carry the extension fields (MAVLink 1 has none);
//   3. signed frames are accepted (we skip them: signing is not supported);
//   4. frames with unknown incompat flags are accepted (we discard them).

#include <unistd.h>

#include <algorithm>
#include <bit>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <gtest/gtest.h>
#include <iostream>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "sample_messages.hpp"

#include "wellclear/mavlink/codec.hpp"

namespace wellclear::mavlink {
namespace {

using Bytes = std::vector<std::uint8_t>;
using nlohmann::json;

std::string ToHex(const Bytes& bytes) {
  static constexpr char kDigits[] = "0123456789abcdef";
  std::string hex;
  for (const std::uint8_t b : bytes) {
    hex.push_back(kDigits[b >> 4]);
    hex.push_back(kDigits[b & 0xF]);
  }
  return hex;
}

Bytes FromHex(const std::string& hex) {
  Bytes bytes;
  for (std::size_t i = 0; i + 1 < hex.size(); i += 2) {
    bytes.push_back(static_cast<std::uint8_t>(std::stoi(hex.substr(i, 2), nullptr, 16)));
  }
  return bytes;
}

// Runs `node peer.js PEER_DIR mode` on `lines`, returns its output lines.
std::vector<std::string> RunPeer(const std::string& mode, const std::vector<std::string>& lines,
                                 const std::string& extra = "") {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("mavlink_peer_" + std::to_string(::getpid()) + "_" + mode);
  std::filesystem::create_directories(dir);
  const auto input = dir / "in.txt";
  {
    std::ofstream out(input);
    for (const std::string& line : lines) out << line << '\n';
  }
  const std::string command = std::string("'") + WELLCLEAR_NODE_EXE + "' '" + WELLCLEAR_PEER_JS +
                              "' '" + WELLCLEAR_PEER_DIR + "' " + mode + " " + extra + " < '" +
                              input.string() + "'";
  FILE* pipe = ::popen(command.c_str(), "r");
  if (pipe == nullptr) throw std::runtime_error("popen failed: " + command);
  std::string output;
  std::array<char, 65536> buffer;
  std::size_t n;
  while ((n = std::fread(buffer.data(), 1, buffer.size(), pipe)) > 0)
    output.append(buffer.data(), n);
  const int status = ::pclose(pipe);
  std::filesystem::remove_all(dir);
  if (status != 0) {
    throw std::runtime_error("peer failed (status " + std::to_string(status) + "): " + command +
                             " (did tests/mavlink/peer/setup.sh run?)");
  }
  std::vector<std::string> result;
  std::istringstream stream(output);
  for (std::string line; std::getline(stream, line);) result.push_back(line);
  if (result.size() != lines.size()) throw std::runtime_error("peer answered too few lines");
  return result;
}

// ---- a message's fields to and from the peer's JSON, through Wire<Msg> ----

template <class T>
json FieldToJson(const T& value) {
  if constexpr (std::is_same_v<T, std::array<char, 9>>) {
    std::string text;
    for (const char c : value) {
      if (c == '\0') break;
      text.push_back(c);
    }
    return text;
  } else if constexpr (detail::ElementOf<T>::count != 0) {
    json array = json::array();
    for (const auto& element : value) array.push_back(FieldToJson(element));
    return array;
  } else if constexpr (sizeof(T) == 8) {
    return std::to_string(value);
  } else if constexpr (std::is_floating_point_v<T>) {
    return static_cast<double>(value);  // exact: every float is a double
  } else {
    return static_cast<std::int64_t>(value);
  }
}

template <class T>
void FieldFromJson(const json& j, T& value) {
  if constexpr (std::is_same_v<T, std::array<char, 9>>) {
    value = {};
    const std::string text = j.get<std::string>();
    for (std::size_t i = 0; i < text.size() && i < value.size(); ++i) value[i] = text[i];
  } else if constexpr (detail::ElementOf<T>::count != 0) {
    for (std::size_t i = 0; i < value.size(); ++i) FieldFromJson(j.at(i), value[i]);
  } else if constexpr (sizeof(T) == 8) {
    value = static_cast<T>(std::stoull(j.get<std::string>()));
  } else if constexpr (std::is_floating_point_v<T>) {
    value = static_cast<T>(j.get<double>());
  } else {
    value = static_cast<T>(j.get<std::int64_t>());
  }
}

template <class Msg>
json ToJson(const Msg& msg) {
  json fields = json::object();
  std::apply(
      [&](const auto&... f) {
        ((fields[std::string(f.name)] = FieldToJson(msg.*(f.member))), ...);
      },
      Wire<Msg>::fields);
  return fields;
}

template <class Msg>
Msg FromJson(const json& fields) {
  Msg msg;
  std::apply(
      [&](const auto&... f) {
        (FieldFromJson(fields.at(std::string(f.name)), msg.*(f.member)), ...);
      },
      Wire<Msg>::fields);
  return msg;
}

// Bit-exact (floats compared by their bits, -0 and +0 differ).
template <class Msg>
bool SameBits(const Msg& a, const Msg& b) {
  std::array<std::uint8_t, kFullLength<Msg>> pa{}, pb{};
  WritePayload(a, pa.data());
  WritePayload(b, pb.data());
  return pa == pb;
}

template <class F>
void ForEachSample(F&& f) {
  std::apply([&](const auto&... m) { (f(m, false), ...); }, testing::Full());
  std::apply([&](const auto&... m) { (f(m, true), ...); }, testing::TrailingZeros());
}

bool AllZero(const Bytes& frame, std::size_t header_length) {
  const std::size_t length = frame[1];
  for (std::size_t i = 0; i < length; ++i) {
    if (frame[header_length + i] != 0) return false;
  }
  return true;
}

TEST(NodeMavlinkPeer, GivenEveryMessageEncodedHereThenNodeDecodesItFieldForField) {
  std::vector<std::string> lines;
  std::vector<std::function<void(const json&)>> checks;
  std::uint8_t sequence = 0;
  ForEachSample([&](const auto& msg, bool trailing_zeros) {
    using Msg = std::remove_cvref_t<decltype(msg)>;
    for (const int version : {2, 1}) {
      Bytes frame;
      const FrameHeader header{sequence++, 7, 190};
      if (version == 2)
        Encode(header, msg, frame);
      else
        EncodeV1(header, msg, frame);
      lines.push_back(ToHex(frame));
      checks.push_back([msg, header, frame, version, trailing_zeros](const json& answer) {
        SCOPED_TRACE(std::string(Msg::kName) + " v" + std::to_string(version) +
                     (trailing_zeros ? " trailing zeros" : " full") + " " + ToHex(frame));
        ASSERT_EQ(answer.at("messages").size(), 1U) << answer.dump();
        const json& m = answer["messages"][0];
        EXPECT_EQ(m["msgid"], Msg::kId);
        EXPECT_EQ(m["version"], version);
        EXPECT_EQ(m["seq"], header.sequence);
        EXPECT_EQ(m["sysid"], header.system_id);
        EXPECT_EQ(m["compid"], header.component_id);
        EXPECT_EQ(m["payload_length"], frame[1]);
        Msg expected = msg;
        if (version == 1) {  // MAVLink 1 carries no extension fields: zero there
          std::array<std::uint8_t, kFullLength<Msg>> payload{};
          WritePayload(msg, payload.data());
          std::fill(payload.begin() + kBaseLength<Msg>, payload.end(), 0);
          expected = ReadPayload<Msg>(payload.data());
        }
        const Msg decoded = FromJson<Msg>(m["fields"]);
        EXPECT_TRUE(SameBits(decoded, expected))
            << "node: " << m["fields"].dump() << "\nours: " << ToJson(expected).dump();
      });
    }
  });
  const auto answers = RunPeer("decode", lines);
  for (std::size_t i = 0; i < answers.size(); ++i) checks[i](json::parse(answers[i]));
}

TEST(NodeMavlinkPeer, GivenEveryMessageEncodedByNodeThenItDecodesHereAndReencodesToTheSameBytes) {
  std::vector<std::string> requests;
  std::vector<std::function<void(const Bytes&)>> checks;
  std::uint8_t sequence = 100;
  int known_differences = 0;
  ForEachSample([&](const auto& msg, bool trailing_zeros) {
    using Msg = std::remove_cvref_t<decltype(msg)>;
    for (const int version : {2, 1}) {
      const FrameHeader header{sequence++, 3, 1};
      requests.push_back(json{
          {"msgid", Msg::kId},
          {"version", version},
          {"seq", header.sequence},
          {"sysid", header.system_id},
          {"compid", header.component_id},
          {"fields",
           ToJson(msg)}}.dump());
      checks.push_back(
          [msg, header, version, trailing_zeros, &known_differences](const Bytes& node) {
            SCOPED_TRACE(std::string(Msg::kName) + " v" + std::to_string(version) +
                         (trailing_zeros ? " trailing zeros" : " full") + " node: " + ToHex(node));
            Parser parser;
            std::vector<Received> received;
            parser.Parse(node, [&](const Received& r) { received.push_back(r); });
            ASSERT_EQ(received.size(), 1U) << "bad crc " << parser.stats().bad_crc;
            EXPECT_EQ(received[0].header.version, version);
            EXPECT_EQ(received[0].header.sequence, header.sequence);
            EXPECT_EQ(received[0].header.system_id, header.system_id);
            EXPECT_EQ(received[0].header.component_id, header.component_id);
            ASSERT_TRUE(std::holds_alternative<Msg>(received[0].message));
            const Msg& decoded = std::get<Msg>(received[0].message);
            Bytes ours;
            if (version == 2)
              Encode(header, decoded, ours);
            else
              EncodeV1(header, decoded, ours);
            if (version == 2) {
              EXPECT_TRUE(SameBits(decoded, msg)) << ToJson(decoded).dump();
              if (ours != node && AllZero(ours, kHeaderLengthV2) && ours[1] == 1 && node[1] == 0) {
                ++known_differences;  // difference 1
                return;
              }
              EXPECT_EQ(ToHex(ours), ToHex(node));
              return;
            }
            // MAVLink 1: node-mavlink writes the extensions too (difference 2).
            std::array<std::uint8_t, kFullLength<Msg>> base{};
            WritePayload(msg, base.data());
            std::fill(base.begin() + kBaseLength<Msg>, base.end(), 0);
            if (kBaseLength<Msg> != kFullLength<Msg>) {
              EXPECT_EQ(node[1], kFullLength<Msg>) << "node-mavlink's MAVLink 1 length changed";
              EXPECT_TRUE(SameBits(decoded, msg));  // the extensions came across anyway
              ++known_differences;
              return;
            }
            EXPECT_TRUE(SameBits(decoded, ReadPayload<Msg>(base.data())));
            EXPECT_EQ(ToHex(ours), ToHex(node));
          });
    }
  });
  const auto answers = RunPeer("encode", requests);
  for (std::size_t i = 0; i < answers.size(); ++i) checks[i](FromHex(answers[i]));
  // ExtendedSysState all zero (1); SYS_STATUS, COMMAND_ACK, GPS_GLOBAL_ORIGIN,
  // HOME_POSITION in MAVLink 1, twice each (2).
  EXPECT_EQ(known_differences, 1 + 2 * 4);
}

// ---- damaged streams -------------------------------------------------------

std::vector<std::string> OursOf(const Bytes& stream, ParserStats* stats = nullptr) {
  Parser parser;
  std::vector<std::string> out;
  parser.Parse(stream, [&](const Received& r) {
    out.push_back(std::to_string(r.header.message_id) + "/" + std::to_string(r.header.sequence) +
                  "/v" + std::to_string(r.header.version));
  });
  parser.Finish();
  while (auto r = parser.Next()) {
    out.push_back(std::to_string(r->header.message_id) + "/" + std::to_string(r->header.sequence) +
                  "/v" + std::to_string(r->header.version));
  }
  if (stats != nullptr) *stats = parser.stats();
  return out;
}

std::vector<std::string> NodesOf(const json& answer) {
  std::vector<std::string> out;
  for (const json& m : answer["messages"]) {
    out.push_back(std::to_string(m["msgid"].get<int>()) + "/" +
                  std::to_string(m["seq"].get<int>()) + "/v" +
                  std::to_string(m["version"].get<int>()));
  }
  return out;
}

Bytes ManyFrames(std::uint8_t first_sequence, int count) {
  Bytes stream;
  std::uint8_t sequence = first_sequence;
  for (int i = 0; i < count; ++i) {
    ForEachSample([&](const auto& msg, bool) {
      if (i % 2 == 0)
        Encode(FrameHeader{sequence++, 1, 1}, msg, stream);
      else if (sequence % 5 == 0)
        EncodeV1(FrameHeader{sequence++, 1, 1}, msg, stream);
      else
        Encode(FrameHeader{sequence++, 1, 1}, msg, stream);
    });
  }
  return stream;
}

TEST(NodeMavlinkPeer, GivenCorruptedAndTruncatedStreamsThenBothKeepAndDropTheSameFrames) {
  std::vector<Bytes> streams;
  std::vector<std::string> names;
  const Bytes clean = ManyFrames(0, 4);  // 96 frames, distinct sequence numbers
  streams.push_back(clean);
  names.push_back("clean");
  Bytes cut = clean;
  cut.resize(cut.size() - 5);
  streams.push_back(cut);
  names.push_back("cut short");
  Bytes garbage;
  std::mt19937 random(20260722);
  for (int i = 0; i < 300; ++i) garbage.push_back(static_cast<std::uint8_t>(random()));
  Bytes with_garbage = garbage;
  with_garbage.insert(with_garbage.end(), clean.begin(), clean.end());
  with_garbage.insert(with_garbage.end(), garbage.begin(), garbage.end());
  streams.push_back(with_garbage);
  names.push_back("random bytes around");
  // Single-byte corruptions and deletions at random places.
  for (int trial = 0; trial < 60; ++trial) {
    Bytes damaged = clean;
    const int edits = 1 + trial % 4;
    for (int e = 0; e < edits; ++e) {
      const std::size_t at = random() % damaged.size();
      if (trial % 3 == 2)
        damaged.erase(damaged.begin() + static_cast<std::ptrdiff_t>(at));
      else
        damaged[at] ^= static_cast<std::uint8_t>(1U << (random() % 8));
    }
    streams.push_back(damaged);
    names.push_back("damaged #" + std::to_string(trial));
  }
  std::vector<std::string> lines;
  for (const Bytes& s : streams) lines.push_back(ToHex(s));
  // node-mavlink knows every id of every dialect and checks their CRC, we
  // skip unknown ids by length: the same ids for both, so that the framing
  // logic is what is compared.
  const auto answers = RunPeer("decode", lines, "0,1,32,33,49,76,77,84,85,242,245,246");
  int known = 0;
  for (std::size_t i = 0; i < streams.size(); ++i) {
    SCOPED_TRACE(names[i]);
    const json answer = json::parse(answers[i]);
    ParserStats stats;
    const auto ours = OursOf(streams[i], &stats);
    const auto nodes = NodesOf(answer);
    // Differences 3 and 4: node keeps signed frames and frames with unknown
    // incompat flags; we drop them (and resynchronise at the next STX after
    // an unknown flag on an unknown id, where node skips by the length).
    if (stats.signed_skipped + stats.incompatible > 0) {
      ++known;
      for (const std::string& m : ours) {
        EXPECT_NE(std::find(nodes.begin(), nodes.end(), m), nodes.end()) << m << " only ours";
      }
      std::cout << names[i] << ": known difference (signed " << stats.signed_skipped
                << ", incompatible " << stats.incompatible << "): ours " << ours.size()
                << " messages, node " << nodes.size() << "\n";
      continue;
    }
    EXPECT_EQ(ours, nodes) << "ours bad_crc " << stats.bad_crc << " unknown " << stats.unknown_id
                           << "; node invalid " << answer["invalid"] << " unknown "
                           << answer["unknown"];
    EXPECT_EQ(stats.unknown_id, answer["unknown"].get<std::uint64_t>());
    EXPECT_EQ(stats.bad_crc, answer["invalid"].get<std::uint64_t>());
  }
  EXPECT_EQ(OursOf(clean).size(), 96U);
  RecordProperty("streams_with_known_differences", known);
}

TEST(NodeMavlinkPeer, GivenASignedFrameThenNodeAcceptsItAndWeSkipIt) {
  Bytes frame;
  Encode(FrameHeader{9, 1, 1}, std::get<Heartbeat>(testing::Full()), frame);
  frame[2] = kIncompatFlagSigned;
  const std::size_t checked = frame.size() - kChecksumLength;
  const std::uint16_t crc = CrcAccumulate(
      Heartbeat::kCrcExtra, Crc16(std::span<const std::uint8_t>(frame).subspan(1, checked - 1)));
  frame[checked] = static_cast<std::uint8_t>(crc & 0xFF);
  frame[checked + 1] = static_cast<std::uint8_t>(crc >> 8);
  for (std::size_t i = 0; i < kSignatureLength; ++i) frame.push_back(static_cast<std::uint8_t>(i));
  const json answer = json::parse(RunPeer("decode", {ToHex(frame)})[0]);
  ASSERT_EQ(answer["messages"].size(), 1U);
  EXPECT_TRUE(answer["messages"][0]["signed"].get<bool>());
  ParserStats stats;
  EXPECT_TRUE(OursOf(frame, &stats).empty());
  EXPECT_EQ(stats.signed_skipped, 1U);
}

}  // namespace
}  // namespace wellclear::mavlink
