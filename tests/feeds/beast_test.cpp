// Beast binary (port 30005) and AVR text (port 30002) framing.
#include "wellclear/feeds/beast.hpp"

#include <gtest/gtest.h>
#include <string>
#include <vector>

#include "mode_s_encoder.hpp"

#include "wellclear/feeds/mode_s.hpp"

namespace wellclear::feeds {
namespace {

namespace enc = encoder;

std::vector<RawFrame> Split(BeastSplitter& s, std::string_view bytes) {
  std::vector<RawFrame> out;
  s.Feed(bytes, [&](const RawFrame& f) { out.push_back(f); });
  return out;
}

std::string Bytes(std::initializer_list<int> list) {
  std::string s;
  for (const int b : list) s += static_cast<char>(b);
  return s;
}

void ExpectSame(const RawFrame& a, const RawFrame& b) {
  EXPECT_EQ(a.type, b.type);
  EXPECT_EQ(a.timestamp, b.timestamp);
  EXPECT_EQ(a.signal, b.signal);
  EXPECT_EQ(a.mlat, b.mlat);
  ASSERT_EQ(a.length, b.length);
  for (std::size_t i = 0; i < a.length; ++i) EXPECT_EQ(a.bytes[i], b.bytes[i]) << i;
}

const enc::LongFrame kIdent = enc::EncodeIdentification(0x4840D6, "KLM1023");

TEST(Beast, LongFrameWithTimestampAndSignal) {
  BeastSplitter s;
  const auto frames = Split(s, enc::ToBeast(kIdent, 0x0123456789AB, 0x42));
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(frames[0].type, '3');
  EXPECT_EQ(frames[0].timestamp, 0x0123456789ABu);
  EXPECT_EQ(frames[0].signal, 0x42);
  EXPECT_FALSE(frames[0].mlat);
  ASSERT_EQ(frames[0].length, 14);
  EXPECT_TRUE(std::equal(kIdent.begin(), kIdent.end(), frames[0].payload().begin()));
}

TEST(Beast, EscapedBytesAreUndoubled) {
  // 0x1A in the timestamp, the signal and the payload: each sent twice.
  const std::vector<std::uint8_t> payload = {0x1A, 0x00, 0x1A, 0x1A, 0x05, 0x06, 0x1A};
  const std::string wire = enc::ToBeast(payload, 0x1A1A00001A00, 0x1A);
  EXPECT_EQ(wire.size(), 2 + 6 + 1 + 7 + 8u);  // eight 0x1A doubled
  BeastSplitter s;
  const auto frames = Split(s, wire);
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(frames[0].type, '2');
  EXPECT_EQ(frames[0].timestamp, 0x1A1A00001A00u);
  EXPECT_EQ(frames[0].signal, 0x1A);
  EXPECT_TRUE(std::equal(payload.begin(), payload.end(), frames[0].payload().begin()));
}

TEST(Beast, ModeAcFrame) {
  BeastSplitter s;
  const std::vector<std::uint8_t> ac = {0x12, 0x34};
  const auto frames = Split(s, enc::ToBeast(ac, 7));
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(frames[0].type, '1');
  EXPECT_EQ(frames[0].length, 2);
  EXPECT_EQ(s.counters().mode_ac, 1);
}

TEST(Beast, MlatTimestampMarksTheFrame) {
  BeastSplitter s;
  const auto frames = Split(s, enc::ToBeast(kIdent, 0xFF004D4C4154) + enc::ToBeast(kIdent, 5));
  ASSERT_EQ(frames.size(), 2u);
  EXPECT_TRUE(frames[0].mlat);
  EXPECT_FALSE(frames[1].mlat);
  EXPECT_EQ(s.counters().mlat, 1);
}

TEST(Beast, ReceiverIdAndUnknownTypesAreSkippedAndCounted) {
  BeastSplitter s;
  // readsb: 0x1A 0xE3 and 8 id bytes (a 0x1A in it doubled), then the frame.
  const std::string id = Bytes({0x1A, 0xE3, 1, 2, 0x1A, 0x1A, 4, 5, 6, 7, 8});
  // A status frame '4' with a doubled 0x1A in its body.
  const std::string status = Bytes({0x1A, '4', 0, 0, 0x1A, 0x1A, 0, 0, 0, 9, 9});
  const auto frames = Split(s, id + enc::ToBeast(kIdent, 1) + status + enc::ToBeast(kIdent, 2));
  ASSERT_EQ(frames.size(), 2u);
  EXPECT_EQ(frames[1].timestamp, 2u);
  EXPECT_EQ(s.counters().receiver_id, 1);
  EXPECT_EQ(s.counters().unknown_type, 1);
  EXPECT_EQ(s.counters().broken, 0);
}

TEST(Beast, GarbageAndCutFramesResync) {
  BeastSplitter s;
  std::string wire = "garbage!";
  wire += enc::ToBeast(kIdent, 3).substr(0, 10);  // cut short by the next frame's 0x1A
  wire += enc::ToBeast(kIdent, 4);
  const auto frames = Split(s, wire);
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(frames[0].timestamp, 4u);
  EXPECT_EQ(s.counters().broken, 1);
  EXPECT_EQ(s.counters().garbage_bytes, 8);
}

// A broken frame and a run of garbage are handed out with their reason and
// its count so far, for the feed's rate-limited log.
TEST(Beast, BrokenFramesAndGarbageRunsAreHandedOutForTheLog) {
  std::vector<std::pair<BeastError, std::int64_t>> got;
  BeastSplitter s([&](const BeastError& e, std::int64_t n) { got.emplace_back(e, n); });
  std::string wire = "garbage!";
  wire += enc::ToBeast(kIdent, 3).substr(0, 10);  // cut short by the next frame's 0x1A
  wire += enc::ToBeast(kIdent, 4);
  wire += "xy";
  wire += enc::ToBeast(kIdent, 5);
  const auto frames = Split(s, wire);
  ASSERT_EQ(frames.size(), 2u);
  ASSERT_EQ(got.size(), 3u);
  EXPECT_EQ(got[0].first.reason, BeastReject::kGarbage);
  EXPECT_EQ(got[0].first.message, "8 bytes outside any frame before a 0x1A");
  EXPECT_EQ(got[0].second, 1);
  EXPECT_EQ(got[1].first.reason, BeastReject::kBroken);
  EXPECT_EQ(got[1].first.message, "type '3' frame cut short after 8 of 21 bytes by a 0x1A");
  EXPECT_EQ(got[1].second, 1);
  EXPECT_EQ(got[2].first.reason, BeastReject::kGarbage);
  EXPECT_EQ(got[2].second, 2);
  EXPECT_EQ(s.counters().garbage_runs, 2);
  EXPECT_EQ(s.counters().garbage_bytes, 10);
  EXPECT_STREQ(BeastRejectName(BeastReject::kBroken), "beast_broken");
  EXPECT_STREQ(BeastRejectName(BeastReject::kGarbage), "beast_garbage");
}

TEST(Beast, EverySplitGivesTheSameFrames) {
  std::string wire = Bytes({0x00, 0x1A, 0x1A, 0x33});  // garbage, an escaped byte outside frames
  wire += Bytes({0x1A, 0xE3, 0, 0, 0, 0, 0, 0, 0x1A, 0x1A, 1});
  wire += enc::ToBeast(kIdent, 0x1A, 0x1A);
  wire += enc::ToBeast(std::vector<std::uint8_t>{0x1A, 0x1A}, 0xFF004D4C4154);
  wire += enc::ToBeast(enc::EncodeSurveillanceReply(4, 0x1A1A1A, 0x1A1A), 99);
  wire += Bytes({0x1A, 'P', 1, 2, 3});
  wire += enc::ToBeast(enc::EncodeAirbornePosition(0x1A2B3C, 52.0, 4.0, 1000, true), 12345);
  BeastSplitter whole;
  const auto expected = Split(whole, wire);
  ASSERT_EQ(expected.size(), 4u);
  for (std::size_t cut = 0; cut <= wire.size(); ++cut) {
    BeastSplitter s;
    auto got = Split(s, std::string_view(wire).substr(0, cut));
    for (const auto& f : Split(s, std::string_view(wire).substr(cut))) got.push_back(f);
    ASSERT_EQ(got.size(), expected.size()) << "cut " << cut;
    for (std::size_t i = 0; i < got.size(); ++i) ExpectSame(got[i], expected[i]);
    EXPECT_EQ(s.counters().receiver_id, 1);
    EXPECT_EQ(s.counters().unknown_type, 1);
  }
  BeastSplitter bytewise;
  std::vector<RawFrame> got;
  for (const char c : wire) {
    for (const auto& f : Split(bytewise, std::string_view(&c, 1))) got.push_back(f);
  }
  ASSERT_EQ(got.size(), expected.size());
  for (std::size_t i = 0; i < got.size(); ++i) ExpectSame(got[i], expected[i]);
}

TEST(Beast, RestartDropsAPartialFrame) {
  BeastSplitter s;
  const std::string wire = enc::ToBeast(kIdent, 1);
  EXPECT_TRUE(Split(s, wire.substr(0, 12)).empty());
  s.Restart();
  EXPECT_TRUE(Split(s, wire.substr(12)).empty());
  EXPECT_EQ(Split(s, wire).size(), 1u);
}

TEST(Beast, FramesDecodeEndToEnd) {
  std::vector<AircraftReport> reports;
  ModeSDecoder decoder(
      {}, [&](const AircraftReport& r) { reports.push_back(r); }, nullptr);
  BeastSplitter s;
  const StampNs t = 1'700'000'000 * kNsPerSecond;
  std::string wire = enc::ToBeast(kIdent, 1);
  wire += enc::ToBeast(enc::EncodeAirbornePosition(0x4840D6, 52.2572, 3.91937, 38000, true), 2);
  wire += enc::ToBeast(enc::EncodeAirbornePosition(0x4840D6, 52.2572, 3.91937, 38000, false), 3);
  s.Feed(wire, [&](const RawFrame& f) { decoder.Decode(f.payload(), t, f.mlat); });
  ASSERT_EQ(reports.size(), 1u);
  EXPECT_EQ(reports[0].callsign, "KLM1023");
  EXPECT_NEAR(reports[0].latitude_deg, 52.2572, 1e-4);
  EXPECT_EQ(reports[0].altitude_ft, 38000.0);
}

// --- AVR ---------------------------------------------------------------------

RawFrame Avr(std::string_view line) {
  auto r = ParseAvrLine(line);
  if (std::holds_alternative<AvrReject>(r)) {
    ADD_FAILURE() << "refused: " << line;
    return {};
  }
  return std::get<RawFrame>(r);
}

AvrReject AvrRefused(std::string_view line) {
  auto r = ParseAvrLine(line);
  if (std::holds_alternative<RawFrame>(r)) {
    ADD_FAILURE() << "accepted: " << line;
    return AvrReject::kLength;
  }
  return std::get<AvrReject>(r);
}

TEST(Avr, StarLine) {
  const RawFrame f = Avr("*8D4840D6202CC371C32CE0576098;");
  EXPECT_EQ(f.type, '3');
  EXPECT_EQ(f.timestamp, 0u);
  ASSERT_EQ(f.length, 14);
  EXPECT_TRUE(std::equal(kIdent.begin(), kIdent.end(), f.bytes.begin()));
  EXPECT_EQ(Avr("*5d4ca2d4000000;").length, 7);  // lower case, short
}

TEST(Avr, TimestampedLines) {
  const RawFrame at = Avr(enc::ToAvrTimestamped(kIdent, 0x03BA2A7C1DD1));
  EXPECT_EQ(at.timestamp, 0x03BA2A7C1DD1u);
  EXPECT_EQ(at.length, 14);
  EXPECT_TRUE(Avr("@FF004D4C4154" + enc::Hex(kIdent) + ";").mlat);
  const RawFrame lt = Avr("<03BA2A7C1DD1C85D4CA7F9A0B84B;");
  EXPECT_EQ(lt.timestamp, 0x03BA2A7C1DD1u);
  EXPECT_EQ(lt.signal, 0xC8);
  EXPECT_EQ(lt.length, 7);
}

TEST(Avr, RefusedLines) {
  EXPECT_EQ(AvrRefused("%8D4840D6202CC371C32CE0576098;"), AvrReject::kUnknownPrefix);
  EXPECT_EQ(AvrRefused("*8D4840D6202CC371C32CE0576098"), AvrReject::kNoTerminator);
  EXPECT_EQ(AvrRefused("*8D4840D6202CC371C32CE05760;"), AvrReject::kLength);
  EXPECT_EQ(AvrRefused("*1234;"), AvrReject::kLength);  // Mode A/C not taken
  EXPECT_EQ(AvrRefused("*8D4840D6202CC371C32CE05760XY;"), AvrReject::kHexDigit);
  EXPECT_EQ(AvrRefused("@0123" + enc::Hex(kIdent) + ";"), AvrReject::kLength);
}

TEST(Avr, SplitterHandlesCrLfAnySplitAndOverlongLines) {
  const std::string wire = "*8D4840D6202CC371C32CE0576098;\r\n" + enc::ToAvr(kIdent) + "\r" +
                           std::string(500, 'x') + "\n" + "bad;\n" +
                           enc::ToAvrTimestamped(kIdent, 77) + "\n";
  for (std::size_t cut = 0; cut <= wire.size(); ++cut) {
    AvrSplitter s;
    std::vector<RawFrame> got;
    auto keep = [&](const RawFrame& f) { got.push_back(f); };
    s.Feed(std::string_view(wire).substr(0, cut), keep);
    s.Feed(std::string_view(wire).substr(cut), keep);
    ASSERT_EQ(got.size(), 3u) << cut;
    EXPECT_EQ(got[2].timestamp, 77u);
    EXPECT_EQ(s.counters().lines, 5);
    EXPECT_EQ(s.counters().rejected[static_cast<std::size_t>(AvrReject::kLength)], 1);
    EXPECT_EQ(s.counters().rejected[static_cast<std::size_t>(AvrReject::kUnknownPrefix)], 1);
  }
  EXPECT_STREQ(AvrRejectName(AvrReject::kHexDigit), "hex_digit");
}

TEST(Avr, RefusedLinesAreHandedOutForTheLogPrintable) {
  std::vector<std::pair<AvrError, std::int64_t>> got;
  AvrSplitter s([&](const AvrError& e, std::int64_t n) { got.emplace_back(e, n); });
  s.Feed("bad;\n*12\x01;\n" + std::string(100, 'x') + "\nugly;\n", nullptr);
  ASSERT_EQ(got.size(), 4u);
  EXPECT_EQ(got[0].first.reason, AvrReject::kUnknownPrefix);
  EXPECT_EQ(got[0].first.message, "line 'bad;'");
  EXPECT_EQ(got[1].first.reason, AvrReject::kLength);
  EXPECT_EQ(got[1].first.message, "line '*12?;'");
  EXPECT_EQ(got[2].first.reason, AvrReject::kLength);
  EXPECT_EQ(got[2].first.message, "line over 64 bytes: ...");
  EXPECT_EQ(got[2].second, 2);
  EXPECT_EQ(got[3].second, 2);  // the second unknown prefix
}

}  // namespace
}  // namespace wellclear::feeds
