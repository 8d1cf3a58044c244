// libFuzzer target: arbitrary bytes as an ASTERIX datagram on UDP, three
// ways — as sent; as the records of one CAT048 block and of one CAT034
// block with a LEN that fits, so the fuzzer reaches the record walk and the
// item decoding past the block header; and every plot and service message
// decoded is encoded again with the test encoder and decoded to the same
// fields. The counters must agree with the callbacks. Built by fuzz.sh.
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "asterix_encoder.hpp"

#include "wellclear/feeds/asterix.hpp"

namespace {

using namespace wellclear::feeds;
namespace enc = asterix_encoder;

bool SameDescriptor(const std::optional<AsterixTargetDescriptor>& a,
                    const std::optional<AsterixTargetDescriptor>& b) {
  if (a.has_value() != b.has_value()) return false;
  if (!a) return true;
  return a->type == b->type && a->simulated == b->simulated && a->rdp_chain_2 == b->rdp_chain_2 &&
         a->spi == b->spi && a->field_monitor == b->field_monitor && a->test == b->test &&
         a->extended_range == b->extended_range && a->x_pulse == b->x_pulse &&
         a->military_emergency == b->military_emergency &&
         a->military_identification == b->military_identification && a->foe_fri == b->foe_fri &&
         a->octets == b->octets;
}

bool SamePlot(const AsterixPlot& a, const AsterixPlot& b) {
  const auto same3a = [](const AsterixMode3A& x, const AsterixMode3A& y) {
    return x.code == y.code && x.not_validated == y.not_validated && x.garbled == y.garbled &&
           x.smoothed == y.smoothed;
  };
  const auto samefl = [](const AsterixFlightLevel& x, const AsterixFlightLevel& y) {
    return x.flight_level == y.flight_level && x.not_validated == y.not_validated &&
           x.garbled == y.garbled;
  };
  return a.sac == b.sac && a.sic == b.sic && a.time_of_day_s == b.time_of_day_s &&
         SameDescriptor(a.descriptor, b.descriptor) && a.rho_nm == b.rho_nm &&
         a.theta_deg == b.theta_deg && a.mode3a.has_value() == b.mode3a.has_value() &&
         (!a.mode3a || same3a(*a.mode3a, *b.mode3a)) &&
         a.flight_level.has_value() == b.flight_level.has_value() &&
         (!a.flight_level || samefl(*a.flight_level, *b.flight_level)) && a.address == b.address &&
         a.callsign == b.callsign && a.track_number == b.track_number &&
         a.ground_speed_kt == b.ground_speed_kt && a.heading_deg == b.heading_deg;
}

bool SameService(const AsterixServiceMessage& a, const AsterixServiceMessage& b) {
  return a.sac == b.sac && a.sic == b.sic && a.type == b.type &&
         a.time_of_day_s == b.time_of_day_s && a.sector_deg == b.sector_deg &&
         a.rotation_period_s == b.rotation_period_s && a.source_height_m == b.source_height_m &&
         a.source_latitude_deg == b.source_latitude_deg &&
         a.source_longitude_deg == b.source_longitude_deg;
}

void CheckPlot(const AsterixPlot& p) {
  std::vector<AsterixPlot> back;
  AsterixDecoder again([&](const AsterixPlot& q) { back.push_back(q); }, nullptr, nullptr);
  again.Feed(enc::Block(kAsterixCat048, {enc::PlotRecord(p)}), 0);
  if (back.size() != 1 || !SamePlot(back[0], p)) __builtin_trap();
}

void CheckService(const AsterixServiceMessage& m) {
  std::vector<AsterixServiceMessage> back;
  AsterixDecoder again(
      nullptr, [&](const AsterixServiceMessage& q) { back.push_back(q); }, nullptr);
  again.Feed(enc::Block(kAsterixCat034, {enc::ServiceRecord(m)}), 0);
  if (back.size() != 1 || !SameService(back[0], m)) __builtin_trap();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::span<const std::uint8_t> bytes(data, size);
  std::int64_t plots = 0, services = 0, rejects = 0;
  AsterixDecoder decoder(
      [&](const AsterixPlot& p) {
        ++plots;
        // The encoder writes 1–2 descriptor octets plus zero octets: the
        // later extensions' flags are not fields of AsterixPlot.
        CheckPlot(p);
      },
      [&](const AsterixServiceMessage& m) {
        ++services;
        CheckService(m);
      },
      [&](const AsterixError&, std::int64_t) { ++rejects; });
  decoder.Feed(bytes, 1);
  if (size <= 0xFFFF - kAsterixBlockHeader) {
    for (const std::uint8_t category : {kAsterixCat048, kAsterixCat034}) {
      std::vector<std::uint8_t> block{category, 0, 0};
      block.insert(block.end(), bytes.begin(), bytes.end());
      block[1] = static_cast<std::uint8_t>(block.size() >> 8);
      block[2] = static_cast<std::uint8_t>(block.size() & 0xFF);
      decoder.Feed(block, 2);
    }
  }
  const auto& c = decoder.counters();
  if (c.plots != plots || c.service_messages != services || c.rejected_total() != rejects ||
      c.plots + c.service_messages > c.records) {
    __builtin_trap();
  }
  return 0;
}
