// ASTERIX CAT048 (Ed. 1.32) and CAT034 (Ed. 1.29) over UDP: hand-made
// records from the item layouts, round trips through the test encoder,
// every length class skipped, and the decoder's refusals and counters.
//
// Checked against an independent implementation: Wireshark's ASTERIX
// dissector, TShark 4.0.17 (Debian 4.0.17-0+deb12u3). The scratch program
// /tmp/asterix_peer/make_pcap.cpp (not part of the build) writes, with this
// file's encoder, a classic pcap of 3 UDP datagrams to 127.0.0.1:8600: a
// CAT034 north marker (with I034/041, /120) and sector crossing; a CAT048
// record with every item the decoder reads plus skipped items of each
// length class (I048/130 compound with all 7 subfields, /250 repetitive
// 2 × 8, /170 extended, /030 repetitive FX, /042 and /260 fixed, /120
// compound with a repetitive subfield, SP explicit; FSPEC of 4 octets);
// and two CAT048 records plus a CAT034 block in one datagram.
// /tmp/asterix_peer/compare.py decodes the same payloads with
// AsterixDecoder (/tmp/asterix_peer/dump.cpp) and compares them field by
// field with `tshark -r asterix.pcap -d udp.port==8600,asterix -T ek`:
// 60 field lists, all equal — SAC/SIC, time of day, TYP/SIM/SPI/RAB/TST/
// FOE-FRI, RHO/THETA, Mode-3/A code and V/G/L, FL and V/G, aircraft
// address, callsign (Wireshark keeps the trailing spaces), track number,
// ground speed/heading, CAT034 message type, sector number, rotation
// period, I034/120 height/latitude/longitude — except one, on purpose:
// a negative flight level. Ed. 1.32 makes I048/090 FL "signed quantity"
// (two's complement); Wireshark 4.0 follows the unsigned transcription of
// Ed. 1.27–1.31, so FL −12.25 (0x3FCF) shows as 4083.75 there. We keep the
// two's complement: no transponder reports FL 2048 or more, and near-ground
// negative levels do occur. Wireshark walked every item the same way (no
// expert info, no malformed packet).
#include "wellclear/feeds/asterix.hpp"

#include <gtest/gtest.h>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "asterix_encoder.hpp"

namespace wellclear::feeds {
namespace {

namespace enc = asterix_encoder;
using Bytes = std::vector<std::uint8_t>;

constexpr double kTimeLsb = 1.0 / 128.0;          // I048/140, I034/030
constexpr double kRhoLsb = 1.0 / 256.0;           // I048/040
constexpr double kAngleLsb = 360.0 / 65536.0;     // I048/040, /200
constexpr double kSpeedLsbKt = 3600.0 / 16384.0;  // I048/200, 2^-14 NM/s in kt

struct Harness {
  std::vector<AsterixPlot> plots;
  std::vector<AsterixServiceMessage> services;
  std::vector<std::pair<AsterixError, std::int64_t>> rejects;
  AsterixDecoder decoder{
      [this](const AsterixPlot& p) { plots.push_back(p); },
      [this](const AsterixServiceMessage& m) { services.push_back(m); },
      [this](const AsterixError& e, std::int64_t n) { rejects.emplace_back(e, n); }};
  void Feed(const Bytes& datagram, StampNs t = 1'000) { decoder.Feed(datagram, t); }
  std::int64_t Rejected(AsterixReject r) const {
    return decoder.counters().rejected[static_cast<std::size_t>(r)];
  }
};

AsterixPlot FullPlot() {
  AsterixPlot p;
  p.sac = 25;
  p.sic = 201;
  p.time_of_day_s = 45296.5;  // 12:34:56.5
  AsterixTargetDescriptor d;
  d.type = AsterixTargetType::kModeSRollCall;
  d.spi = true;
  d.octets = 2;
  d.foe_fri = 3;
  d.test = true;
  p.descriptor = d;
  p.rho_nm = 42.25;
  p.theta_deg = 123.4;
  p.mode3a = AsterixMode3A{07531, false, false, true};
  p.flight_level = AsterixFlightLevel{35.75, false, true};
  p.address = 0x3C6DD5;
  p.callsign = "DLH4TK";
  p.track_number = 3210;
  p.ground_speed_kt = 96.0;
  p.heading_deg = 271.5;
  return p;
}

void ExpectSamePlot(const AsterixPlot& got, const AsterixPlot& want) {
  EXPECT_EQ(got.sac, want.sac);
  EXPECT_EQ(got.sic, want.sic);
  ASSERT_TRUE(got.time_of_day_s);
  EXPECT_NEAR(*got.time_of_day_s, *want.time_of_day_s, kTimeLsb / 2);
  ASSERT_TRUE(got.descriptor);
  EXPECT_EQ(got.descriptor->type, want.descriptor->type);
  EXPECT_EQ(got.descriptor->simulated, want.descriptor->simulated);
  EXPECT_EQ(got.descriptor->spi, want.descriptor->spi);
  EXPECT_EQ(got.descriptor->test, want.descriptor->test);
  EXPECT_EQ(got.descriptor->foe_fri, want.descriptor->foe_fri);
  EXPECT_EQ(got.descriptor->octets, want.descriptor->octets);
  ASSERT_TRUE(got.rho_nm && got.theta_deg);
  EXPECT_NEAR(*got.rho_nm, *want.rho_nm, kRhoLsb / 2);
  EXPECT_NEAR(*got.theta_deg, *want.theta_deg, kAngleLsb / 2);
  ASSERT_TRUE(got.mode3a);
  EXPECT_EQ(got.mode3a->code, want.mode3a->code);
  EXPECT_EQ(got.mode3a->smoothed, want.mode3a->smoothed);
  ASSERT_TRUE(got.flight_level);
  EXPECT_DOUBLE_EQ(got.flight_level->flight_level, want.flight_level->flight_level);
  EXPECT_EQ(got.flight_level->garbled, want.flight_level->garbled);
  EXPECT_EQ(got.address, want.address);
  EXPECT_EQ(got.callsign, want.callsign);
  EXPECT_EQ(got.track_number, want.track_number);
  ASSERT_TRUE(got.ground_speed_kt && got.heading_deg);
  EXPECT_NEAR(*got.ground_speed_kt, *want.ground_speed_kt, kSpeedLsbKt / 2);
  EXPECT_NEAR(*got.heading_deg, *want.heading_deg, kAngleLsb / 2);
}

AsterixServiceMessage NorthMarker() {
  AsterixServiceMessage m;
  m.sac = 25;
  m.sic = 201;
  m.type = static_cast<std::uint8_t>(AsterixServiceType::kNorthMarker);
  m.time_of_day_s = 45290.0;
  m.rotation_period_s = 4.0;
  m.source_height_m = 312;
  m.source_latitude_deg = 50.0379;
  m.source_longitude_deg = 8.5622;
  return m;
}

// --- the UAPs ---------------------------------------------------------------

TEST(AsterixUap, HasTheFrnsOfTheSpecifications) {
  const auto uap48 = AsterixUap(kAsterixCat048);
  ASSERT_EQ(uap48.size(), 28u);
  const char* order48[] = {"010", "140", "020", "040", "070", "090", "130", "220", "240", "250",
                           "161", "042", "200", "170", "210", "030", "080", "100", "110", "120",
                           "230", "260", "055", "050", "065", "060", "SP",  "RE"};
  for (std::size_t i = 0; i < uap48.size(); ++i) {
    EXPECT_EQ(uap48[i].name, std::string("I048/") + order48[i]) << "FRN " << i + 1;
  }
  const auto uap34 = AsterixUap(kAsterixCat034);
  ASSERT_EQ(uap34.size(), 14u);
  const char* order34[] = {"010", "000", "030", "020", "041", "050", "060",
                           "070", "100", "110", "120", "090", "RE",  "SP"};
  for (std::size_t i = 0; i < uap34.size(); ++i) {
    EXPECT_EQ(uap34[i].name, std::string("I034/") + order34[i]) << "FRN " << i + 1;
  }
  EXPECT_TRUE(AsterixUap(62).empty());
}

TEST(AsterixItemLength, FollowsEachLengthClass) {
  const auto uap = AsterixUap(kAsterixCat048);
  auto length = [&](int frn, const Bytes& b) {
    auto r = AsterixItemLength(uap[static_cast<std::size_t>(frn - 1)], b);
    if (auto* e = std::get_if<AsterixError>(&r)) {
      ADD_FAILURE() << e->message;
      return std::size_t{0};
    }
    return std::get<std::size_t>(r);
  };
  EXPECT_EQ(length(22, Bytes(7, 0xFF)), 7u);                      // /260 fixed 7
  EXPECT_EQ(length(3, Bytes{0x01, 0x01, 0x00, 0xFF}), 3u);        // /020 extended
  EXPECT_EQ(length(10, Bytes(1 + 16, 0x02)), 17u);                // /250: REP 2 × 8
  EXPECT_EQ(length(16, Bytes{0x03, 0x05, 0x06}), 3u);             // /030 repetitive FX
  EXPECT_EQ(length(27, Bytes{0x04, 1, 2, 3, 9}), 4u);             // SP explicit
  EXPECT_EQ(length(7, Bytes{0x82, 0xAA, 0xBB}), 3u);              // /130: SRL, APD
  EXPECT_EQ(length(7, Bytes{0xFE, 1, 2, 3, 4, 5, 6, 7, 9}), 8u);  // /130: all seven
  // /120: CAL (2) and RDS (REP 1 × 6).
  EXPECT_EQ(length(20, Bytes{0xC0, 0, 5, 1, 0, 1, 0, 2, 0, 3}), 10u);

  auto refused = [&](int frn, const Bytes& b) {
    auto r = AsterixItemLength(uap[static_cast<std::size_t>(frn - 1)], b);
    if (std::holds_alternative<std::size_t>(r)) {
      ADD_FAILURE() << "accepted";
      return AsterixReject::kValue;
    }
    return std::get<AsterixError>(r).reason;
  };
  EXPECT_EQ(refused(22, Bytes(6, 0)), AsterixReject::kItemOverrun);
  EXPECT_EQ(refused(3, Bytes{0x01, 0x01}), AsterixReject::kItemOverrun);
  EXPECT_EQ(refused(10, Bytes{0x02, 1, 2, 3}), AsterixReject::kItemOverrun);
  EXPECT_EQ(refused(27, Bytes{0x00}), AsterixReject::kExplicitLength);
  EXPECT_EQ(refused(28, Bytes{0x09, 1}), AsterixReject::kItemOverrun);
  EXPECT_EQ(refused(20, Bytes{0x20, 0}), AsterixReject::kUndefinedItem);  // /120 has 2 subfields
  EXPECT_EQ(refused(7, Bytes{0x80}), AsterixReject::kItemOverrun);
  // I034/050's subfields 2 and 3 are spare.
  EXPECT_EQ(AsterixItemLength(AsterixUap(kAsterixCat034)[5], Bytes{0x40, 0}).index(), 1u);
  EXPECT_EQ(std::get<std::size_t>(
                AsterixItemLength(AsterixUap(kAsterixCat034)[5], Bytes{0x94, 1, 2, 3, 4})),
            5u);  // COM, PSR, MDS (2 bytes)
}

// --- decoding ----------------------------------------------------------------

TEST(AsterixCat048, HandMadeRecordDecodesToItsFields) {
  // Given CAT048, LEN 14, FSPEC 0xF0 (010, 140, 020, 040):
  // SAC 25 SIC 201; time 0x356D4D; TYP 5 (roll-call), no FX; RHO 0x1A80, THETA 0x4000.
  const Bytes block = {0x30, 0x00, 0x0E, 0xF0, 0x19, 0xC9, 0x35,
                       0x6D, 0x4D, 0xA0, 0x1A, 0x80, 0x40, 0x00};
  Harness h;
  h.Feed(block, 777);
  ASSERT_EQ(h.plots.size(), 1u);
  const AsterixPlot& p = h.plots[0];
  EXPECT_EQ(p.sac, 25);
  EXPECT_EQ(p.sic, 201);
  EXPECT_DOUBLE_EQ(*p.time_of_day_s, 0x356D4D / 128.0);  // 27354.6015625 s
  EXPECT_EQ(p.descriptor->type, AsterixTargetType::kModeSRollCall);
  EXPECT_EQ(p.descriptor->octets, 1);
  EXPECT_DOUBLE_EQ(*p.rho_nm, 26.5);
  EXPECT_DOUBLE_EQ(*p.theta_deg, 90.0);
  EXPECT_FALSE(p.mode3a);
  EXPECT_FALSE(p.address);
  EXPECT_TRUE(p.callsign.empty());
  EXPECT_EQ(p.received_ns, 777);
  EXPECT_EQ(h.decoder.counters().rejected_total(), 0);
}

TEST(AsterixCat048, HandMadeIdentityItems) {
  // 070 = 0x2FA3: L set, code 07643; 090 = 0xFFF8 (V, G, FL −2); 161 = 0xF123
  // (spare bits set: TRN 0x123); 240 "KLM1023 " from Table 3-9 codes.
  const Bytes callsign = enc::Callsign("KLM1023");
  const Bytes record = enc::Record({{1, {1, 2}},
                                    {5, {0x2F, 0xA3}},
                                    {6, {0xFF, 0xF8}},
                                    {8, {0xAB, 0xCD, 0xEF}},
                                    {9, callsign},
                                    {11, {0xF1, 0x23}},
                                    {13, {0x00, 0x80, 0x80, 0x00}}});
  Harness h;
  h.Feed(enc::Block(48, {record}));
  ASSERT_EQ(h.plots.size(), 1u);
  const AsterixPlot& p = h.plots[0];
  EXPECT_EQ(p.mode3a->code, 07643);
  EXPECT_TRUE(p.mode3a->smoothed);
  EXPECT_FALSE(p.mode3a->not_validated);
  EXPECT_DOUBLE_EQ(p.flight_level->flight_level, -2.0);
  EXPECT_TRUE(p.flight_level->not_validated);
  EXPECT_TRUE(p.flight_level->garbled);
  EXPECT_EQ(*p.address, 0xABCDEFu);
  EXPECT_EQ(p.callsign, "KLM1023");
  EXPECT_EQ(*p.track_number, 0x123);
  EXPECT_DOUBLE_EQ(*p.ground_speed_kt, 128.0 / 16384.0 * 3600.0);  // 28.125 kt
  EXPECT_DOUBLE_EQ(*p.heading_deg, 180.0);
  EXPECT_FALSE(p.time_of_day_s);
}

TEST(AsterixCat048, EncodedPlotRoundTrips) {
  const AsterixPlot want = FullPlot();
  Harness h;
  h.Feed(enc::Block(48, {enc::PlotRecord(want)}));
  ASSERT_EQ(h.plots.size(), 1u);
  ExpectSamePlot(h.plots[0], want);
  EXPECT_EQ(h.plots[0].items_skipped, 0);
}

TEST(AsterixCat034, NorthMarkerAndSectorCrossingDecode) {
  AsterixServiceMessage sector;
  sector.sac = 25;
  sector.sic = 201;
  sector.type = static_cast<std::uint8_t>(AsterixServiceType::kSectorCrossing);
  sector.time_of_day_s = 45291.0078125;
  sector.sector_deg = 90.0;
  Harness h;
  h.Feed(enc::Block(34, {enc::ServiceRecord(NorthMarker()), enc::ServiceRecord(sector)}), 5);
  ASSERT_EQ(h.services.size(), 2u);
  const AsterixServiceMessage& n = h.services[0];
  EXPECT_EQ(n.type, 1);
  EXPECT_DOUBLE_EQ(*n.time_of_day_s, 45290.0);
  EXPECT_DOUBLE_EQ(*n.rotation_period_s, 4.0);
  EXPECT_FALSE(n.sector_deg);
  EXPECT_DOUBLE_EQ(*n.source_height_m, 312.0);
  EXPECT_NEAR(*n.source_latitude_deg, 50.0379, 180.0 / 8388608.0);
  EXPECT_NEAR(*n.source_longitude_deg, 8.5622, 180.0 / 8388608.0);
  const AsterixServiceMessage& s = h.services[1];
  EXPECT_EQ(s.type, 2);
  EXPECT_DOUBLE_EQ(*s.time_of_day_s, 45291.0078125);
  EXPECT_DOUBLE_EQ(*s.sector_deg, 90.0);
  EXPECT_EQ(s.received_ns, 5);
}

TEST(AsterixCat034, SkipsCompoundRepetitiveAndExplicitItems) {
  auto items = enc::ServiceItems(NorthMarker());
  items[6] = enc::Compound({{0, {0x80}}, {3, {0x40}}, {5, {0x12, 0x34}}});  // 050 COM PSR MDS
  items[7] = enc::Compound({{0, {0x22}}, {4, {0x20}}, {5, {0x10}}});        // 060 COM SSR MDS
  items[8] = enc::Repetitive({{0x08, 0x10}, {0x10, 0x20}, {0x18, 0x30}});   // 070
  items[9] = Bytes(8, 0x11);                                                // 100
  items[10] = {0x03};                                                       // 110
  items[12] = {0x7F, 0x80};                                                 // 090
  items[13] = enc::Explicit({0xEE, 0xEE});                                  // RE
  items[14] = enc::Explicit({});                                            // SP, length 1
  Harness h;
  h.Feed(enc::Block(34, {enc::Record(items), enc::ServiceRecord(NorthMarker())}));
  ASSERT_EQ(h.services.size(), 2u);
  EXPECT_EQ(h.services[0].items_skipped, 8);
  EXPECT_DOUBLE_EQ(*h.services[0].rotation_period_s, 4.0);
  EXPECT_EQ(h.services[1].items_skipped, 0);
  EXPECT_EQ(h.decoder.counters().items_skipped, 8);
  EXPECT_EQ(h.decoder.counters().rejected_total(), 0);
}

TEST(AsterixCat048, SkipsEveryLengthClassAndKeepsTheItemsAfterThem) {
  // Given every CAT048 item not decoded, built by its layout, among the
  // decoded ones; FSPEC of 4 octets (RE is FRN 28).
  const AsterixPlot want = FullPlot();
  auto items = enc::PlotItems(want);
  items[7] = enc::Compound({{0, {1}}, {1, {2}}, {2, {3}}, {3, {4}}, {4, {5}}, {5, {6}}, {6, {7}}});
  items[10] = enc::Repetitive({Bytes(8, 0xA5), Bytes(8, 0x5A)});  // /250 2 × 8
  items[12] = {0x01, 0x00, 0xFF, 0x00};                           // /042
  items[14] = enc::Extended({0x80, 0x40});                        // /170, 2 parts
  items[15] = {1, 2, 3, 4};                                       // /210
  items[16] = enc::Extended({0x02, 0x08, 0x30});                  // /030, 3 codes (FX)
  items[17] = {0x0F, 0xFF};                                       // /080
  items[18] = {0x80, 0x12, 0x0F, 0xFF};                           // /100
  items[19] = {0x00, 0x64};                                       // /110
  items[20] = enc::Compound({{0, {0x80, 0x05}}, {1, enc::Repetitive({{0, 1, 0, 2, 0, 3}})}});
  items[21] = {0x20, 0x00};                             // /230
  items[22] = Bytes(7, 0x30);                           // /260
  items[23] = {0x1F};                                   // /055
  items[24] = {0x0A, 0xBC};                             // /050
  items[25] = {0x1F};                                   // /065
  items[26] = {0x0F, 0xFF};                             // /060
  items[27] = enc::Explicit({0xDE, 0xAD, 0xBE, 0xEF});  // SP
  items[28] = enc::Explicit({0x80, 0x01, 0x02});        // RE
  const Bytes record = enc::Record(items);
  EXPECT_EQ(record[0] & 1, 1);
  EXPECT_EQ(record[3], 0xFE);  // FRNs 22..28 all present, FX clear
  Harness h;
  h.Feed(enc::Block(48, {record, enc::PlotRecord(want)}));
  ASSERT_EQ(h.plots.size(), 2u) << (h.rejects.empty() ? "" : h.rejects[0].first.message);
  ExpectSamePlot(h.plots[0], want);
  ExpectSamePlot(h.plots[1], want);
  EXPECT_EQ(h.plots[0].items_skipped, 18);
  EXPECT_EQ(h.decoder.counters().records, 2);
}

TEST(AsterixDatagram, SeveralRecordsPerBlockAndSeveralBlocksPerDatagram) {
  AsterixPlot a = FullPlot(), b = FullPlot(), c = FullPlot();
  b.address = 0x123456;
  b.callsign = "N1";
  c.track_number = 7;
  c.descriptor->simulated = true;
  const Bytes datagram = enc::Concat({enc::Block(48, {enc::PlotRecord(a), enc::PlotRecord(b)}),
                                      enc::Block(34, {enc::ServiceRecord(NorthMarker())}),
                                      enc::Block(48, {enc::PlotRecord(c)})});
  Harness h;
  h.Feed(datagram);
  ASSERT_EQ(h.plots.size(), 3u);
  ASSERT_EQ(h.services.size(), 1u);
  EXPECT_EQ(*h.plots[1].address, 0x123456u);
  EXPECT_EQ(h.plots[1].callsign, "N1");
  EXPECT_EQ(*h.plots[2].track_number, 7);
  EXPECT_TRUE(h.plots[2].descriptor->simulated);
  const auto& k = h.decoder.counters();
  EXPECT_EQ(k.datagrams, 1);
  EXPECT_EQ(k.blocks, 3);
  EXPECT_EQ(k.records, 4);
  EXPECT_EQ(k.plots, 3);
  EXPECT_EQ(k.service_messages, 1);
  EXPECT_EQ(k.rejected_total(), 0);
  EXPECT_EQ(k.dropped_bytes, 0);
}

// --- refusals ----------------------------------------------------------------

TEST(AsterixRefusal, UnknownCategoryIsSkippedByItsLength) {
  const Bytes cat62 = {62, 0x00, 0x07, 0xFF, 0xFF, 0xFF, 0xFF};  // would overrun as CAT048
  Harness h;
  h.Feed(enc::Concat({cat62, enc::Block(48, {enc::PlotRecord(FullPlot())})}));
  EXPECT_EQ(h.Rejected(AsterixReject::kUnknownCategory), 1);
  EXPECT_EQ(h.plots.size(), 1u);
  EXPECT_EQ(h.decoder.counters().dropped_bytes, 7);
  ASSERT_EQ(h.rejects.size(), 1u);
  EXPECT_NE(h.rejects[0].first.message.find("CAT62"), std::string::npos);
}

TEST(AsterixRefusal, LenBeyondTheDatagramLosesTheRest) {
  Bytes block = enc::Block(48, {enc::PlotRecord(FullPlot())});
  block[2] = static_cast<std::uint8_t>(block[2] + 1);  // LEN one byte too many
  Harness h;
  h.Feed(block);
  EXPECT_EQ(h.Rejected(AsterixReject::kBlockLength), 1);
  EXPECT_TRUE(h.plots.empty());
  EXPECT_EQ(h.decoder.counters().dropped_bytes, static_cast<std::int64_t>(block.size()));
  // LEN below 3 as well.
  Harness h2;
  h2.Feed(Bytes{48, 0, 2, 0xF0});
  EXPECT_EQ(h2.Rejected(AsterixReject::kBlockLength), 1);
}

TEST(AsterixRefusal, LenShorterThanTheDatagramLeavesTheRestAsTheNextBlock) {
  const Bytes block = enc::Block(48, {enc::PlotRecord(FullPlot())});
  // Two stray bytes after the block: too few for another header.
  Harness h;
  h.Feed(enc::Concat({block, Bytes{0x30, 0x00}}));
  EXPECT_EQ(h.plots.size(), 1u);
  EXPECT_EQ(h.Rejected(AsterixReject::kShortBlock), 1);
  // LEN cut short inside the record: the record overruns its block, and
  // the bytes after the (short) block are read as a block header.
  Bytes cut = block;
  cut[2] = static_cast<std::uint8_t>(cut[2] - 4);
  Harness h2;
  h2.Feed(cut);
  EXPECT_TRUE(h2.plots.empty());
  EXPECT_EQ(h2.Rejected(AsterixReject::kItemOverrun), 1);
  EXPECT_EQ(h2.decoder.counters().blocks, 2);
}

TEST(AsterixRefusal, TruncatedAtEveryLengthNeverCrashesAndIsCounted) {
  auto items = enc::PlotItems(FullPlot());
  items[7] = enc::Compound({{0, {1}}, {6, {7}}});
  items[10] = enc::Repetitive({Bytes(8, 1)});
  items[28] = enc::Explicit({1, 2, 3});
  const Bytes block = enc::Block(48, {enc::Record(items)});
  for (std::size_t n = 0; n < block.size(); ++n) {
    Harness h;
    h.Feed(Bytes(block.begin(), block.begin() + static_cast<std::ptrdiff_t>(n)));
    EXPECT_TRUE(h.plots.empty()) << n;
    EXPECT_EQ(h.decoder.counters().rejected_total(), n == 0 ? 0 : 1) << n;
    // And with LEN fixed up to the cut: the record overruns its own block.
    if (n > 3) {
      Bytes fixed(block.begin(), block.begin() + static_cast<std::ptrdiff_t>(n));
      fixed[1] = static_cast<std::uint8_t>(n >> 8);
      fixed[2] = static_cast<std::uint8_t>(n & 0xFF);
      Harness g;
      g.Feed(fixed);
      EXPECT_TRUE(g.plots.empty()) << n;
      const std::int64_t overruns =
          g.Rejected(AsterixReject::kItemOverrun) + g.Rejected(AsterixReject::kFspecOverrun);
      EXPECT_EQ(overruns, 1) << n;
    }
  }
}

TEST(AsterixRefusal, UnwalkableRecordDropsTheRestOfItsBlockOnly) {
  const Bytes good = enc::PlotRecord(FullPlot());
  // /120 with its undefined third subfield bit: the record cannot be walked.
  auto items = enc::PlotItems(FullPlot());
  items[20] = {0x20};
  const Bytes bad = enc::Record(items);
  Harness h;
  h.Feed(enc::Concat({enc::Block(48, {good, bad, good}), enc::Block(48, {good})}));
  EXPECT_EQ(h.plots.size(), 2u);  // the first of block 1, and block 2
  EXPECT_EQ(h.Rejected(AsterixReject::kUndefinedItem), 1);
  EXPECT_EQ(h.decoder.counters().dropped_bytes,
            static_cast<std::int64_t>(bad.size() + good.size()));
  ASSERT_EQ(h.rejects.size(), 1u);
  EXPECT_NE(h.rejects[0].first.message.find("record 2"), std::string::npos);
  EXPECT_NE(h.rejects[0].first.message.find("I048/120"), std::string::npos);
}

TEST(AsterixRefusal, FspecProblems) {
  Harness h;
  h.Feed(Bytes{48, 0, 6, 0x01, 0x01, 0x01});  // FX to the end of the block
  EXPECT_EQ(h.Rejected(AsterixReject::kFspecOverrun), 1);
  h.Feed(Bytes{48, 0, 9, 0x01, 0x01, 0x01, 0x01, 0x80, 0, 0});  // 5 octets: CAT048 has 4
  EXPECT_EQ(h.Rejected(AsterixReject::kFspecOverrun), 2);
  h.Feed(Bytes{34, 0, 7, 0x01, 0x01, 0x00, 0x00});  // 3 octets: CAT034 has 2
  EXPECT_EQ(h.Rejected(AsterixReject::kFspecOverrun), 3);
  h.Feed(Bytes{34, 0, 5, 0x01, 0x01 | 0x02});  // FRN 14 = SP is the last; bit 1 of octet 2 is FX
  EXPECT_EQ(h.Rejected(AsterixReject::kFspecOverrun), 4);
  h.Feed(Bytes{48, 0, 5, 0x01, 0x00});  // an empty record
  EXPECT_EQ(h.Rejected(AsterixReject::kMissingItem), 1);
}

TEST(AsterixRefusal, ExplicitLengthZero) {
  auto items = enc::PlotItems(FullPlot());
  items[27] = {0x00};
  Harness h;
  h.Feed(enc::Block(48, {enc::Record(items)}));
  EXPECT_EQ(h.Rejected(AsterixReject::kExplicitLength), 1);
  EXPECT_TRUE(h.plots.empty());
}

TEST(AsterixRefusal, MissingMandatoryItemsAndBadTimeRefuseOnlyThatRecord) {
  auto no_source = enc::PlotItems(FullPlot());
  no_source.erase(1);
  auto late = enc::PlotItems(FullPlot());
  late[2] = {0xA8, 0xC0, 0x00};  // 86400 × 128 = 0xA8C000: one past the day
  auto no_type = enc::ServiceItems(NorthMarker());
  no_type.erase(2);
  const Bytes good = enc::PlotRecord(FullPlot());
  Harness h;
  h.Feed(enc::Concat({enc::Block(48, {enc::Record(no_source), good, enc::Record(late), good}),
                      enc::Block(34, {enc::Record(no_type)})}));
  EXPECT_EQ(h.plots.size(), 2u);
  EXPECT_EQ(h.Rejected(AsterixReject::kMissingItem), 2);
  EXPECT_EQ(h.Rejected(AsterixReject::kValue), 1);
  EXPECT_EQ(h.decoder.counters().records, 5);
  EXPECT_EQ(h.decoder.counters().dropped_bytes, 0);
  // The counts handed to on_reject are per reason.
  ASSERT_EQ(h.rejects.size(), 3u);
  EXPECT_EQ(h.rejects[0].second, 1);
  EXPECT_EQ(h.rejects[1].second, 1);
  EXPECT_EQ(h.rejects[2].second, 2);
  EXPECT_NE(h.rejects[2].first.message.find("I034/000"), std::string::npos);
  // 86399.9921875 s (0xA8BFFF) is still a time of day.
  late[2] = {0xA8, 0xBF, 0xFF};
  h.Feed(enc::Block(48, {enc::Record(late)}));
  EXPECT_EQ(h.plots.size(), 3u);
}

TEST(AsterixRefusal, EmptyBlockIsCountedAndTheNextBlockRead) {
  Harness h;
  h.Feed(enc::Concat({Bytes{48, 0, 3}, enc::Block(48, {enc::PlotRecord(FullPlot())})}));
  EXPECT_EQ(h.Rejected(AsterixReject::kEmptyBlock), 1);
  EXPECT_EQ(h.plots.size(), 1u);
}

TEST(AsterixCallsign, CodeOutsideTable3_9IsDropped) {
  auto items = enc::PlotItems(FullPlot());
  items[9] = {0xFC, 0x00, 0x00, 0x00, 0x00, 0x00};  // first code 63, then NULs
  Harness h;
  h.Feed(enc::Block(48, {enc::Record(items)}));
  ASSERT_EQ(h.plots.size(), 1u);
  EXPECT_TRUE(h.plots[0].callsign.empty());
  EXPECT_TRUE(h.plots[0].callsign_dropped);
  EXPECT_EQ(h.decoder.counters().callsigns_dropped, 1);
  // All spaces is no call sign, not a dropped one.
  items[9] = enc::Callsign("");
  h.Feed(enc::Block(48, {enc::Record(items)}));
  EXPECT_TRUE(h.plots[1].callsign.empty());
  EXPECT_FALSE(h.plots[1].callsign_dropped);
}

TEST(AsterixRefusal, GarbageNeverCrashesAndCountersAddUp) {
  std::mt19937 rng(48);
  Harness h;
  for (int n = 0; n < 3000; ++n) {
    Bytes d(rng() % 200);
    for (auto& b : d) b = static_cast<std::uint8_t>(rng());
    if (!d.empty() && n % 2 == 0) d[0] = n % 4 == 0 ? 48 : 34;
    if (d.size() >= 3 && n % 3 == 0) {
      d[1] = static_cast<std::uint8_t>(d.size() >> 8);
      d[2] = static_cast<std::uint8_t>(d.size() & 0xFF);
    }
    h.Feed(d);
  }
  const auto& k = h.decoder.counters();
  EXPECT_EQ(k.datagrams, 3000);
  EXPECT_EQ(k.plots, static_cast<std::int64_t>(h.plots.size()));
  EXPECT_EQ(k.service_messages, static_cast<std::int64_t>(h.services.size()));
  EXPECT_EQ(k.rejected_total(), static_cast<std::int64_t>(h.rejects.size()));
  EXPECT_LE(k.plots + k.service_messages, k.records);
}

TEST(AsterixNames, EveryReasonAndTargetTypeHasAName) {
  std::set<std::string> names;
  for (int r = 0; r < kAsterixRejectCount; ++r) {
    names.insert(AsterixRejectName(static_cast<AsterixReject>(r)));
  }
  EXPECT_EQ(names.size(), static_cast<std::size_t>(kAsterixRejectCount));
  EXPECT_EQ(names.count("unknown"), 0u);
  EXPECT_STREQ(AsterixTargetTypeName(AsterixTargetType::kModeSRollCall), "mode_s_roll_call");
}

}  // namespace
}  // namespace wellclear::feeds
