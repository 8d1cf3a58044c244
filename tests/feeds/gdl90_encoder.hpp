#pragma once

// A GDL 90 encoder for tests: the messages of 560-1058-00 Rev A built from
// field values (the decoder's own structs), framed as §2.2.1 says — FCS
// appended least significant byte first, then 0x7D/0x7E stuffed, then a
// flag at each end. Decoding its output gives the values back to each
// field's resolution. The FCS here is computed bit by bit, not with the
// decoder's table, so the two check each other.
//
// Values out of a field's range are clamped the way §3.5.1 says a GDL 90
// holds them (speed at 0xFFE, vertical rate at ±32640 fpm, altitude at
// 101350 ft); longitude +180° wraps to −180° (0x800000).

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <initializer_list>
#include <span>
#include <string_view>
#include <vector>

#include "wellclear/feeds/gdl90.hpp"

namespace wellclear::feeds::gdl90_encoder {

/// §2.2.3's FCS, bit by bit. The spec's table loop, crc = T[crc >> 8] ^
/// (crc << 8) ^ byte, shifts each message byte into the low end of the
/// register: it divides M(x) itself by x^16 + x^12 + x^5 + 1 (it is not
/// CRC-16/XMODEM, which divides M(x)·x^16). This is that division, one bit
/// at a time, most significant bit first.
inline std::uint16_t Crc(std::span<const std::uint8_t> bytes) {
  std::uint16_t crc = 0;
  for (const std::uint8_t b : bytes) {
    for (int bit = 7; bit >= 0; --bit) {
      const bool carry = (crc & 0x8000) != 0;
      crc = static_cast<std::uint16_t>((crc << 1) | ((b >> bit) & 1));
      if (carry) crc ^= 0x1021;
    }
  }
  return crc;
}

/// Flag, stuffed `message` + FCS (§2.2.1 transmission steps 1–4), flag.
inline std::vector<std::uint8_t> Frame(std::span<const std::uint8_t> message) {
  std::vector<std::uint8_t> clear(message.begin(), message.end());
  const std::uint16_t fcs = Crc(message);
  clear.push_back(static_cast<std::uint8_t>(fcs & 0xFF));
  clear.push_back(static_cast<std::uint8_t>(fcs >> 8));
  std::vector<std::uint8_t> out{kGdl90Flag};
  for (const std::uint8_t b : clear) {
    if (b == kGdl90Flag || b == kGdl90ControlEscape) {
      out.push_back(kGdl90ControlEscape);
      out.push_back(b ^ kGdl90EscapeXor);
    } else {
      out.push_back(b);
    }
  }
  out.push_back(kGdl90Flag);
  return out;
}

/// §3.1 Table 3, 7 bytes, unframed.
inline std::vector<std::uint8_t> HeartbeatMessage(const Gdl90Heartbeat& h) {
  const std::uint32_t t = h.seconds_since_midnight & 0x1FFFF;
  const auto s1 = static_cast<std::uint8_t>(
      (h.gps_position_valid ? 0x80 : 0) | (h.maintenance_required ? 0x40 : 0) |
      (h.ident ? 0x20 : 0) | (h.address_type_talkback ? 0x10 : 0) | (h.gps_battery_low ? 0x08 : 0) |
      (h.ratcs ? 0x04 : 0) | (h.uat_initialized ? 0x01 : 0));
  const auto s2 =
      static_cast<std::uint8_t>(((t >> 16) << 7) | (h.csa_requested ? 0x40 : 0) |
                                (h.csa_not_available ? 0x20 : 0) | (h.utc_ok ? 0x01 : 0));
  const int uplinks = std::clamp(h.uplink_count, 0, 31);
  const int basic_long = std::clamp(h.basic_long_count, 0, 1023);
  return {0x00,
          s1,
          s2,
          static_cast<std::uint8_t>(t & 0xFF),
          static_cast<std::uint8_t>((t >> 8) & 0xFF),
          static_cast<std::uint8_t>((uplinks << 3) | (basic_long >> 8)),
          static_cast<std::uint8_t>(basic_long & 0xFF)};
}

/// §3.5.1.3: degrees to 24-bit semicircles, rounded.
inline std::uint32_t Semicircles(double degrees) {
  const long units = std::lround(degrees * (8388608.0 / 180.0));
  return static_cast<std::uint32_t>(std::clamp(units, -8388608L, 8388608L)) & 0xFFFFFF;
}

/// §3.5.1 Figure 2 with id 20 (traffic) or 10 (ownship), 28 bytes, unframed.
inline std::vector<std::uint8_t> ReportMessage(const Gdl90Traffic& t, std::uint8_t id) {
  std::vector<std::uint8_t> m(28, 0);
  m[0] = id;
  m[1] = static_cast<std::uint8_t>(((t.alert_status & 0x0F) << 4) | (t.address_type & 0x0F));
  m[2] = static_cast<std::uint8_t>(t.address >> 16);
  m[3] = static_cast<std::uint8_t>(t.address >> 8);
  m[4] = static_cast<std::uint8_t>(t.address);
  if (t.latitude_deg && t.longitude_deg) {  // otherwise 0, 0: no position (§3.5.1.3)
    const std::uint32_t lat = Semicircles(*t.latitude_deg), lon = Semicircles(*t.longitude_deg);
    for (int i = 0; i < 3; ++i) {
      m[5 + i] = static_cast<std::uint8_t>(lat >> (16 - 8 * i));
      m[8 + i] = static_cast<std::uint8_t>(lon >> (16 - 8 * i));
    }
  }
  const unsigned altitude =  // §3.5.1.4
      t.pressure_altitude_ft
          ? static_cast<unsigned>(
                std::clamp(std::lround((*t.pressure_altitude_ft + 1000.0) / 25.0), 0L, 0xFFEL))
          : 0xFFFu;
  const unsigned misc = static_cast<unsigned>(t.track_type) | (t.extrapolated ? 0x04u : 0u) |
                        (t.airborne ? 0x08u : 0u);  // §3.5.1.5
  m[11] = static_cast<std::uint8_t>(altitude >> 4);
  m[12] = static_cast<std::uint8_t>(((altitude & 0x0F) << 4) | misc);
  m[13] = static_cast<std::uint8_t>(((t.nic & 0x0F) << 4) | (t.nacp & 0x0F));  // §3.5.1.6
  const unsigned speed =                                                       // §3.5.1.7
      t.horizontal_velocity_kt
          ? static_cast<unsigned>(std::clamp(std::lround(*t.horizontal_velocity_kt), 0L, 0xFFEL))
          : 0xFFFu;
  const unsigned vertical =  // §3.5.1.8: 0x800 none; held at ±510 × 64 fpm
      t.vertical_velocity_fpm ? static_cast<unsigned>(std::clamp(
                                    std::lround(*t.vertical_velocity_fpm / 64.0), -510L, 510L)) &
                                    0xFFFu
                              : 0x800u;
  m[14] = static_cast<std::uint8_t>(speed >> 4);
  m[15] = static_cast<std::uint8_t>(((speed & 0x0F) << 4) | (vertical >> 8));
  m[16] = static_cast<std::uint8_t>(vertical & 0xFF);
  if (t.track_deg) {  // §3.5.1.9
    m[17] = static_cast<std::uint8_t>(std::lround(*t.track_deg * (256.0 / 360.0)) & 0xFF);
  }
  m[18] = static_cast<std::uint8_t>(t.emitter_category);  // §3.5.1.10
  for (std::size_t i = 0; i < 8; ++i) {                   // §3.5.1.11: space padded
    m[19 + i] = static_cast<std::uint8_t>(i < t.callsign.size() ? t.callsign[i] : ' ');
  }
  m[27] = static_cast<std::uint8_t>((t.emergency_code & 0x0F) << 4);  // §3.5.1.12
  return m;
}

/// §3.8 Table 16, 5 bytes, unframed.
inline std::vector<std::uint8_t> GeoAltitudeMessage(const Gdl90GeoAltitude& g) {
  const auto altitude = static_cast<std::uint16_t>(
      static_cast<std::int16_t>(std::clamp(std::lround(g.altitude_ft / 5.0), -32768L, 32767L)));
  const unsigned vfom =
      g.vfom_m ? static_cast<unsigned>(std::clamp(std::lround(*g.vfom_m), 0L, 0x7FFEL)) : 0x7FFFu;
  const unsigned metrics = (g.vertical_warning ? 0x8000u : 0u) | vfom;
  return {0x0B, static_cast<std::uint8_t>(altitude >> 8), static_cast<std::uint8_t>(altitude),
          static_cast<std::uint8_t>(metrics >> 8), static_cast<std::uint8_t>(metrics)};
}

// Framed and stuffed, ready to send (one message per frame).
inline std::vector<std::uint8_t> EncodeHeartbeat(const Gdl90Heartbeat& h) {
  return Frame(HeartbeatMessage(h));
}
inline std::vector<std::uint8_t> EncodeTrafficReport(const Gdl90Traffic& t) {
  return Frame(ReportMessage(t, static_cast<std::uint8_t>(Gdl90Id::kTrafficReport)));
}
inline std::vector<std::uint8_t> EncodeOwnshipReport(const Gdl90Traffic& t) {
  return Frame(ReportMessage(t, static_cast<std::uint8_t>(Gdl90Id::kOwnshipReport)));
}
inline std::vector<std::uint8_t> EncodeGeoAltitude(const Gdl90GeoAltitude& g) {
  return Frame(GeoAltitudeMessage(g));
}

/// Frames one after another in one datagram.
inline std::vector<std::uint8_t> Concat(std::initializer_list<std::vector<std::uint8_t>> frames) {
  std::vector<std::uint8_t> out;
  for (const auto& f : frames) out.insert(out.end(), f.begin(), f.end());
  return out;
}

inline std::string_view AsChars(const std::vector<std::uint8_t>& bytes) {
  return {reinterpret_cast<const char*>(bytes.data()), bytes.size()};
}

}  // namespace wellclear::feeds::gdl90_encoder
