// ASTERIX CAT048 (Ed. 1.32), CAT034 (Ed. 1.29), CAT021 (Ed. 2.7) and
// CAT062 (Ed. 1.21) over UDP: hand-made records from the item layouts,
// round trips through the library encoder at the fields' limits, every item
// of each UAP (and every subfield of the CAT062 compound items) skipped by
// its length class, the encoder's refusals, and the decoder's refusals and
// counters.
//
// Checked against an independent implementation, Wireshark's ASTERIX
// dissector (TShark 4.0.17), by asterix_tshark_test.cpp: the library
// encoder writes a pcap of records of all four categories, and tshark's
// reading of every field is compared with ours and with what was meant.
// An earlier one-off comparison (CAT048/CAT034 only, 60 field lists) found
// the same single, deliberate difference that test keeps as an exception:
// Ed. 1.32 makes I048/090 FL a "signed quantity" (two's complement);
// Wireshark 4.0 follows the unsigned transcription of Ed. 1.27–1.31, so FL
// −12.25 (0x3FCF) shows as 4083.75 there. We keep the two's complement: no
// transponder reports FL 2048 or more, and near-ground negative levels do
// occur. No published example bytes of CAT021 or CAT062 were found in the
// sources mirrored here (asterix-specs has specifications only), so the
// hand-made records below are built bit by bit from the .ast layouts.
#include "wellclear/feeds/asterix.hpp"

#include <gtest/gtest.h>
#include <optional>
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
  std::vector<AsterixAdsbReport> adsb;
  std::vector<AsterixSystemTrack> tracks;
  std::vector<std::pair<AsterixError, std::int64_t>> rejects;
  AsterixDecoder decoder{AsterixHandlers{
      .plot = [this](const AsterixPlot& p) { plots.push_back(p); },
      .service = [this](const AsterixServiceMessage& m) { services.push_back(m); },
      .adsb = [this](const AsterixAdsbReport& r) { adsb.push_back(r); },
      .system_track = [this](const AsterixSystemTrack& t) { tracks.push_back(t); },
      .reject = [this](const AsterixError& e, std::int64_t n) { rejects.emplace_back(e, n); }}};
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
  EXPECT_TRUE(AsterixUap(1).empty());
  EXPECT_TRUE(AsterixUap(63).empty());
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
  const Bytes cat63 = {63, 0x00, 0x07, 0xFF, 0xFF, 0xFF, 0xFF};  // would overrun as CAT048
  Harness h;
  h.Feed(enc::Concat({cat63, enc::Block(48, {enc::PlotRecord(FullPlot())})}));
  EXPECT_EQ(h.Rejected(AsterixReject::kUnknownCategory), 1);
  EXPECT_EQ(h.plots.size(), 1u);
  EXPECT_EQ(h.decoder.counters().dropped_bytes, 7);
  ASSERT_EQ(h.rejects.size(), 1u);
  EXPECT_NE(h.rejects[0].first.message.find("CAT63"), std::string::npos);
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

// --- CAT021 and CAT062 ---------------------------------------------------------

namespace wellclear::feeds {
namespace {

constexpr double kLat23 = 180.0 / 8388608.0;     // I021/130, 180/2^23 °
constexpr double kLat30 = 180.0 / 1073741824.0;  // I021/131, 180/2^30 °
constexpr double kLat25 = 180.0 / 33554432.0;    // I062/105, /500 APW, 180/2^25 °

AsterixAdsbReport FullAdsb() {
  AsterixAdsbReport r;
  r.sac = 12;
  r.sic = 34;
  AsterixAdsbDescriptor d;
  d.address_type = 0;
  d.altitude_reporting = 1;
  d.ground = false;
  d.confidence_level = 1;
  d.octets = 2;
  r.descriptor = d;
  r.track_number = 0x0ABC;
  r.position_time_s = 43200.25;
  r.position_received_s = 43200.5;
  r.latitude_deg = 48.3538;
  r.longitude_deg = 11.7861;
  r.latitude_hr_deg = 48.353812345;
  r.longitude_hr_deg = 11.786098765;
  r.geometric_height_ft = 36125.0;
  r.flight_level = 350.0;
  r.ground_speed_kt = 451.5;
  r.track_deg = 93.2;
  r.address = 0x3C6586;
  r.callsign = "DLH9AB";
  r.emitter_category = 3;  // medium aircraft
  AsterixAdsbQuality q;
  q.nuc_r_nac_v = 2;
  q.nuc_p_nic = 8;
  q.nic_baro = 1;
  q.sil = 3;
  q.nac_p = 9;
  q.sda = 2;
  q.gva = 2;
  q.pic = 10;
  q.octets = 4;
  r.quality = q;
  return r;
}

void ExpectSameAdsb(const AsterixAdsbReport& got, const AsterixAdsbReport& want) {
  EXPECT_EQ(got.sac, want.sac);
  EXPECT_EQ(got.sic, want.sic);
  ASSERT_EQ(got.descriptor.has_value(), want.descriptor.has_value());
  if (want.descriptor) {
    const auto &g = *got.descriptor, &w = *want.descriptor;
    EXPECT_EQ(g.address_type, w.address_type);
    EXPECT_EQ(g.altitude_reporting, w.altitude_reporting);
    EXPECT_EQ(g.range_check, w.range_check);
    EXPECT_EQ(g.field_monitor, w.field_monitor);
    EXPECT_EQ(g.ground, w.ground);
    EXPECT_EQ(g.simulated, w.simulated);
    EXPECT_EQ(g.test, w.test);
    EXPECT_EQ(g.confidence_level, w.confidence_level);
    EXPECT_EQ(g.range_check_failed, w.range_check_failed);
    EXPECT_EQ(g.octets, w.octets);
  }
  EXPECT_EQ(got.track_number, want.track_number);
  ASSERT_EQ(got.position_time_s.has_value(), want.position_time_s.has_value());
  if (want.position_time_s) {
    EXPECT_NEAR(*got.position_time_s, *want.position_time_s, kTimeLsb / 2);
  }
  ASSERT_EQ(got.position_received_s.has_value(), want.position_received_s.has_value());
  if (want.position_received_s) {
    EXPECT_NEAR(*got.position_received_s, *want.position_received_s, kTimeLsb / 2);
  }
  ASSERT_EQ(got.latitude_deg.has_value(), want.latitude_deg.has_value());
  if (want.latitude_deg) {
    EXPECT_NEAR(*got.latitude_deg, *want.latitude_deg, kLat23 / 2);
    EXPECT_NEAR(*got.longitude_deg, *want.longitude_deg, kLat23 / 2);
  }
  ASSERT_EQ(got.latitude_hr_deg.has_value(), want.latitude_hr_deg.has_value());
  if (want.latitude_hr_deg) {
    EXPECT_NEAR(*got.latitude_hr_deg, *want.latitude_hr_deg, kLat30 / 2);
    EXPECT_NEAR(*got.longitude_hr_deg, *want.longitude_hr_deg, kLat30 / 2);
  }
  ASSERT_EQ(got.geometric_height_ft.has_value(), want.geometric_height_ft.has_value());
  if (want.geometric_height_ft) {
    EXPECT_NEAR(*got.geometric_height_ft, *want.geometric_height_ft, 6.25 / 2);
  }
  ASSERT_EQ(got.flight_level.has_value(), want.flight_level.has_value());
  if (want.flight_level) {
    EXPECT_NEAR(*got.flight_level, *want.flight_level, 0.125);
  }
  ASSERT_EQ(got.ground_speed_kt.has_value(), want.ground_speed_kt.has_value());
  if (want.ground_speed_kt) {
    EXPECT_NEAR(*got.ground_speed_kt, *want.ground_speed_kt, kSpeedLsbKt / 2);
    EXPECT_NEAR(*got.track_deg, *want.track_deg, kAngleLsb / 2);
  }
  EXPECT_EQ(got.address, want.address);
  EXPECT_EQ(got.callsign, want.callsign);
  EXPECT_EQ(got.emitter_category, want.emitter_category);
  ASSERT_EQ(got.quality.has_value(), want.quality.has_value());
  if (want.quality) {
    const auto &g = *got.quality, &w = *want.quality;
    EXPECT_EQ(g.nuc_r_nac_v, w.nuc_r_nac_v);
    EXPECT_EQ(g.nuc_p_nic, w.nuc_p_nic);
    EXPECT_EQ(g.nic_baro, w.nic_baro);
    EXPECT_EQ(g.sil, w.sil);
    EXPECT_EQ(g.nac_p, w.nac_p);
    EXPECT_EQ(g.sil_per_sample, w.sil_per_sample);
    EXPECT_EQ(g.sda, w.sda);
    EXPECT_EQ(g.gva, w.gva);
    EXPECT_EQ(g.pic, w.pic);
    EXPECT_EQ(g.pic_received, w.pic_received);
    EXPECT_EQ(g.octets, w.octets);
  }
}

// Both absent, or both present and within half the item's LSB.
void ExpectSameToHalfLsb(const std::optional<double>& got, const std::optional<double>& want,
                         double lsb, const char* item) {
  ASSERT_EQ(got.has_value(), want.has_value()) << item;
  if (want) {
    EXPECT_NEAR(*got, *want, lsb / 2) << item;
  }
}

AsterixSystemTrack FullTrack() {
  AsterixSystemTrack t;
  t.sac = 25;
  t.sic = 100;
  t.track_number = 54321;
  t.time_of_track_s = 50000.125;
  t.latitude_deg = 50.1234567;
  t.longitude_deg = -1.2345678;
  t.x_m = -12345.5;
  t.y_m = 67890.0;
  t.vx_mps = -120.25;
  t.vy_mps = 85.75;
  t.mode3a = AsterixTrackMode3A{01234, false, false, true};
  t.flight_level = 123.25;
  t.geometric_altitude_ft = 12750.0;
  t.barometric_altitude_fl = 125.5;
  t.barometric_altitude_qnh = true;
  t.address = 0x4840D6;
  t.callsign = "KLM605";
  t.emitter_category = 5;  // heavy aircraft
  AsterixTrackStatus s;
  s.mono_sensor = true;
  s.altitude_source = 5;
  s.last_message = true;
  s.mode4 = 2;
  s.adsb_coasting = true;
  s.emergency = 3;
  s.surface = true;
  s.octets = 6;
  t.status = s;
  AsterixTrackAccuracy a;
  a.sigma_x_m = 35.5;
  a.sigma_y_m = 40.0;
  a.sigma_latitude_deg = 0.0003;
  a.sigma_longitude_deg = 0.0005;
  a.sigma_vx_mps = 2.25;
  a.sigma_vy_mps = 3.5;
  t.accuracy = a;
  return t;
}

void ExpectSameTrack(const AsterixSystemTrack& got, const AsterixSystemTrack& want) {
  EXPECT_EQ(got.sac, want.sac);
  EXPECT_EQ(got.sic, want.sic);
  EXPECT_EQ(got.track_number, want.track_number);
  ASSERT_EQ(got.time_of_track_s.has_value(), want.time_of_track_s.has_value());
  if (want.time_of_track_s) {
    EXPECT_NEAR(*got.time_of_track_s, *want.time_of_track_s, kTimeLsb / 2);
  }
  ASSERT_EQ(got.latitude_deg.has_value(), want.latitude_deg.has_value());
  if (want.latitude_deg) {
    EXPECT_NEAR(*got.latitude_deg, *want.latitude_deg, kLat25 / 2);
    EXPECT_NEAR(*got.longitude_deg, *want.longitude_deg, kLat25 / 2);
  }
  ASSERT_EQ(got.x_m.has_value(), want.x_m.has_value());
  if (want.x_m) {
    EXPECT_NEAR(*got.x_m, *want.x_m, 0.25);
    EXPECT_NEAR(*got.y_m, *want.y_m, 0.25);
  }
  ASSERT_EQ(got.vx_mps.has_value(), want.vx_mps.has_value());
  if (want.vx_mps) {
    EXPECT_NEAR(*got.vx_mps, *want.vx_mps, 0.125);
    EXPECT_NEAR(*got.vy_mps, *want.vy_mps, 0.125);
  }
  ASSERT_EQ(got.mode3a.has_value(), want.mode3a.has_value());
  if (want.mode3a) {
    EXPECT_EQ(got.mode3a->code, want.mode3a->code);
    EXPECT_EQ(got.mode3a->not_validated, want.mode3a->not_validated);
    EXPECT_EQ(got.mode3a->garbled, want.mode3a->garbled);
    EXPECT_EQ(got.mode3a->changed, want.mode3a->changed);
  }
  ASSERT_EQ(got.flight_level.has_value(), want.flight_level.has_value());
  if (want.flight_level) {
    EXPECT_NEAR(*got.flight_level, *want.flight_level, 0.125);
  }
  ExpectSameToHalfLsb(got.geometric_altitude_ft, want.geometric_altitude_ft, 6.25, "I062/130");
  ExpectSameToHalfLsb(got.barometric_altitude_fl, want.barometric_altitude_fl, 0.25, "I062/135");
  EXPECT_EQ(got.barometric_altitude_qnh, want.barometric_altitude_qnh);
  EXPECT_EQ(got.address, want.address);
  EXPECT_EQ(got.callsign, want.callsign);
  EXPECT_EQ(got.emitter_category, want.emitter_category);
  ASSERT_EQ(got.status.has_value(), want.status.has_value());
  if (want.status) {
    const auto &g = *got.status, &w = *want.status;
    EXPECT_EQ(g.mono_sensor, w.mono_sensor);
    EXPECT_EQ(g.spi, w.spi);
    EXPECT_EQ(g.altitude_source, w.altitude_source);
    EXPECT_EQ(g.tentative, w.tentative);
    EXPECT_EQ(g.simulated, w.simulated);
    EXPECT_EQ(g.last_message, w.last_message);
    EXPECT_EQ(g.first_message, w.first_message);
    EXPECT_EQ(g.mode4, w.mode4);
    EXPECT_EQ(g.mode5, w.mode5);
    EXPECT_EQ(g.adsb_coasting, w.adsb_coasting);
    EXPECT_EQ(g.emergency, w.emergency);
    EXPECT_EQ(g.surface, w.surface);
    EXPECT_EQ(g.mlat_coasting, w.mlat_coasting);
    EXPECT_EQ(g.mode5_coasting, w.mode5_coasting);
    EXPECT_EQ(g.octets, w.octets);
  }
  ASSERT_EQ(got.accuracy.has_value(), want.accuracy.has_value());
  if (want.accuracy) {
    const auto &g = *got.accuracy, &w = *want.accuracy;
    ASSERT_EQ(g.sigma_x_m.has_value(), w.sigma_x_m.has_value());
    if (w.sigma_x_m) {
      EXPECT_NEAR(*g.sigma_x_m, *w.sigma_x_m, 0.25);
      EXPECT_NEAR(*g.sigma_y_m, *w.sigma_y_m, 0.25);
    }
    ASSERT_EQ(g.sigma_latitude_deg.has_value(), w.sigma_latitude_deg.has_value());
    if (w.sigma_latitude_deg) {
      EXPECT_NEAR(*g.sigma_latitude_deg, *w.sigma_latitude_deg, kLat25 / 2);
      EXPECT_NEAR(*g.sigma_longitude_deg, *w.sigma_longitude_deg, kLat25 / 2);
    }
    ASSERT_EQ(g.sigma_vx_mps.has_value(), w.sigma_vx_mps.has_value());
    if (w.sigma_vx_mps) {
      EXPECT_NEAR(*g.sigma_vx_mps, *w.sigma_vx_mps, 0.125);
      EXPECT_NEAR(*g.sigma_vy_mps, *w.sigma_vy_mps, 0.125);
    }
  }
}

// Every CAT021 item not decoded, built by its layout in [021] Ed. 2.7.
enc::Items Cat021Others() {
  enc::Items i;
  i[4] = {0x07};                     // 015 service identification
  i[8] = {0x01, 0x02, 0x03};         // 072 time of applicability, velocity
  i[9] = {0x80, 0x40};               // 150 air speed, IM = Mach
  i[10] = {0x01, 0xF4};              // 151 true air speed
  i[13] = {0xC0, 0x00, 0x00, 0x01};  // 074 FSI + fraction
  i[14] = {0x00, 0x10, 0x00};        // 075
  i[15] = {0x40, 0x00, 0x00, 0x02};  // 076
  i[18] = {0x52};                    // 210 MOPS version
  i[19] = {0x0F, 0xFF};              // 070 Mode 3/A
  i[20] = {0xFF, 0x9C};              // 230 roll angle
  i[22] = {0x40, 0x00};              // 152 magnetic heading
  i[23] = {0x01};                    // 200 target status
  i[24] = {0x80, 0x10};              // 155 barometric vertical rate
  i[25] = {0x7F, 0xF0};              // 157 geometric vertical rate
  i[27] = {0x03, 0xFF};              // 165 track angle rate
  i[28] = {0x10, 0x20, 0x30};        // 077 time of report transmission
  i[31] = enc::Compound({{0, {0, 10}}, {1, {0, 90}}, {2, {0xFF, 0xEC}}, {3, {2}}});   // 220
  i[32] = {0x85, 0xDC};                                                               // 146
  i[33] = {0x05, 0xDC};                                                               // 148
  i[34] = enc::Compound({{0, enc::Extended({0x80, 0x00})},                            // 110 TIS
                         {1, enc::Repetitive({Bytes(15, 0x11), Bytes(15, 0x22)})}});  // TID
  i[35] = {0x10};                                                                     // 016
  i[36] = {0x44};                                                                     // 008
  i[37] = enc::Extended({0x20, 0x40});                                                // 271
  i[38] = {0xB5};                                                                     // 132
  i[39] = enc::Repetitive({Bytes(8, 1), Bytes(8, 2), Bytes(8, 3)});                   // 250
  i[40] = Bytes(7, 0x5A);                                                             // 260
  i[41] = {0x03};                                                                     // 400
  std::map<int, Bytes> ages;
  for (int k = 0; k < 23; ++k) ages[k] = {static_cast<std::uint8_t>(k)};
  i[42] = enc::Compound(ages);                      // 295, 4 primary octets
  i[48] = enc::Explicit({0x80, 0x01, 0x02, 0x03});  // RE
  i[49] = enc::Explicit({0xCA, 0xFE});              // SP
  return i;
}

// Every CAT062 item not decoded, built by its layout in [062] Ed. 1.21; the
// compound ones with every subfield.
enc::Items Cat062Others() {
  enc::Items i;
  i[3] = {0x02};                     // 015 service identification
  i[8] = {0xFC, 0x04};               // 210 acceleration
  i[10] = {0x40, 1, 2, 3, 4, 5, 6};  // 245 target identification
  i[14] = enc::Compound({{0, {1}},
                         {1, {2}},
                         {2, {3}},
                         {3, {4}},
                         {4, {5, 6}},
                         {5, {7}},
                         {6, {8}},
                         {7, {9}},
                         {8, {10}},
                         {9, {11}}});  // 290, ADS 2 bytes
  i[15] = {0x48};                      // 200 mode of movement
  std::map<int, Bytes> ages;
  for (int k = 0; k < 31; ++k) ages[k] = {static_cast<std::uint8_t>(k + 1)};
  i[16] = enc::Compound(ages);  // 295, 5 primary octets
  i[20] = {0xFF, 0x00};         // 220 rate of climb/descent
  i[21] =
      enc::Compound({{0, {25, 1}},
                     {1, {'K', 'L', 'M', '6', '0', '5', ' '}},
                     {2, {0x40, 0, 0, 1}},
                     {3, {0x10}},
                     {4, {'B', '7', '3', '8'}},
                     {5, {'M'}},
                     {6, {'E', 'H', 'A', 'M'}},
                     {7, {'E', 'D', 'D', 'M'}},
                     {8, {'2', '6', 'L'}},
                     {9, {0x01, 0x2C}},
                     {10, {0x12, 0x34}},
                     {11, enc::Repetitive({{0x08, 0x0C, 0x1E, 0x00}, {0x10, 0x0D, 0x00, 0x00}})},
                     {12, {'A', '1', '2', ' ', ' ', ' '}},
                     {13, {0x40}},
                     {14, {'B', 'I', 'B', 'A', '1', 'A', ' '}},
                     {15, {'R', 'O', 'K', 'I', 'L', '1', 'B'}},
                     {16, {0x17, 0x00}},
                     {17, {'K', 'L', 'M', '6', '0', '5', ' '}}});  // 390, all 18
  i[22] = enc::Extended({0x20, 0x40, 0x60});                       // 270 size, orientation
  i[23] = {0x40};                                                  // 300 vehicle fleet
  i[24] = enc::Compound({{0, {0x80}},
                         {1, {0, 0, 0, 1}},
                         {2, {1, 2, 3, 4, 5, 6}},
                         {3, {0, 100}},
                         {4, {0x0F, 0xFF}},
                         {5, {0x02}},
                         {6, {0x10}}});                                               // 110, all 7
  i[25] = {0x01, 0x23};                                                               // 120 Mode 2
  i[26] = enc::RepetitiveFx({{25, 0x12, 0x34}, {26, 0x56, 0x78}, {27, 0x9A, 0xBC}});  // 510
  i[28] = enc::Compound({{0, {25, 13}},
                         {1, {0x10, 0x00, 0x40, 0x00}},
                         {2, {0x00, 0x64}},
                         {3, {0x01, 0x90}},
                         {4, {0x0F, 0xFF}},
                         {5, {0x58}}});                   // 340, all 6
  i[34] = enc::Explicit({0x80, 0x01});                    // RE
  i[35] = enc::Explicit({0x01, 0x02, 0x03, 0x04, 0x05});  // SP
  return i;
}

// The I062/380 subfields 3..28 but EMC (all not decoded), by their layouts.
std::map<int, Bytes> Cat062_380Others() {
  return {{2, {0x40, 0x00}},
          {3, {0x81, 0x00}},
          {4, {0x01, 0xC2}},
          {5, {0x89, 0x24}},
          {6, {0x09, 0x24}},
          {7, enc::Extended({0x80, 0x00})},
          {8, enc::Repetitive({Bytes(15, 0x33)})},
          {9, {0x41, 0x00}},
          {10, {0x80, 0x00}},
          {11, Bytes(7, 0x44)},
          {12, {0xFF, 0xC0}},
          {13, {0x00, 0x40}},
          {14, {0x00, 0x10}},
          {15, {0x00, 0x02}},
          {16, {0x20, 0x00}},
          {17, {0x10, 0x00}},
          {18, {0x0A}},
          {19, {0xF0, 0, 10, 0, 90, 0xFF, 0xEC, 2}},
          {21, {0x10, 0, 0, 0x02, 0, 0}},
          {22, {0x01, 0x00}},
          {23, {0x07}},
          {24, enc::Repetitive({Bytes(8, 0x55), Bytes(8, 0x66)})},
          {25, {0x01, 0x2C}},
          {26, {0x03, 0x20}},
          {27, {0x0A, 0x00}}};
}

// Decodes one datagram and returns the harness.
Harness Decoded(const Bytes& datagram) {
  Harness h;
  h.Feed(datagram);
  return h;
}

TEST(AsterixUap, Cat021AndCat062HaveTheFrnsOfTheEditions) {
  // [021] Ed. 2.7 "uap" and [062] Ed. 1.21 "uap", "-" for a spare FRN.
  const char* order21[] = {"010", "040", "161", "015", "071", "130", "131", "072", "150", "151",
                           "080", "073", "074", "075", "076", "140", "090", "210", "070", "230",
                           "145", "152", "200", "155", "157", "160", "165", "077", "170", "020",
                           "220", "146", "148", "110", "016", "008", "271", "132", "250", "260",
                           "400", "295", "-",   "-",   "-",   "-",   "-",   "RE",  "SP"};
  const auto uap21 = AsterixUap(kAsterixCat021);
  ASSERT_EQ(uap21.size(), std::size(order21));
  for (std::size_t i = 0; i < uap21.size(); ++i) {
    if (std::string(order21[i]) == "-") {
      EXPECT_EQ(uap21[i].item_class, AsterixItemClass::kSpare) << "FRN " << i + 1;
    } else {
      EXPECT_EQ(uap21[i].name, std::string("I021/") + order21[i]) << "FRN " << i + 1;
    }
  }
  const char* order62[] = {"010", "-",   "015", "070", "105", "100", "185", "210", "060",
                           "245", "380", "040", "080", "290", "200", "295", "136", "130",
                           "135", "220", "390", "270", "300", "110", "120", "510", "500",
                           "340", "-",   "-",   "-",   "-",   "-",   "RE",  "SP"};
  const auto uap62 = AsterixUap(kAsterixCat062);
  ASSERT_EQ(uap62.size(), std::size(order62));
  for (std::size_t i = 0; i < uap62.size(); ++i) {
    if (std::string(order62[i]) == "-") {
      EXPECT_EQ(uap62[i].item_class, AsterixItemClass::kSpare) << "FRN " << i + 1;
    } else {
      EXPECT_EQ(uap62[i].name, std::string("I062/") + order62[i]) << "FRN " << i + 1;
    }
  }
  // The compound items' subfield counts.
  EXPECT_EQ(uap21[30].subitems.size(), 4u);   // 220
  EXPECT_EQ(uap21[33].subitems.size(), 2u);   // 110
  EXPECT_EQ(uap21[41].subitems.size(), 23u);  // 295
  EXPECT_EQ(uap62[10].subitems.size(), 28u);  // 380
  EXPECT_EQ(uap62[13].subitems.size(), 10u);  // 290
  EXPECT_EQ(uap62[15].subitems.size(), 31u);  // 295
  EXPECT_EQ(uap62[20].subitems.size(), 18u);  // 390
  EXPECT_EQ(uap62[23].subitems.size(), 7u);   // 110
  EXPECT_EQ(uap62[26].subitems.size(), 8u);   // 500
  EXPECT_EQ(uap62[27].subitems.size(), 6u);   // 340
}

TEST(AsterixItemLength, CompoundSubfieldWalksOfCat062) {
  const auto uap = AsterixUap(kAsterixCat062);
  auto length = [&](int frn, const Bytes& b) -> std::size_t {
    auto r = AsterixItemLength(uap[static_cast<std::size_t>(frn - 1)], b);
    if (auto* e = std::get_if<AsterixError>(&r)) {
      ADD_FAILURE() << e->message;
      return 0;
    }
    return std::get<std::size_t>(r);
  };
  // 380: ADR (3) | TIS extended 2 parts, TID REP 2 × 15 | BDSDATA REP 1 × 8.
  // Primary: 0x81 (ADR, FX) 0x81 (TIS, FX) 0x01 (FX) 0x10 (BDSDATA).
  Bytes b380 = {0x81, 0xC1, 0x01, 0x10, 1, 2, 3, 0x81, 0x00, 2};
  b380.insert(b380.end(), 30, 0x77);
  b380.push_back(1);
  b380.insert(b380.end(), 8, 0x88);
  EXPECT_EQ(length(11, b380), 4u + 3 + 2 + 31 + 9);
  // 390: TOD (subfield 12: octet 2, bit 4) REP 3 × 4 and PEC (18: octet 3,
  // bit 5, 7 bytes); 3 primary octets.
  Bytes b390 = {0x01, 0x09, 0x10, 3};
  b390.insert(b390.end(), 12, 0);
  b390.insert(b390.end(), 7, 'X');
  EXPECT_EQ(length(21, b390), 3u + 13 + 7);
  // 290: ADS (subfield 5: octet 1, bit 4) is 2 bytes, MLT (10: octet 2, bit 6) 1.
  EXPECT_EQ(length(14, Bytes{0x09, 0x20, 1, 2, 3}), 5u);
  // 500: APC 4, COV 2, APW 4, AGA 1, ABA 1, ATV 2, AA 2 | ARC 1.
  Bytes b500 = {0xFF, 0x80};
  b500.insert(b500.end(), 4 + 2 + 4 + 1 + 1 + 2 + 2 + 1, 0xFF);
  EXPECT_EQ(length(27, b500), 19u);
  // 510: repetitive FX of 3-byte elements.
  EXPECT_EQ(length(26, Bytes{1, 2, 3, 4, 5, 6, 7, 8, 9}), 6u);
  EXPECT_EQ(length(26, Bytes{1, 2, 4}), 3u);
  // Refusals: an undefined subfield (380 has 28: a 5th primary octet), a
  // 510 element cut, an ADR cut.
  auto refused = [&](int frn, const Bytes& b) {
    auto r = AsterixItemLength(uap[static_cast<std::size_t>(frn - 1)], b);
    if (std::holds_alternative<std::size_t>(r)) {
      ADD_FAILURE() << "accepted";
      return AsterixReject::kValue;
    }
    return std::get<AsterixError>(r).reason;
  };
  EXPECT_EQ(refused(11, Bytes{0x01, 0x01, 0x01, 0x01, 0x80, 0}), AsterixReject::kUndefinedItem);
  EXPECT_EQ(refused(27, Bytes{0x01, 0x40, 0}), AsterixReject::kUndefinedItem);  // 500 has 8
  EXPECT_EQ(refused(26, Bytes{1, 2, 3, 4, 5}), AsterixReject::kItemOverrun);
  EXPECT_EQ(refused(11, Bytes{0x80, 1, 2}), AsterixReject::kItemOverrun);
  // CAT021 295 with all 23 ages: 4 primary octets (the last 0xC0: subfields 22, 23).
  const auto uap21 = AsterixUap(kAsterixCat021);
  Bytes b295 = {0xFF, 0xFF, 0xFF, 0xC0};
  b295.insert(b295.end(), 23, 9);
  EXPECT_EQ(std::get<std::size_t>(AsterixItemLength(uap21[41], b295)), 27u);
}

TEST(AsterixCat021, HandMadeRecordDecodesToItsFields) {
  // Given items built bit by bit from [021] Ed. 2.7:
  //  040 ATP 3, ARC 1, RAB | GBS, TST, CL 2: 0b011'01'0'1'1 = 0x6B, 0b0'1'0'1'0'10'0 = 0x54
  //  161 0xF0FF (spare bits set): TRNUM 0x0FF
  //  071 0x000080 = 1 s, 073 0x000100 = 2 s
  //  130 LAT 0xE00000 = −45 °, LON 0x100000 = 22.5 °
  //  131 LAT 0x20000000 = 90 °, LON 0xC0000000 = −180 °
  //  080 0xABCDEF; 140 0xFFF0 = −100 ft; 145 0xFFFC = FL −1
  //  090 NUCr 5 NIC 9 | NICbaro 1 SIL 3 NACp 10 | SILS SDA 2 GVA 1 | PIC 12 SRC
  //  160 RE, GS 0x4000 = 1 NM/s = 3600 kt, TA 0x8000 = 180 °
  //  170 "AB12"
  const Bytes record = enc::Record({{1, {0x12, 0x34}},
                                    {2, {0x6B, 0x54}},
                                    {3, {0xF0, 0xFF}},
                                    {5, {0x00, 0x00, 0x80}},
                                    {6, {0xE0, 0x00, 0x00, 0x10, 0x00, 0x00}},
                                    {7, {0x20, 0x00, 0x00, 0x00, 0xC0, 0x00, 0x00, 0x00}},
                                    {11, {0xAB, 0xCD, 0xEF}},
                                    {12, {0x00, 0x01, 0x00}},
                                    {16, {0xFF, 0xF0}},
                                    {17, {0xB3, 0xF5, 0x33, 0xC8}},
                                    {21, {0xFF, 0xFC}},
                                    {26, {0xC0, 0x00, 0x80, 0x00}},
                                    {29, enc::Callsign("AB12")}});
  Harness h;
  h.Feed(enc::Block(21, {record}), 99);
  ASSERT_EQ(h.adsb.size(), 1u) << (h.rejects.empty() ? "" : h.rejects[0].first.message);
  const AsterixAdsbReport& r = h.adsb[0];
  EXPECT_EQ(r.sac, 0x12);
  EXPECT_EQ(r.sic, 0x34);
  ASSERT_TRUE(r.descriptor);
  EXPECT_EQ(r.descriptor->address_type, 3);
  EXPECT_EQ(r.descriptor->altitude_reporting, 1);
  EXPECT_FALSE(r.descriptor->range_check);
  EXPECT_TRUE(r.descriptor->field_monitor);
  EXPECT_FALSE(r.descriptor->differential_correction);
  EXPECT_TRUE(r.descriptor->ground);
  EXPECT_FALSE(r.descriptor->simulated);
  EXPECT_TRUE(r.descriptor->test);
  EXPECT_FALSE(r.descriptor->selected_altitude_available);
  EXPECT_EQ(r.descriptor->confidence_level, 2);
  EXPECT_EQ(r.descriptor->octets, 2);
  EXPECT_EQ(*r.track_number, 0x0FF);
  EXPECT_DOUBLE_EQ(*r.position_time_s, 1.0);
  EXPECT_DOUBLE_EQ(*r.position_received_s, 2.0);
  EXPECT_DOUBLE_EQ(*r.latitude_deg, -45.0);
  EXPECT_DOUBLE_EQ(*r.longitude_deg, 22.5);
  EXPECT_DOUBLE_EQ(*r.latitude_hr_deg, 90.0);
  EXPECT_DOUBLE_EQ(*r.longitude_hr_deg, -180.0);
  EXPECT_EQ(*r.address, 0xABCDEFu);
  EXPECT_DOUBLE_EQ(*r.geometric_height_ft, -100.0);
  EXPECT_FALSE(r.geometric_height_exceeded);
  EXPECT_DOUBLE_EQ(*r.flight_level, -1.0);
  ASSERT_TRUE(r.quality);
  EXPECT_EQ(r.quality->nuc_r_nac_v, 5);
  EXPECT_EQ(r.quality->nuc_p_nic, 9);
  EXPECT_EQ(r.quality->nic_baro, 1);
  EXPECT_EQ(r.quality->sil, 3);
  EXPECT_EQ(r.quality->nac_p, 10);
  EXPECT_TRUE(r.quality->sil_per_sample);
  EXPECT_EQ(r.quality->sda, 2);
  EXPECT_EQ(r.quality->gva, 1);
  EXPECT_EQ(r.quality->pic, 12);
  EXPECT_TRUE(r.quality->pic_received);
  EXPECT_EQ(r.quality->octets, 4);
  EXPECT_TRUE(r.ground_speed_exceeded);
  EXPECT_DOUBLE_EQ(*r.ground_speed_kt, 3600.0);
  EXPECT_DOUBLE_EQ(*r.track_deg, 180.0);
  EXPECT_EQ(r.callsign, "AB12");
  EXPECT_EQ(r.items_skipped, 0);
  EXPECT_EQ(r.received_ns, 99);
  EXPECT_EQ(h.decoder.counters().adsb_reports, 1);
}

TEST(AsterixCat021, EncodedReportRoundTrips) {
  const AsterixAdsbReport want = FullAdsb();
  Harness h;
  h.Feed(enc::Block(21, {enc::AdsbRecord(want)}));
  ASSERT_EQ(h.adsb.size(), 1u);
  ExpectSameAdsb(h.adsb[0], want);
  EXPECT_EQ(h.adsb[0].items_skipped, 0);
}

TEST(AsterixCat021, RoundTripsAtTheLimits) {
  // Negative heights and levels, the largest speed, the poles and the
  // antimeridian, the last tick of the day, every part of 040 and 090.
  AsterixAdsbReport low = FullAdsb();
  low.geometric_height_ft = -1500.0;
  low.flight_level = -15.0;
  low.latitude_deg = -90.0;
  low.longitude_deg = -180.0;
  low.latitude_hr_deg = -90.0;
  low.longitude_hr_deg = -180.0;
  low.position_time_s = 0.0;
  low.position_received_s = 86399.9921875;
  low.ground_speed_kt = 0.0;
  low.track_deg = 0.0;
  low.descriptor->octets = 5;  // FX chain through TBC and MBC (written as zeros)
  low.descriptor->range_check_failed = true;
  low.quality->octets = 8;  // through the Ed. 2.7 validation parts
  low.quality->pic_received = true;
  low.quality->sil_per_sample = true;
  low.emitter_category = 0;
  AsterixAdsbReport high = FullAdsb();
  high.geometric_height_ft = 0x7FFE * 6.25;  // the largest height that is not "greater than"
  high.flight_level = 8191.75;               // the largest the bits hold
  high.latitude_deg = 90.0;
  high.longitude_deg = 180.0 - kLat23;  // the largest 24-bit longitude
  high.latitude_hr_deg = 90.0;
  high.longitude_hr_deg = 179.9999999;
  high.ground_speed_kt = 0x7FFF * kSpeedLsbKt;  // 7199.78 kt, without RE
  high.track_deg = 360.0 - kAngleLsb;
  high.address = 0xFFFFFF;
  high.track_number = 4095;
  high.callsign = "ZZZZ9999";
  high.emitter_category = 255;
  const Bytes block = enc::Block(21, {enc::AdsbRecord(low), enc::AdsbRecord(high)});
  Harness h;
  h.Feed(block);
  ASSERT_EQ(h.adsb.size(), 2u) << (h.rejects.empty() ? "" : h.rejects[0].first.message);
  ExpectSameAdsb(h.adsb[0], low);
  ExpectSameAdsb(h.adsb[1], high);
  EXPECT_FALSE(h.adsb[1].ground_speed_exceeded);
  EXPECT_FALSE(h.adsb[1].geometric_height_exceeded);
  EXPECT_TRUE(h.adsb[0].descriptor->range_check_failed);
}

TEST(AsterixCat021, SpeedAndHeightBeyondTheFieldSaturateWithTheirIndicators) {
  // [021] 160 note 1: RE set, GS the largest value; [021] 140 note 2: 0x7FFF.
  AsterixAdsbReport r = FullAdsb();
  r.ground_speed_kt = 9000.0;
  r.geometric_height_ft = 250000.0;
  const auto items = enc::AdsbItems(r);
  EXPECT_EQ(items.at(26), (Bytes{0xFF, 0xFF, items.at(26)[2], items.at(26)[3]}));
  EXPECT_EQ(items.at(16), (Bytes{0x7F, 0xFF}));
  Harness h;
  h.Feed(enc::Block(21, {enc::Record(items)}));
  ASSERT_EQ(h.adsb.size(), 1u);
  EXPECT_TRUE(h.adsb[0].ground_speed_exceeded);
  EXPECT_DOUBLE_EQ(*h.adsb[0].ground_speed_kt, 0x7FFF * kSpeedLsbKt);
  EXPECT_TRUE(h.adsb[0].geometric_height_exceeded);
  EXPECT_DOUBLE_EQ(*h.adsb[0].geometric_height_ft, 0x7FFF * 6.25);
  // And the decoded report encodes to the same bytes.
  EXPECT_EQ(enc::AdsbItems(h.adsb[0]).at(26), items.at(26));
  EXPECT_EQ(enc::AdsbItems(h.adsb[0]).at(16), items.at(16));
}

TEST(AsterixCat021, SkipsEveryItemNotDecodedAndKeepsTheItemsAfterThem) {
  const AsterixAdsbReport want = FullAdsb();
  auto items = enc::AdsbItems(want);
  for (const auto& [frn, bytes] : Cat021Others()) items[frn] = bytes;
  const Bytes record = enc::Record(items);
  EXPECT_EQ(record[5] & 1, 1);  // FSPEC of 7 octets: SP is FRN 49
  EXPECT_EQ(record[6], 0x06);   // FRNs 48 (RE), 49 (SP), FX clear
  Harness h;
  h.Feed(enc::Block(21, {record, enc::AdsbRecord(want)}));
  ASSERT_EQ(h.adsb.size(), 2u) << (h.rejects.empty() ? "" : h.rejects[0].first.message);
  ExpectSameAdsb(h.adsb[0], want);
  ExpectSameAdsb(h.adsb[1], want);
  EXPECT_EQ(h.adsb[0].items_skipped, 30);  // 49 FRNs − 5 spare − 14 decoded
  // Each one alone, between I021/010 and the items decoded after it.
  for (const auto& [frn, bytes] : Cat021Others()) {
    auto one = enc::AdsbItems(want);
    one[frn] = bytes;
    Harness g;
    g.Feed(enc::Block(21, {enc::Record(one), enc::AdsbRecord(want)}));
    ASSERT_EQ(g.adsb.size(), 2u) << "FRN " << frn
                                 << (g.rejects.empty() ? "" : ": " + g.rejects[0].first.message);
    ExpectSameAdsb(g.adsb[0], want);
    EXPECT_EQ(g.adsb[0].items_skipped, 1) << "FRN " << frn;
  }
}

TEST(AsterixCat021, ToAircraftReport) {
  AsterixAdsbReport r = FullAdsb();
  r.address = 0x00ab12;
  r.descriptor->ground = true;
  const auto a = AsterixAdsbToReport(r, 1'700'000'000'000'000'000);
  ASSERT_TRUE(a);
  EXPECT_EQ(a->icao, "00AB12");
  EXPECT_EQ(a->callsign, "DLH9AB");
  EXPECT_DOUBLE_EQ(a->latitude_deg, *r.latitude_hr_deg);  // the high-resolution one
  EXPECT_DOUBLE_EQ(a->longitude_deg, *r.longitude_hr_deg);
  EXPECT_EQ(a->position_ns, 1'700'000'000'000'000'000);
  EXPECT_DOUBLE_EQ(*a->altitude_ft, 35000.0);  // barometric: FL 350 × 100 ft
  EXPECT_DOUBLE_EQ(*a->ground_speed_kt, 451.5);
  EXPECT_DOUBLE_EQ(*a->track_deg, 93.2);
  EXPECT_EQ(a->velocity_ns, 1'700'000'000'000'000'000);
  EXPECT_EQ(a->on_ground, true);
  EXPECT_EQ(a->category, ObjectCategory::kMannedAircraft);  // I021/020 3: medium aircraft
  // Without I021/131 the 130 position; without I021/145 the geometric
  // height I021/140, said to be geometric (the tracker converts each datum);
  // without 160 no velocity.
  r.latitude_hr_deg.reset();
  r.longitude_hr_deg.reset();
  r.flight_level.reset();
  r.ground_speed_kt.reset();
  r.track_deg.reset();
  r.descriptor.reset();
  r.emitter_category = 13;  // unmanned aerial vehicle
  const auto b = AsterixAdsbToReport(r, 5);
  ASSERT_TRUE(b);
  EXPECT_DOUBLE_EQ(b->latitude_deg, 48.3538);
  ASSERT_TRUE(b->altitude_ft);
  EXPECT_DOUBLE_EQ(*b->altitude_ft, *r.geometric_height_ft);
  EXPECT_TRUE(b->altitude_geometric);
  EXPECT_FALSE(a->altitude_geometric);  // the flight level: barometric
  EXPECT_FALSE(b->ground_speed_kt);
  EXPECT_EQ(b->velocity_ns, 0);
  EXPECT_FALSE(b->on_ground);
  EXPECT_EQ(b->category, ObjectCategory::kUas);
  r.emitter_category.reset();  // no I021/020: a transponder, manned traffic
  EXPECT_EQ(AsterixAdsbToReport(r, 5)->category, ObjectCategory::kMannedAircraft);
  // No position or no address: no report.
  r.latitude_deg.reset();
  r.longitude_deg.reset();
  EXPECT_FALSE(AsterixAdsbToReport(r, 5));
  AsterixAdsbReport c = FullAdsb();
  c.address.reset();
  EXPECT_FALSE(AsterixAdsbToReport(c, 5));
}

TEST(AsterixCat062, HandMadeRecordDecodesToItsFields) {
  // Given items built bit by bit from [062] Ed. 1.21:
  //  070 0x000040 = 0.5 s; 105 LAT 0x01000000 = 90 °, LON 0xFF000000 = −90 °
  //  100 X 0xFFFFFF = −0.5 m, Y 0x7FFFFF = 4194303.5 m
  //  185 VX 0x8000 = −8192 m/s, VY 0x0004 = 1 m/s
  //  060 0xE000 | 07777: V G CH; 136 0xFF9C = FL −25
  //  380 ADR 0x123456, ID "TEST1"; 040 0xFFFF
  //  080 MON SPI MRH SRC 7 CNF | SIM TSE TSB FPC AFF STP KOS | AMA MD4 3 ME MI MD5 3 |
  //      CST PSR SSR MDS ADS SUC AAC | SDS 2 EMS 6 PFT FPLT | DUPT .. MLAT | M5I
  //  500 APC X 0x0010 = 8 m, Y 0xFFFF = 32767.5 m; APW 0x0001, 0x0002; ATV 0xFF, 0x01
  const Bytes status = enc::Extended({0xFE, 0xFE, 0xFE, 0xFE, 0xB6, 0xFE, 0x80});
  const Bytes record =
      enc::Record({{1, {7, 8}},
                   {4, {0x00, 0x00, 0x40}},
                   {5, {0x01, 0x00, 0x00, 0x00, 0xFF, 0x00, 0x00, 0x00}},
                   {6, {0xFF, 0xFF, 0xFF, 0x7F, 0xFF, 0xFF}},
                   {7, {0x80, 0x00, 0x00, 0x04}},
                   {9, {0xEF, 0xFF}},
                   {11, enc::Concat({{0xC0, 0x12, 0x34, 0x56}, enc::Callsign("TEST1")})},
                   {12, {0xFF, 0xFF}},
                   {13, status},
                   {17, {0xFF, 0x9C}},
                   {27, {0xA4, 0x00, 0x10, 0xFF, 0xFF, 0x00, 0x01, 0x00, 0x02, 0xFF, 0x01}}});
  Harness h;
  h.Feed(enc::Block(62, {record}), 7);
  ASSERT_EQ(h.tracks.size(), 1u) << (h.rejects.empty() ? "" : h.rejects[0].first.message);
  const AsterixSystemTrack& t = h.tracks[0];
  EXPECT_EQ(t.sac, 7);
  EXPECT_EQ(t.sic, 8);
  EXPECT_DOUBLE_EQ(*t.time_of_track_s, 0.5);
  EXPECT_DOUBLE_EQ(*t.latitude_deg, 90.0);
  EXPECT_DOUBLE_EQ(*t.longitude_deg, -90.0);
  EXPECT_DOUBLE_EQ(*t.x_m, -0.5);
  EXPECT_DOUBLE_EQ(*t.y_m, 4194303.5);
  EXPECT_DOUBLE_EQ(*t.vx_mps, -8192.0);
  EXPECT_DOUBLE_EQ(*t.vy_mps, 1.0);
  EXPECT_EQ(t.mode3a->code, 07777);
  EXPECT_TRUE(t.mode3a->not_validated);
  EXPECT_TRUE(t.mode3a->garbled);
  EXPECT_TRUE(t.mode3a->changed);
  EXPECT_DOUBLE_EQ(*t.flight_level, -25.0);
  EXPECT_EQ(*t.address, 0x123456u);
  EXPECT_EQ(t.callsign, "TEST1");
  EXPECT_EQ(*t.track_number, 0xFFFF);
  ASSERT_TRUE(t.status);
  const AsterixTrackStatus& s = *t.status;
  EXPECT_EQ(s.octets, 7);
  EXPECT_TRUE(s.mono_sensor && s.spi && s.geometric_height_reliable && s.tentative);
  EXPECT_EQ(s.altitude_source, 7);
  EXPECT_TRUE(s.simulated && s.last_message && s.first_message && s.flight_plan_correlated &&
              s.adsb_inconsistent && s.slave_track_promotion && s.background_service);
  EXPECT_TRUE(s.amalgamated && s.military_emergency && s.military_identification);
  EXPECT_EQ(s.mode4, 3);
  EXPECT_EQ(s.mode5, 3);
  EXPECT_TRUE(s.coasting && s.psr_coasting && s.ssr_coasting && s.mode_s_coasting &&
              s.adsb_coasting && s.special_used_code && s.assigned_code_conflict);
  EXPECT_EQ(s.surveillance_data_source, 2);  // 0xB6 = 10'110'1'1'0
  EXPECT_EQ(s.emergency, 6);
  EXPECT_TRUE(s.potential_false_track && s.flight_plan_data);
  EXPECT_TRUE(s.duplicate_mode3a && s.duplicate_flight_plan && s.duplicate_manual && s.surface &&
              s.duplicate_flight_id && s.inconsistent_emergency && s.mlat_coasting);
  EXPECT_TRUE(s.mode5_coasting);
  ASSERT_TRUE(t.accuracy);
  EXPECT_DOUBLE_EQ(*t.accuracy->sigma_x_m, 8.0);
  EXPECT_DOUBLE_EQ(*t.accuracy->sigma_y_m, 32767.5);
  EXPECT_DOUBLE_EQ(*t.accuracy->sigma_latitude_deg, kLat25);
  EXPECT_DOUBLE_EQ(*t.accuracy->sigma_longitude_deg, 2 * kLat25);
  EXPECT_DOUBLE_EQ(*t.accuracy->sigma_vx_mps, 63.75);
  EXPECT_DOUBLE_EQ(*t.accuracy->sigma_vy_mps, 0.25);
  EXPECT_EQ(t.items_skipped, 0);
  EXPECT_EQ(t.received_ns, 7);
  EXPECT_EQ(h.decoder.counters().system_tracks, 1);
}

TEST(AsterixCat062, EncodedTrackRoundTripsAtTheLimits) {
  AsterixSystemTrack low = FullTrack();
  low.latitude_deg = -90.0;
  low.longitude_deg = -180.0;
  low.x_m = -4194304.0;
  low.y_m = -0.5;
  low.vx_mps = -8192.0;
  low.vy_mps = -0.25;
  low.flight_level = -15.0;
  low.time_of_track_s = 0.0;
  low.track_number = 0;
  low.status->octets = 7;  // the whole FX chain
  low.status->mode5_coasting = true;
  low.status->mlat_coasting = true;
  low.geometric_altitude_ft = -204800.0;  // the two's complement limits
  low.barometric_altitude_fl = -4096.0;
  low.barometric_altitude_qnh = false;
  low.emitter_category = 0;
  AsterixSystemTrack high = FullTrack();
  high.latitude_deg = 90.0;
  high.longitude_deg = 180.0;  // fits the 32-bit field: 2^25 × 180/2^25
  high.x_m = 4194303.5;
  high.vx_mps = 8191.75;
  high.flight_level = 8191.75;
  high.time_of_track_s = 86399.9921875;
  high.track_number = 65535;
  high.accuracy->sigma_x_m = 32767.5;
  high.accuracy->sigma_vx_mps = 63.75;
  high.status = AsterixTrackStatus{};  // the first part only
  high.status->tentative = true;
  high.status->altitude_source = 7;
  high.geometric_altitude_ft = 0x7FFF * 6.25;
  high.barometric_altitude_fl = 4095.75;
  high.emitter_category = 255;  // any value the bits hold
  // A track with only some subfields: no ID, no APW or ATV.
  AsterixSystemTrack sparse;
  sparse.sac = 1;
  sparse.sic = 2;
  sparse.address = 0xA00001;
  sparse.accuracy = AsterixTrackAccuracy{};
  sparse.accuracy->sigma_x_m = 1.0;
  sparse.accuracy->sigma_y_m = 1.5;
  Harness h;
  h.Feed(enc::Block(62, {enc::TrackRecord(low), enc::TrackRecord(high), enc::TrackRecord(sparse)}));
  ASSERT_EQ(h.tracks.size(), 3u) << (h.rejects.empty() ? "" : h.rejects[0].first.message);
  ExpectSameTrack(h.tracks[0], low);
  ExpectSameTrack(h.tracks[1], high);
  ExpectSameTrack(h.tracks[2], sparse);
  EXPECT_TRUE(h.tracks[2].callsign.empty());
}

TEST(AsterixCat062, SkipsEveryItemAndSubfieldNotDecoded) {
  const AsterixSystemTrack want = FullTrack();
  auto items = enc::TrackItems(want);
  for (const auto& [frn, bytes] : Cat062Others()) items[frn] = bytes;
  // 380 with all 28 subfields, ADR, ID and EMC among them; 500 with all 8.
  auto sub380 = Cat062_380Others();
  sub380[0] = {0x48, 0x40, 0xD6};
  sub380[1] = enc::Callsign("KLM605");
  sub380[20] = {5};
  items[11] = enc::Compound(sub380);
  EXPECT_EQ(items[11][3], 0xFE);  // 4 primary octets, the last with subfields 22..28
  const AsterixTrackAccuracy& a = *want.accuracy;
  const auto u16 = [](double v, double lsb) {
    const auto n = static_cast<unsigned>(std::lround(v / lsb));
    return Bytes{static_cast<std::uint8_t>(n >> 8), static_cast<std::uint8_t>(n)};
  };
  items[27] = enc::Compound(
      {{0, enc::Concat({u16(*a.sigma_x_m, 0.5), u16(*a.sigma_y_m, 0.5)})},
       {1, {0xFF, 0x00}},
       {2, enc::Concat({u16(*a.sigma_latitude_deg, kLat25), u16(*a.sigma_longitude_deg, kLat25)})},
       {3, {0x10}},
       {4, {0x08}},
       {5,
        {static_cast<std::uint8_t>(*a.sigma_vx_mps * 4),
         static_cast<std::uint8_t>(*a.sigma_vy_mps * 4)}},
       {6, {0x01, 0x02}},
       {7, {0x20}}});
  Harness h;
  h.Feed(enc::Block(62, {enc::Record(items), enc::TrackRecord(want)}));
  ASSERT_EQ(h.tracks.size(), 2u) << (h.rejects.empty() ? "" : h.rejects[0].first.message);
  ExpectSameTrack(h.tracks[0], want);
  ExpectSameTrack(h.tracks[1], want);
  EXPECT_EQ(h.tracks[0].items_skipped, 16);  // 35 FRNs − 6 spare − 13 decoded
  // Each item alone among the decoded ones.
  for (const auto& [frn, bytes] : Cat062Others()) {
    auto one = enc::TrackItems(want);
    one[frn] = bytes;
    Harness g;
    g.Feed(enc::Block(62, {enc::Record(one), enc::TrackRecord(want)}));
    ASSERT_EQ(g.tracks.size(), 2u)
        << "FRN " << frn << (g.rejects.empty() ? "" : ": " + g.rejects[0].first.message);
    ExpectSameTrack(g.tracks[0], want);
    EXPECT_EQ(g.tracks[0].items_skipped, 1) << "FRN " << frn;
  }
  // Each other I062/380 subfield alone with ADR and ID: a wrong length
  // would shift the items after I062/380 and the next record.
  for (const auto& [index, bytes] : Cat062_380Others()) {
    auto one = enc::TrackItems(want);
    one[11] = enc::Compound(
        {{0, {0x48, 0x40, 0xD6}}, {1, enc::Callsign("KLM605")}, {20, {5}}, {index, bytes}});
    Harness g;
    g.Feed(enc::Block(62, {enc::Record(one), enc::TrackRecord(want)}));
    ASSERT_EQ(g.tracks.size(), 2u) << "I062/380 subfield " << index + 1
                                   << (g.rejects.empty() ? "" : ": " + g.rejects[0].first.message);
    ExpectSameTrack(g.tracks[0], want);
  }
}

TEST(AsterixEncode, RefusesWhatTheFieldsCannotHoldAndNamesIt) {
  auto refused = [](const auto& value, const std::string& part) {
    auto r = EncodeAsterixRecord(value);
    if (r) {
      ADD_FAILURE() << "accepted, expected a refusal naming " << part;
      return;
    }
    EXPECT_NE(r.error().message.find(part), std::string::npos) << r.error().message;
  };
  AsterixAdsbReport r = FullAdsb();
  r.latitude_deg = 90.5;
  refused(r, "CAT021 record 1: I021/130 latitude 90.5");
  r = FullAdsb();
  r.longitude_hr_deg = std::nan("");
  refused(r, "I021/131 longitude nan");
  r = FullAdsb();
  r.callsign = "dlh1";
  refused(r, "I021/170 call sign \"dlh1\"");
  r = FullAdsb();
  r.callsign = "ABCDEFGHI";
  refused(r, "more than 8");
  r = FullAdsb();
  r.position_time_s = 86400.0;
  refused(r, "I021/071 time of day 86400");
  r = FullAdsb();
  r.position_received_s = -0.5;
  refused(r, "I021/073");
  r = FullAdsb();
  r.flight_level = 8192.0;
  refused(r, "I021/145 FL 8192");
  r = FullAdsb();
  r.address = 0x1000000;
  refused(r, "I021/080 address 16777216");
  r = FullAdsb();
  r.quality->nac_p = 16;
  refused(r, "I021/090 NACp 16");
  r = FullAdsb();
  r.ground_speed_kt = -1.0;
  refused(r, "I021/160 GS");
  r = FullAdsb();
  r.track_deg.reset();
  refused(r, "I021/160: GS and TA go together");
  AsterixSystemTrack t = FullTrack();
  t.x_m = 4194304.0;
  refused(t, "CAT062 record 1: I062/100 X (m) 4.1943e+06");
  t = FullTrack();
  t.vy_mps = -8192.25;
  refused(t, "I062/185 VY");
  t = FullTrack();
  t.accuracy->sigma_vx_mps = 64.0;
  refused(t, "I062/500 ATV X");
  t = FullTrack();
  t.mode3a->code = 010000;
  refused(t, "I062/060 Mode-3/A 4096");
  t = FullTrack();
  t.status->emergency = 8;
  refused(t, "I062/080 EMS 8");
  t = FullTrack();
  t.geometric_altitude_ft = 204800.0;
  refused(t, "I062/130 altitude (ft) 204800");
  t = FullTrack();
  t.barometric_altitude_fl = -4096.25;
  refused(t, "I062/135 CTB (FL) -4096.25");
  t = FullTrack();
  t.barometric_altitude_fl.reset();
  refused(t, "I062/135: QNH without CTB");
  AsterixPlot p = FullPlot();
  p.rho_nm = 256.0;
  refused(p, "CAT048 record 1: I048/040 RHO 256");
  p = FullPlot();
  p.flight_level->flight_level = 2048.0;
  refused(p, "I048/090 FL 2048");
  p = FullPlot();
  p.track_number = 4096;
  refused(p, "I048/161 TRN 4096");
  AsterixServiceMessage m = NorthMarker();
  m.source_latitude_deg.reset();
  refused(m, "I034/120");
  // A block names the record; no record, or more than LEN holds, is no block.
  std::vector<AsterixAdsbReport> reports(3, FullAdsb());
  reports[2].latitude_deg = -91.0;
  const auto block = EncodeAsterixBlock(reports);
  ASSERT_FALSE(block);
  EXPECT_NE(block.error().message.find("CAT021 record 3: I021/130 latitude -91"),
            std::string::npos);
  EXPECT_FALSE(EncodeAsterixBlock(std::span<const AsterixSystemTrack>{}));
  std::vector<AsterixSystemTrack> many(2000, FullTrack());
  const auto big = EncodeAsterixBlock(many);
  ASSERT_FALSE(big);
  EXPECT_NE(big.error().message.find("65535"), std::string::npos);
}

TEST(AsterixEncode, RoundsWrapsAndFillsAsDocumented) {
  // Angles modulo 360 °; +180 ° in a 24-bit longitude is −180 °; a time
  // rounding up to 86400 s is midnight, 0.
  AsterixAdsbReport r = FullAdsb();
  r.track_deg = -90.0;
  r.longitude_deg = 180.0;
  r.position_time_s = 86399.999;
  AsterixPlot p = FullPlot();
  p.heading_deg = 720.5;
  p.theta_deg = 360.0;
  Harness h;
  h.Feed(enc::Concat({enc::Block(21, {enc::AdsbRecord(r)}), enc::Block(48, {enc::PlotRecord(p)})}));
  ASSERT_EQ(h.adsb.size(), 1u);
  ASSERT_EQ(h.plots.size(), 1u);
  EXPECT_DOUBLE_EQ(*h.adsb[0].track_deg, 270.0);
  EXPECT_DOUBLE_EQ(*h.adsb[0].longitude_deg, -180.0);
  EXPECT_DOUBLE_EQ(*h.adsb[0].position_time_s, 0.0);
  EXPECT_NEAR(*h.plots[0].heading_deg, 0.5, kAngleLsb / 2);
  EXPECT_DOUBLE_EQ(*h.plots[0].theta_deg, 0.0);
  // Extended items get the parts their flags need, even past `octets`.
  AsterixSystemTrack t = FullTrack();
  t.status = AsterixTrackStatus{};
  t.status->octets = 1;
  t.status->mode5_coasting = true;  // a flag of the seventh part
  const auto items = enc::TrackItems(t);
  EXPECT_EQ(items.at(13), (Bytes{0x01, 0x01, 0x01, 0x01, 0x01, 0x01, 0x80}));
  // An accuracy without a subfield is an empty compound, one octet 0.
  t.accuracy = AsterixTrackAccuracy{};
  EXPECT_EQ(enc::TrackItems(t).at(27), (Bytes{0x00}));
}

TEST(AsterixRefusal, Cat021AndCat062BadInputIsCountedWithoutCrash) {
  auto full21 = enc::AdsbItems(FullAdsb());
  for (const auto& [frn, bytes] : Cat021Others()) full21[frn] = bytes;
  auto full62 = enc::TrackItems(FullTrack());
  for (const auto& [frn, bytes] : Cat062Others()) full62[frn] = bytes;
  for (const auto& [cat, items] :
       {std::pair{std::uint8_t{21}, full21}, std::pair{std::uint8_t{62}, full62}}) {
    const Bytes block = enc::Block(cat, {enc::Record(items)});
    for (std::size_t n = 4; n < block.size(); ++n) {  // truncated, LEN fixed up to the cut
      Bytes cut(block.begin(), block.begin() + static_cast<std::ptrdiff_t>(n));
      cut[1] = static_cast<std::uint8_t>(n >> 8);
      cut[2] = static_cast<std::uint8_t>(n & 0xFF);
      Harness g = Decoded(cut);
      EXPECT_TRUE(g.adsb.empty() && g.tracks.empty()) << int{cat} << " cut at " << n;
      EXPECT_EQ(g.Rejected(AsterixReject::kItemOverrun) + g.Rejected(AsterixReject::kFspecOverrun),
                1)
          << int{cat} << " cut at " << n;
    }
    Bytes long_len = block;  // LEN one past the datagram
    long_len[2] = static_cast<std::uint8_t>(long_len[2] + 1);
    EXPECT_EQ(Decoded(long_len).Rejected(AsterixReject::kBlockLength), 1);
  }
  // FSPEC past the data; more FSPEC octets than the UAP has (021: 7, 062: 5).
  EXPECT_EQ(Decoded({21, 0, 5, 0x81, 0x01}).Rejected(AsterixReject::kFspecOverrun), 1);
  EXPECT_EQ(Decoded({21, 0, 11, 1, 1, 1, 1, 1, 1, 1, 0}).Rejected(AsterixReject::kFspecOverrun), 1);
  EXPECT_EQ(Decoded({62, 0, 9, 1, 1, 1, 1, 1, 0}).Rejected(AsterixReject::kFspecOverrun), 1);
  // Undefined FRNs: 062 FRN 2, 021 FRN 43.
  Harness u = Decoded({62, 0, 6, 0xC0, 7, 8});
  EXPECT_EQ(u.Rejected(AsterixReject::kUndefinedItem), 1);
  EXPECT_NE(u.rejects[0].first.message.find("CAT062 record 1"), std::string::npos);
  EXPECT_NE(u.rejects[0].first.message.find("FRN 2"), std::string::npos);
  EXPECT_EQ(
      Decoded({21, 0, 12, 0x81, 1, 1, 1, 1, 1, 0x40, 1, 2}).Rejected(AsterixReject::kUndefinedItem),
      1);
  // I062/500 with its undefined ninth subfield bit; named in the message.
  auto bad500 = enc::TrackItems(FullTrack());
  bad500[27] = {0x01, 0x40, 0x00};
  Harness b = Decoded(enc::Block(62, {enc::Record(bad500)}));
  ASSERT_EQ(b.rejects.size(), 1u);
  EXPECT_EQ(b.rejects[0].first.reason, AsterixReject::kUndefinedItem);
  EXPECT_NE(b.rejects[0].first.message.find("I062/500: subfield 9"), std::string::npos);
  // Missing I021/010 and I062/010; times of day from 86400 s.
  auto no_source21 = enc::AdsbItems(FullAdsb());
  no_source21.erase(1);
  auto late21 = enc::AdsbItems(FullAdsb());
  late21[12] = {0xA8, 0xC0, 0x00};
  auto late62 = enc::TrackItems(FullTrack());
  late62[4] = {0xFF, 0xFF, 0xFF};
  auto no_source62 = enc::TrackItems(FullTrack());
  no_source62.erase(1);
  Harness m = Decoded(enc::Concat(
      {enc::Block(21, {enc::Record(no_source21), enc::Record(late21), enc::AdsbRecord(FullAdsb())}),
       enc::Block(
           62, {enc::Record(late62), enc::Record(no_source62), enc::TrackRecord(FullTrack())})}));
  EXPECT_EQ(m.adsb.size(), 1u);
  EXPECT_EQ(m.tracks.size(), 1u);
  EXPECT_EQ(m.Rejected(AsterixReject::kMissingItem), 2);
  EXPECT_EQ(m.Rejected(AsterixReject::kValue), 2);
  ASSERT_EQ(m.rejects.size(), 4u);
  EXPECT_NE(m.rejects[1].first.message.find("I021/073 time of day 0xA8C000"), std::string::npos);
  EXPECT_NE(m.rejects[2].first.message.find("CAT062 record 1: I062/070"), std::string::npos);
  // A call sign outside Table 3-9 in I021/170 and I062/380 ID is dropped, counted.
  auto bad_id = enc::TrackItems(FullTrack());
  bad_id[11] = enc::Compound({{1, {0xFC, 0, 0, 0, 0, 0}}});
  auto bad_170 = enc::AdsbItems(FullAdsb());
  bad_170[29] = {0xFC, 0, 0, 0, 0, 0};
  Harness c = Decoded(
      enc::Concat({enc::Block(62, {enc::Record(bad_id)}), enc::Block(21, {enc::Record(bad_170)})}));
  ASSERT_EQ(c.tracks.size(), 1u);
  ASSERT_EQ(c.adsb.size(), 1u);
  EXPECT_TRUE(c.tracks[0].callsign_dropped);
  EXPECT_FALSE(c.tracks[0].address);
  EXPECT_TRUE(c.adsb[0].callsign_dropped);
  EXPECT_EQ(c.decoder.counters().callsigns_dropped, 2);
}

TEST(AsterixDatagram, AllFourCategoriesInOneDatagram) {
  const Bytes datagram =
      enc::Concat({enc::Block(48, {enc::PlotRecord(FullPlot())}),
                   enc::Block(21, {enc::AdsbRecord(FullAdsb()), enc::AdsbRecord(FullAdsb())}),
                   enc::Block(34, {enc::ServiceRecord(NorthMarker())}),
                   enc::Block(62, {enc::TrackRecord(FullTrack())})});
  Harness h;
  h.Feed(datagram);
  const auto& k = h.decoder.counters();
  EXPECT_EQ(k.blocks, 4);
  EXPECT_EQ(k.records, 5);
  EXPECT_EQ(k.plots, 1);
  EXPECT_EQ(k.adsb_reports, 2);
  EXPECT_EQ(k.service_messages, 1);
  EXPECT_EQ(k.system_tracks, 1);
  EXPECT_EQ(k.rejected_total(), 0);
  EXPECT_EQ(h.adsb.size(), 2u);
  EXPECT_EQ(h.tracks.size(), 1u);
  // Empty handlers are fine.
  AsterixDecoder quiet{AsterixHandlers{}};
  quiet.Feed(datagram, 0);
  EXPECT_EQ(quiet.counters().records, 5);
}

TEST(AsterixRefusal, Cat021AndCat062GarbageNeverCrashesAndCountersAddUp) {
  std::mt19937 rng(2162);
  Harness h;
  for (int n = 0; n < 3000; ++n) {
    Bytes d(rng() % 200);
    for (auto& b : d) b = static_cast<std::uint8_t>(rng());
    if (!d.empty()) d[0] = n % 2 == 0 ? 21 : 62;
    if (d.size() >= 3) {
      d[1] = static_cast<std::uint8_t>(d.size() >> 8);
      d[2] = static_cast<std::uint8_t>(d.size() & 0xFF);
    }
    h.Feed(d);
  }
  const auto& k = h.decoder.counters();
  EXPECT_EQ(k.adsb_reports, static_cast<std::int64_t>(h.adsb.size()));
  EXPECT_EQ(k.system_tracks, static_cast<std::int64_t>(h.tracks.size()));
  EXPECT_EQ(k.rejected_total(), static_cast<std::int64_t>(h.rejects.size()));
  EXPECT_LE(k.adsb_reports + k.system_tracks, k.records);
  EXPECT_GT(k.records, 0);
}

// --- categories and altitude datums (issue 22) ----------------------------------

TEST(AsterixCategory, EmitterCategoryCodesOfCat021AndCat062) {
  // [021] Ed. 2.7 I021/020 ECAT and [062] Ed. 1.21 I062/380 #21 EMC, one
  // table: every code 0..255 against the spec's meaning of it.
  for (int code = 0; code < 256; ++code) {
    ObjectCategory want = ObjectCategory::kMannedAircraft;  // 0, 1–6, 11, 15, reserved 7–9, 17–19
    if (code == 10) want = ObjectCategory::kRotorcraft;
    if (code == 12) want = ObjectCategory::kBalloon;
    if (code == 13) want = ObjectCategory::kUas;
    if (code == 14 || code == 16 || code >= 20) want = ObjectCategory::kUnknown;
    EXPECT_EQ(AsterixEmitterCategory(static_cast<std::uint8_t>(code)), want) << "code " << code;
  }
}

TEST(AsterixCategory, HandMadeCat021EmitterCategoryReachesTheAircraftReport) {
  // Given I021/010, 080 0x4CA2D6, 130 LAT 0x100000 = 22.5 °, LON 0x080000 =
  // 11.25 °, and 020 (FRN 30) ECAT 10 = rotorcraft, then 12, 13, 0 and none.
  const auto record = [](std::optional<std::uint8_t> ecat) {
    enc::Items items{
        {1, {0, 2}}, {6, {0x10, 0x00, 0x00, 0x08, 0x00, 0x00}}, {11, {0x4C, 0xA2, 0xD6}}};
    if (ecat) items[30] = {*ecat};
    return enc::Record(items);
  };
  Harness h;
  h.Feed(enc::Block(21, {record(10), record(12), record(13), record(0), record(std::nullopt)}));
  ASSERT_EQ(h.adsb.size(), 5u) << (h.rejects.empty() ? "" : h.rejects[0].first.message);
  EXPECT_EQ(h.adsb[0].emitter_category, std::optional<std::uint8_t>(10));
  EXPECT_EQ(h.adsb[0].items_skipped, 0);
  EXPECT_FALSE(h.adsb[4].emitter_category);
  const ObjectCategory want[] = {ObjectCategory::kRotorcraft, ObjectCategory::kBalloon,
                                 ObjectCategory::kUas, ObjectCategory::kMannedAircraft,
                                 ObjectCategory::kMannedAircraft};
  for (std::size_t i = 0; i < 5; ++i) {
    const auto report = AsterixAdsbToReport(h.adsb[i], 1);
    ASSERT_TRUE(report);
    EXPECT_DOUBLE_EQ(report->latitude_deg, 22.5);
    EXPECT_EQ(report->category, want[i]) << "record " << i + 1;
  }
}

TEST(AsterixCategory, HandMadeCat062EmitterCategoryAndAddressSayWhatATrackIs) {
  // Given I062/010 and 040, and 380 with EMC alone (primary subfield octets
  // 0x01 0x01 0x02: FX, FX, bit 2 of the third = subfield #21), with ADR
  // alone (0x80), or no 380.
  const Bytes emc_uas = {0x01, 0x01, 0x02, 13};
  const Bytes emc_rotorcraft = {0x01, 0x01, 0x02, 10};
  const Bytes adr = {0x80, 0x48, 0x40, 0xD6};
  const auto record = [](std::optional<Bytes> i380) {
    enc::Items items{{1, {9, 9}}, {12, {0x00, 0x01}}};
    if (i380) items[11] = *i380;
    return enc::Record(items);
  };
  Harness h;
  h.Feed(
      enc::Block(62, {record(emc_uas), record(emc_rotorcraft), record(adr), record(std::nullopt)}));
  ASSERT_EQ(h.tracks.size(), 4u) << (h.rejects.empty() ? "" : h.rejects[0].first.message);
  EXPECT_EQ(h.tracks[0].emitter_category, std::optional<std::uint8_t>(13));
  EXPECT_FALSE(h.tracks[0].address);
  EXPECT_EQ(h.tracks[0].items_skipped, 0);
  EXPECT_EQ(AsterixSystemTrackCategory(h.tracks[0]), ObjectCategory::kUas);
  EXPECT_EQ(AsterixSystemTrackCategory(h.tracks[1]), ObjectCategory::kRotorcraft);
  EXPECT_EQ(AsterixSystemTrackCategory(h.tracks[2]), ObjectCategory::kMannedAircraft);  // Mode S
  EXPECT_EQ(AsterixSystemTrackCategory(h.tracks[3]), ObjectCategory::kUnknown);  // primary only
  // EMC wins over the address: an ADS-B UAV has an address too.
  AsterixSystemTrack both = h.tracks[2];
  both.emitter_category = 13;
  EXPECT_EQ(AsterixSystemTrackCategory(both), ObjectCategory::kUas);
}

TEST(AsterixAltitude, HandMadeCat062AltitudesAndTheirDatums) {
  // Given I062/010, 040 and, bit by bit from [062] Ed. 1.21:
  //   080 first part MON SPI MRH SRC(3) CNF FX: MRH 1 SRC 1 (GNSS) = 0x24,
  //       MRH 0 SRC 1 = 0x04, MRH 1 SRC 6 (default height) = 0x38;
  //   130 0x0190 = 400 × 6.25 = 2500 ft (above the WGS-84 ellipsoid);
  //   135 0x80C8 = QNH applied, CTB 200 / 4 = FL 50; 0x00C8 without QNH;
  //   136 0x0064 = FL 25.
  const auto record = [](std::optional<std::uint8_t> status, bool i130,
                         std::optional<std::uint8_t> i135_high, bool i136) {
    enc::Items items{{1, {9, 9}}, {12, {0x00, 0x01}}};
    if (status) items[13] = {*status};
    if (i136) items[17] = {0x00, 0x64};
    if (i130) items[18] = {0x01, 0x90};
    if (i135_high) items[19] = {*i135_high, 0xC8};
    return enc::Record(items);
  };
  Harness h;
  h.Feed(enc::Block(62, {
                            record(0x24, true, 0x80, true),           // 1: MRH, GNSS
                            record(0x04, true, 0x80, true),           // 2: baro more reliable
                            record(0x04, true, 0x80, false),          // 3: no 136: 135, QNH
                            record(0x04, true, 0x00, false),          // 4: 135 without QNH
                            record(0x04, true, std::nullopt, false),  // 5: 130 alone
                            record(0x38, true, std::nullopt, false),  // 6: a default height
                            record(std::nullopt, true, std::nullopt, false),   // 7: no SRC
                            record(std::nullopt, false, std::nullopt, false),  // 8: nothing
                        }));
  ASSERT_EQ(h.tracks.size(), 8u) << (h.rejects.empty() ? "" : h.rejects[0].first.message);
  EXPECT_DOUBLE_EQ(*h.tracks[0].geometric_altitude_ft, 2500.0);
  EXPECT_DOUBLE_EQ(*h.tracks[0].barometric_altitude_fl, 50.0);
  EXPECT_TRUE(h.tracks[0].barometric_altitude_qnh);
  EXPECT_FALSE(h.tracks[3].barometric_altitude_qnh);
  EXPECT_DOUBLE_EQ(*h.tracks[0].flight_level, 25.0);
  EXPECT_EQ(h.tracks[0].items_skipped, 0);
  struct Want {
    double feet;
    AltitudeSource source;
    bool qnh;
  };
  const std::optional<Want> want[] = {Want{2500.0, AltitudeSource::kGeometric, false},
                                      Want{2500.0, AltitudeSource::kPressure, false},
                                      Want{5000.0, AltitudeSource::kPressure, true},
                                      Want{5000.0, AltitudeSource::kPressure, false},
                                      Want{2500.0, AltitudeSource::kGeometric, false},
                                      std::nullopt,
                                      std::nullopt,
                                      std::nullopt};
  for (std::size_t i = 0; i < 8; ++i) {
    const auto got = AsterixSystemTrackAltitude(h.tracks[i]);
    ASSERT_EQ(got.has_value(), want[i].has_value()) << "record " << i + 1;
    if (!got) continue;
    EXPECT_DOUBLE_EQ(got->altitude_ft, want[i]->feet) << "record " << i + 1;
    EXPECT_EQ(got->source, want[i]->source) << "record " << i + 1;
    EXPECT_EQ(got->qnh_corrected, want[i]->qnh) << "record " << i + 1;
  }
  // Record 2's measured flight level is FL 25: 2500 ft barometric.
  EXPECT_DOUBLE_EQ(*h.tracks[1].flight_level * 100.0, 2500.0);
}

TEST(AsterixAltitude, EverySrcOfI062_080DecidesWhetherI062_130IsTaken) {
  // [062] 080 SRC: 1 GNSS, 2 3D radar, 3 triangulation, 7 multilateration
  // are measurements; 0 no source, 4 coverage, 5 speed table, 6 default are not.
  for (int src = 0; src < 8; ++src) {
    AsterixSystemTrack t;
    t.geometric_altitude_ft = 1000.0;
    t.status = AsterixTrackStatus{};
    t.status->geometric_height_reliable = true;
    t.status->altitude_source = src;
    const bool measured = src == 1 || src == 2 || src == 3 || src == 7;
    const auto got = AsterixSystemTrackAltitude(t);
    EXPECT_EQ(got.has_value(), measured) << "SRC " << src;
    if (got) {
      EXPECT_EQ(got->source, AltitudeSource::kGeometric);
    }
  }
}

}  // namespace
}  // namespace wellclear::feeds
