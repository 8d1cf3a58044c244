#pragma once

// An ASTERIX encoder for tests, built from the item layouts of CAT048
// Ed. 1.32 and CAT034 Ed. 1.29 (asterix-specs cat-1.32.ast, cat-1.29.ast)
// and written apart from the decoder: records are maps FRN → item bytes,
// and each item is built by its own layout. The FSPEC has as few octets as
// the highest FRN present needs [P1 record]. Decoding the output gives the
// values back to each field's resolution: times to 1/128 s, RHO to 1/256
// NM, angles to 360/2^16 ° (sector 360/2^8 °), FL to 1/4, speed to 2^-14
// NM/s.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <initializer_list>
#include <map>
#include <string_view>
#include <vector>

#include "wellclear/feeds/asterix.hpp"

namespace wellclear::feeds::asterix_encoder {

using Bytes = std::vector<std::uint8_t>;
using Items = std::map<int, Bytes>;  // FRN (1-based) → the item's bytes

inline std::uint32_t Round(double value, double lsb, std::uint32_t max) {
  const double n = std::round(value / lsb);
  if (n <= 0) return 0;
  return n >= max ? max : static_cast<std::uint32_t>(n);
}

inline Bytes Be(std::uint32_t value, int bytes) {
  Bytes out;
  for (int i = bytes - 1; i >= 0; --i) out.push_back(static_cast<std::uint8_t>(value >> (8 * i)));
  return out;
}

/// FSPEC + items in FRN order [P1 record]. FRNs 1, 2, ... map to bits
/// 8..2 of octet 1, then of octet 2, ...; FX (bit 1) on all but the last.
inline Bytes Record(const Items& items) {
  const int highest = items.empty() ? 1 : items.rbegin()->first;
  const int octets = (highest + 6) / 7;
  Bytes out(static_cast<std::size_t>(octets), 0);
  for (const auto& [frn, bytes] : items) {
    const int index = frn - 1;
    out[static_cast<std::size_t>(index / 7)] |= static_cast<std::uint8_t>(0x80 >> (index % 7));
  }
  for (int i = 0; i + 1 < octets; ++i) out[static_cast<std::size_t>(i)] |= 0x01;
  for (const auto& [frn, bytes] : items) out.insert(out.end(), bytes.begin(), bytes.end());
  return out;
}

/// CAT, LEN (big-endian, header included), records [P1 block].
inline Bytes Block(std::uint8_t category, std::initializer_list<Bytes> records) {
  Bytes out{category, 0, 0};
  for (const Bytes& r : records) out.insert(out.end(), r.begin(), r.end());
  out[1] = static_cast<std::uint8_t>(out.size() >> 8);
  out[2] = static_cast<std::uint8_t>(out.size() & 0xFF);
  return out;
}

inline Bytes Concat(std::initializer_list<Bytes> parts) {
  Bytes out;
  for (const Bytes& p : parts) out.insert(out.end(), p.begin(), p.end());
  return out;
}

// Item builders by length class [P1 items].

/// Extended: each part one octet of 7 data bits (given in bits 8..2), FX
/// set on all but the last.
inline Bytes Extended(std::initializer_list<std::uint8_t> parts) {
  Bytes out;
  for (const std::uint8_t p : parts) out.push_back(p & 0xFE);
  for (std::size_t i = 0; i + 1 < out.size(); ++i) out[i] |= 0x01;
  return out;
}
/// Repetitive: REP, then the elements (each `element.size()` bytes).
inline Bytes Repetitive(const std::vector<Bytes>& elements) {
  Bytes out{static_cast<std::uint8_t>(elements.size())};
  for (const Bytes& e : elements) out.insert(out.end(), e.begin(), e.end());
  return out;
}
/// Explicit: a length octet counting itself, then `payload`.
inline Bytes Explicit(const Bytes& payload) {
  Bytes out{static_cast<std::uint8_t>(payload.size() + 1)};
  out.insert(out.end(), payload.begin(), payload.end());
  return out;
}
/// Compound: primary subfield (subfield i at octet i / 7, bit 8 − i % 7;
/// FX on all but the last octet), then the subfields in order. `subfields`
/// maps the 0-based subfield index to its bytes.
inline Bytes Compound(const std::map<int, Bytes>& subfields) {
  const int highest = subfields.empty() ? 0 : subfields.rbegin()->first;
  const int octets = highest / 7 + 1;
  Bytes out(static_cast<std::size_t>(octets), 0);
  for (const auto& [i, bytes] : subfields) {
    out[static_cast<std::size_t>(i / 7)] |= static_cast<std::uint8_t>(0x80 >> (i % 7));
  }
  for (int i = 0; i + 1 < octets; ++i) out[static_cast<std::size_t>(i)] |= 0x01;
  for (const auto& [i, bytes] : subfields) out.insert(out.end(), bytes.begin(), bytes.end());
  return out;
}

/// I048/240 and ICAO Annex 10 Vol IV Table 3-9: 'A'–'Z' → 1–26, space →
/// 32, '0'–'9' → 48–57 (anything else → 0); padded with spaces to 8.
inline Bytes Callsign(std::string_view text) {
  std::uint64_t bits = 0;
  for (int i = 0; i < 8; ++i) {
    const char c = i < static_cast<int>(text.size()) ? text[static_cast<std::size_t>(i)] : ' ';
    unsigned code = 0;
    if (c >= 'A' && c <= 'Z') code = static_cast<unsigned>(c - 'A' + 1);
    if (c == ' ') code = 32;
    if (c >= '0' && c <= '9') code = static_cast<unsigned>(c - '0' + 48);
    bits = (bits << 6) | code;
  }
  Bytes out;
  for (int i = 5; i >= 0; --i) out.push_back(static_cast<std::uint8_t>(bits >> (8 * i)));
  return out;
}

/// The CAT048 items of `p`, by FRN (cat-1.32.ast "uap").
inline Items PlotItems(const AsterixPlot& p) {
  Items items;
  items[1] = {p.sac, p.sic};                                                            // I048/010
  if (p.time_of_day_s) items[2] = Be(Round(*p.time_of_day_s, 1.0 / 128, 0xFFFFFF), 3);  // /140
  if (p.descriptor) {  // I048/020: TYP SIM RDP SPI RAB FX | TST ERR XPP ME MI FOE/FRI FX
    const AsterixTargetDescriptor& d = *p.descriptor;
    const auto first = static_cast<std::uint8_t>(
        (static_cast<unsigned>(d.type) << 5) | (d.simulated ? 0x10 : 0) |
        (d.rdp_chain_2 ? 0x08 : 0) | (d.spi ? 0x04 : 0) | (d.field_monitor ? 0x02 : 0));
    const auto second =
        static_cast<std::uint8_t>((d.test ? 0x80 : 0) | (d.extended_range ? 0x40 : 0) |
                                  (d.x_pulse ? 0x20 : 0) | (d.military_emergency ? 0x10 : 0) |
                                  (d.military_identification ? 0x08 : 0) | ((d.foe_fri & 3) << 1));
    if (d.octets <= 1) {
      items[3] = Extended({first});
    } else {
      Bytes parts{first, second};
      for (int i = 2; i < d.octets; ++i) parts.push_back(0);
      items[3] = Bytes(parts.size());
      for (std::size_t i = 0; i < parts.size(); ++i) {
        items[3][i] = static_cast<std::uint8_t>((parts[i] & 0xFE) | (i + 1 < parts.size() ? 1 : 0));
      }
    }
  }
  if (p.rho_nm && p.theta_deg) {  // I048/040: RHO 1/256 NM, THETA 360/2^16 °
    const std::uint32_t theta = Round(*p.theta_deg, 360.0 / 65536, 65536) & 0xFFFF;
    items[4] = Concat({Be(Round(*p.rho_nm, 1.0 / 256, 0xFFFF), 2), Be(theta, 2)});
  }
  if (p.mode3a) {  // I048/070: V G L spare MODE3A(12)
    const AsterixMode3A& m = *p.mode3a;
    items[5] = Be((m.not_validated ? 0x8000u : 0) | (m.garbled ? 0x4000u : 0) |
                      (m.smoothed ? 0x2000u : 0) | (m.code & 0x0FFFu),
                  2);
  }
  if (p.flight_level) {  // I048/090: V G FL(14, two's complement, 1/4 FL)
    const AsterixFlightLevel& f = *p.flight_level;
    const auto fl = static_cast<std::int32_t>(std::lround(f.flight_level * 4));
    items[6] = Be((f.not_validated ? 0x8000u : 0) | (f.garbled ? 0x4000u : 0) |
                      (static_cast<std::uint32_t>(fl) & 0x3FFFu),
                  2);
  }
  if (p.address) items[8] = Be(*p.address & 0xFFFFFF, 3);            // I048/220
  if (!p.callsign.empty()) items[9] = Callsign(p.callsign);          // I048/240
  if (p.track_number) items[11] = Be(*p.track_number & 0x0FFFu, 2);  // I048/161
  if (p.ground_speed_kt && p.heading_deg) {  // I048/200: GSP 2^-14 NM/s, HDG 360/2^16 °
    const std::uint32_t heading = Round(*p.heading_deg, 360.0 / 65536, 65536) & 0xFFFF;
    items[13] =
        Concat({Be(Round(*p.ground_speed_kt / 3600.0, 1.0 / 16384, 0xFFFF), 2), Be(heading, 2)});
  }
  return items;
}

/// The CAT034 items of `m`, by FRN (cat-1.29.ast "uap").
inline Items ServiceItems(const AsterixServiceMessage& m) {
  Items items;
  items[1] = {m.sac, m.sic};                                                            // I034/010
  items[2] = {m.type};                                                                  // I034/000
  if (m.time_of_day_s) items[3] = Be(Round(*m.time_of_day_s, 1.0 / 128, 0xFFFFFF), 3);  // /030
  if (m.sector_deg)
    items[4] = {static_cast<std::uint8_t>(Round(*m.sector_deg, 360.0 / 256, 256) & 0xFF)};
  if (m.rotation_period_s) items[5] = Be(Round(*m.rotation_period_s, 1.0 / 128, 0xFFFF), 2);
  if (m.source_height_m && m.source_latitude_deg && m.source_longitude_deg) {  // I034/120
    const auto lsb = 180.0 / 8388608.0;
    const auto h =
        static_cast<std::uint32_t>(static_cast<std::int32_t>(std::lround(*m.source_height_m)));
    const auto lat = static_cast<std::uint32_t>(
        static_cast<std::int32_t>(std::lround(*m.source_latitude_deg / lsb)));
    const auto lon = static_cast<std::uint32_t>(
        static_cast<std::int32_t>(std::lround(*m.source_longitude_deg / lsb)));
    items[11] = Concat({Be(h & 0xFFFF, 2), Be(lat & 0xFFFFFF, 3), Be(lon & 0xFFFFFF, 3)});
  }
  return items;
}

inline Bytes PlotRecord(const AsterixPlot& p) { return Record(PlotItems(p)); }
inline Bytes ServiceRecord(const AsterixServiceMessage& m) { return Record(ServiceItems(m)); }

}  // namespace wellclear::feeds::asterix_encoder
