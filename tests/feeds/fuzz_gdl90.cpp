// libFuzzer target: arbitrary bytes as GDL 90 on UDP port 4000, three ways —
// as two datagrams (split where the first byte says) through the decoder;
// as one clear message, decoded and, when it is a report, encoded and
// decoded again (the fields must come back); and framed with a good FCS
// through the decoder, so the fuzzer reaches the field decoding past the
// CRC. The spec's table CRC must equal the bitwise one. Built by fuzz.sh.
#include <cstddef>
#include <cstdint>
#include <span>

#include "gdl90_encoder.hpp"

#include "wellclear/feeds/gdl90.hpp"

namespace {

using namespace wellclear::feeds;

bool SameFields(const Gdl90Traffic& a, const Gdl90Traffic& b) {
  return a.alert_status == b.alert_status && a.address_type == b.address_type &&
         a.address == b.address && a.latitude_deg == b.latitude_deg &&
         a.longitude_deg == b.longitude_deg && a.pressure_altitude_ft == b.pressure_altitude_ft &&
         a.track_type == b.track_type && a.extrapolated == b.extrapolated &&
         a.airborne == b.airborne && a.nic == b.nic && a.nacp == b.nacp &&
         a.horizontal_velocity_kt == b.horizontal_velocity_kt &&
         a.vertical_velocity_fpm == b.vertical_velocity_fpm && a.track_deg == b.track_deg &&
         a.emitter_category == b.emitter_category && a.callsign == b.callsign &&
         a.emergency_code == b.emergency_code;
}

void CheckRoundTrip(std::span<const std::uint8_t> message) {
  auto decoded = DecodeGdl90Message(message);
  const auto* m = std::get_if<Gdl90Message>(&decoded);
  if (m == nullptr) return;
  const auto* t = std::get_if<Gdl90Traffic>(&m->body);
  if (t == nullptr) return;
  const auto again = DecodeGdl90Message(gdl90_encoder::ReportMessage(*t, m->id));
  const auto* m2 = std::get_if<Gdl90Message>(&again);
  if (m2 == nullptr || !SameFields(std::get<Gdl90Traffic>(m2->body), *t)) __builtin_trap();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::span<const std::uint8_t> bytes(data, size);
  if (Gdl90Crc(bytes) != gdl90_encoder::Crc(bytes)) __builtin_trap();

  wellclear::StampNs t = 0;
  std::size_t reports = 0;
  Gdl90Decoder decoder([&](const AircraftReport&) { ++reports; },
                       [](const Gdl90Error&, std::int64_t) {});
  const std::size_t cut = size == 0 ? 0 : data[0] % (size + 1);
  decoder.Feed(bytes.first(cut), ++t);
  decoder.Feed(bytes.subspan(cut), ++t);
  (void)ParseGdl90Frame(bytes);

  CheckRoundTrip(bytes);
  decoder.Restart();
  decoder.Feed(gdl90_encoder::Frame(bytes), ++t);
  const auto& c = decoder.counters();
  if (c.reports != static_cast<std::int64_t>(reports) || c.messages > c.frames) __builtin_trap();
  return 0;
}
