#pragma once

// A test-only Mode S / ADS-B ENCODER, written from the specification
// independently of libs/feeds/src/mode_s.cpp (bitwise CRC instead of the
// table, NL from the closed formula instead of the transition table), so a
// round trip through it checks the decoder rather than repeating it.
//
//   RTCA DO-260B §2.2.3.2.3 airborne position, §2.2.3.2.4 surface position,
//   §2.2.3.2.5 identification, §2.2.3.2.6 airborne velocity, §2.2.3.2.7.2
//   operational status, Appendix A.1.7 CPR encoding; ICAO Annex 10 Vol IV
//   §3.1.2.3.3 parity, §3.1.2.6.5.4 altitude code, §3.1.2.6.7.1 identity code;
//   J. Sun, "The 1090 MHz Riddle" (mode-s.org/decode).
//
// Everything returns whole frames with a correct parity field: 14 bytes for
// DF17/18/20/21, 7 bytes for DF4/5. Header-only so the end-to-end test that
// feeds dump1090 can include it too.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace wellclear::feeds::encoder {

using LongFrame = std::array<std::uint8_t, 14>;
using ShortFrame = std::array<std::uint8_t, 7>;

/// CRC-24 remainder of data·x^24 mod G, G = x^24 + 0xFFF409, by bitwise
/// long division (Annex 10 Vol IV §3.1.2.3.3.1).
inline std::uint32_t Crc24(std::span<const std::uint8_t> data) {
  std::uint32_t crc = 0;
  for (const std::uint8_t byte : data) {
    for (int bit = 7; bit >= 0; --bit) {
      const std::uint32_t in = (byte >> bit) & 1U;
      const std::uint32_t top = ((crc >> 23) & 1U) ^ in;
      crc = (crc << 1) & 0xFFFFFF;
      if (top != 0) crc ^= 0xFFF409;
    }
  }
  return crc;
}

/// Writes the parity field: CRC of everything before it, XOR `overlay` (the
/// address for DF4/5/20/21 "address/parity", 0 for DF17/18).
template <std::size_t N>
void SetParity(std::array<std::uint8_t, N>& frame, std::uint32_t overlay = 0) {
  const std::uint32_t p = Crc24(std::span<const std::uint8_t>(frame.data(), N - 3)) ^ overlay;
  frame[N - 3] = static_cast<std::uint8_t>(p >> 16);
  frame[N - 2] = static_cast<std::uint8_t>(p >> 8);
  frame[N - 1] = static_cast<std::uint8_t>(p);
}

/// DF17 (or DF18 with `df` = 18, `ca_or_cf` its CF) around a 56-bit ME.
inline LongFrame EncodeExtendedSquitter(std::uint32_t icao, std::uint64_t me, int df = 17,
                                        int ca_or_cf = 5) {
  LongFrame f{};
  f[0] = static_cast<std::uint8_t>((df << 3) | (ca_or_cf & 7));
  f[1] = static_cast<std::uint8_t>(icao >> 16);
  f[2] = static_cast<std::uint8_t>(icao >> 8);
  f[3] = static_cast<std::uint8_t>(icao);
  for (int i = 0; i < 7; ++i) f[4 + i] = static_cast<std::uint8_t>(me >> (48 - 8 * i));
  SetParity(f);
  return f;
}

/// Puts `value` into ME bits first…last (numbered 1–56 as in DO-260B).
inline void PutBits(std::uint64_t& me, int first, int last, std::uint64_t value) {
  const int width = last - first + 1;
  const std::uint64_t mask = ((std::uint64_t{1} << width) - 1) << (56 - last);
  me = (me & ~mask) | ((value << (56 - last)) & mask);
}

/// Identification (TC 1–4): callsign of up to 8 characters A–Z, 0–9, space
/// (padded with spaces), 6-bit characters per DO-260B table 2-67.
inline LongFrame EncodeIdentification(std::uint32_t icao, std::string_view callsign, int tc = 4,
                                      int category = 0) {
  std::uint64_t me = 0;
  PutBits(me, 1, 5, static_cast<std::uint64_t>(tc));
  PutBits(me, 6, 8, static_cast<std::uint64_t>(category));
  for (int k = 0; k < 8; ++k) {
    const char c =
        k < static_cast<int>(callsign.size()) ? callsign[static_cast<std::size_t>(k)] : ' ';
    std::uint64_t code = 32;  // space
    if (c >= 'A' && c <= 'Z') code = static_cast<std::uint64_t>(c - 'A' + 1);
    if (c >= '0' && c <= '9') code = static_cast<std::uint64_t>(c - '0' + 48);
    PutBits(me, 9 + 6 * k, 14 + 6 * k, code);
  }
  return EncodeExtendedSquitter(icao, me);
}

/// NL by the closed formula of DO-260B A.1.7.2 d, NZ = 15.
inline int Nl(double lat_deg) {
  const double lat = std::fabs(lat_deg);
  if (lat == 0.0) return 59;
  if (lat == 87.0) return 2;
  if (lat > 87.0) return 1;
  const double pi = std::numbers::pi;
  const double c = std::cos(pi * lat / 180.0);
  const double a = 1.0 - (1.0 - std::cos(pi / 30.0)) / (c * c);
  return static_cast<int>(std::floor(2.0 * pi / std::acos(a)));
}

struct Cpr {
  std::uint32_t lat = 0, lon = 0;  ///< 17-bit YZ, XZ
};

/// CPR encoding (DO-260B A.1.7.3, Nb = 17): airborne 360° zones; surface
/// 90° zones (equivalent to Nb = 19 keeping the low 17 bits).
inline Cpr CprEncode(double lat, double lon, bool odd, bool surface = false) {
  auto mod = [](double x, double y) { return x - y * std::floor(x / y); };
  const double span = surface ? 90.0 : 360.0;
  const double scale = 131072.0;
  const int i = odd ? 1 : 0;
  const double dlat = span / (60 - i);
  const double yz = std::floor(scale * mod(lat, dlat) / dlat + 0.5);
  const double rlat = dlat * (yz / scale + std::floor(lat / dlat));
  const int nl = Nl(rlat) - i;
  const double dlon = span / (nl > 0 ? nl : 1);
  const double xz = std::floor(scale * mod(lon, dlon) / dlon + 0.5);
  return {static_cast<std::uint32_t>(static_cast<std::int64_t>(yz) & 0x1FFFF),
          static_cast<std::uint32_t>(static_cast<std::int64_t>(xz) & 0x1FFFF)};
}

/// 12-bit ES altitude, Q = 1: N = (alt + 1000)/25 rounded, Q inserted at bit 4.
inline std::uint32_t EncodeAltitude12(double alt_ft) {
  const auto n = static_cast<std::uint32_t>(std::lround((alt_ft + 1000.0) / 25.0)) & 0x7FF;
  return ((n >> 4) << 5) | 0x10 | (n & 0xF);
}

/// 13-bit AC, Q = 1 (M = 0 at bit 6).
inline std::uint32_t EncodeAltitude13(double alt_ft) {
  const std::uint32_t a12 = EncodeAltitude12(alt_ft);
  return ((a12 & 0xFC0) << 1) | (a12 & 0x3F);
}

/// 13-bit AC in Gillham (Mode C) code, Q = 0, M = 0: `alt_ft` a multiple of
/// 100 from −1200 ft (Annex 10 Vol IV §3.1.1.7.12.2.3).
inline std::uint32_t EncodeGillham13(int alt_ft) {
  const int v = (alt_ft + 1300) / 100;  // = 5·n500 + n100, n100 ∈ 1…5
  const int n500 = (v - 1) / 5;
  int n100 = v - 5 * n500;
  if (n500 % 2 != 0) n100 = 6 - n100;
  if (n100 == 5) n100 = 7;
  const auto g500 = static_cast<std::uint32_t>(n500 ^ (n500 >> 1));
  const auto g100 = static_cast<std::uint32_t>(n100 ^ (n100 >> 1));
  const std::uint32_t d2 = (g500 >> 7) & 1, d4 = (g500 >> 6) & 1, a1 = (g500 >> 5) & 1,
                      a2 = (g500 >> 4) & 1, a4 = (g500 >> 3) & 1, b1 = (g500 >> 2) & 1,
                      b2 = (g500 >> 1) & 1, b4 = g500 & 1;
  const std::uint32_t c1 = (g100 >> 2) & 1, c2 = (g100 >> 1) & 1, c4 = g100 & 1;
  // C1 A1 C2 A2 C4 A4 M B1 Q B2 D2 B4 D4
  return (c1 << 12) | (a1 << 11) | (c2 << 10) | (a2 << 9) | (c4 << 8) | (a4 << 7) | (b1 << 5) |
         (b2 << 3) | (d2 << 2) | (b4 << 1) | d4;
}

/// 13-bit identity code from a squawk written as four octal digits (7700).
inline std::uint32_t EncodeIdentity13(int squawk) {
  const std::uint32_t a = static_cast<std::uint32_t>(squawk / 1000 % 10),
                      b = static_cast<std::uint32_t>(squawk / 100 % 10),
                      c = static_cast<std::uint32_t>(squawk / 10 % 10),
                      d = static_cast<std::uint32_t>(squawk % 10);
  auto bit = [](std::uint32_t digit, int k) { return (digit >> k) & 1U; };
  // C1 A1 C2 A2 C4 A4 X B1 D1 B2 D2 B4 D4
  return (bit(c, 0) << 12) | (bit(a, 0) << 11) | (bit(c, 1) << 10) | (bit(a, 1) << 9) |
         (bit(c, 2) << 8) | (bit(a, 2) << 7) | (bit(b, 0) << 5) | (bit(d, 0) << 4) |
         (bit(b, 1) << 3) | (bit(d, 1) << 2) | (bit(b, 2) << 1) | bit(d, 2);
}

enum class AltitudeSource { kBaro, kGnss };

/// Airborne position: TC 11 (baro) or 20 (GNSS height, coded like baro:
/// 25 ft, Q = 1, as DO-260B, dump1090 and readsb have it) unless `tc` given.
inline LongFrame EncodeAirbornePosition(std::uint32_t icao, double lat, double lon, double alt_ft,
                                        bool odd, AltitudeSource source = AltitudeSource::kBaro,
                                        int tc = 0) {
  if (tc == 0) tc = source == AltitudeSource::kBaro ? 11 : 20;
  const Cpr c = CprEncode(lat, lon, odd);
  std::uint64_t me = 0;
  PutBits(me, 1, 5, static_cast<std::uint64_t>(tc));
  PutBits(me, 9, 20, EncodeAltitude12(alt_ft));
  PutBits(me, 22, 22, odd ? 1 : 0);
  PutBits(me, 23, 39, c.lat);
  PutBits(me, 40, 56, c.lon);
  return EncodeExtendedSquitter(icao, me);
}

/// Surface position (TC 7): movement code for `speed_kt` (DO-260B table
/// 2-15), track in 360/128° steps.
inline LongFrame EncodeSurfacePosition(std::uint32_t icao, double lat, double lon, double speed_kt,
                                       double track_deg, bool odd, int tc = 7) {
  std::uint32_t mov = 1;
  if (speed_kt >= 175)
    mov = 124;
  else if (speed_kt >= 100)
    mov = 109 + static_cast<std::uint32_t>((speed_kt - 100) / 5);
  else if (speed_kt >= 70)
    mov = 94 + static_cast<std::uint32_t>((speed_kt - 70) / 2);
  else if (speed_kt >= 15)
    mov = 39 + static_cast<std::uint32_t>(speed_kt - 15);
  else if (speed_kt >= 2)
    mov = 13 + static_cast<std::uint32_t>((speed_kt - 2) / 0.5);
  else if (speed_kt >= 1)
    mov = 9 + static_cast<std::uint32_t>((speed_kt - 1) / 0.25);
  else if (speed_kt >= 0.125)
    mov = 1 + static_cast<std::uint32_t>(speed_kt / 0.125);
  const Cpr c = CprEncode(lat, lon, odd, true);
  std::uint64_t me = 0;
  PutBits(me, 1, 5, static_cast<std::uint64_t>(tc));
  PutBits(me, 6, 12, mov);
  PutBits(me, 13, 13, 1);
  PutBits(me, 14, 20, static_cast<std::uint64_t>(std::lround(track_deg * 128.0 / 360.0)) & 0x7F);
  PutBits(me, 22, 22, odd ? 1 : 0);
  PutBits(me, 23, 39, c.lat);
  PutBits(me, 40, 56, c.lon);
  return EncodeExtendedSquitter(icao, me);
}

/// Airborne velocity, ground speed subtype 1 (subtype 2, ×4 kt, when a
/// component exceeds 1022 kt). Vertical rate in 64 ft/min (source bit:
/// `vr_baro`), GNSS − baro difference in 25 ft (nullopt: not available).
inline LongFrame EncodeAirborneVelocity(std::uint32_t icao, int east_kt, int north_kt,
                                        int vrate_fpm, bool vr_baro = false,
                                        std::optional<int> gnss_minus_baro_ft = std::nullopt) {
  const bool supersonic = std::abs(east_kt) > 1022 || std::abs(north_kt) > 1022;
  const int unit = supersonic ? 4 : 1;
  auto speed = [&](int v) {
    return static_cast<std::uint64_t>(std::min(std::abs(v) / unit + 1, 1023));
  };
  std::uint64_t me = 0;
  PutBits(me, 1, 5, 19);
  PutBits(me, 6, 8, supersonic ? 2 : 1);
  PutBits(me, 14, 14, east_kt < 0 ? 1 : 0);
  PutBits(me, 15, 24, speed(east_kt));
  PutBits(me, 25, 25, north_kt < 0 ? 1 : 0);
  PutBits(me, 26, 35, speed(north_kt));
  PutBits(me, 36, 36, vr_baro ? 1 : 0);
  PutBits(me, 37, 37, vrate_fpm < 0 ? 1 : 0);
  PutBits(me, 38, 46, static_cast<std::uint64_t>(std::min(std::abs(vrate_fpm) / 64 + 1, 511)));
  if (gnss_minus_baro_ft) {
    PutBits(me, 49, 49, *gnss_minus_baro_ft < 0 ? 1 : 0);
    PutBits(me, 50, 56,
            static_cast<std::uint64_t>(std::min(std::abs(*gnss_minus_baro_ft) / 25 + 1, 127)));
  }
  return EncodeExtendedSquitter(icao, me);
}

/// Aircraft operational status (TC 31), airborne (subtype 0) or surface (1).
inline LongFrame EncodeOperationalStatus(std::uint32_t icao, int version, int nic_a, int nac_p,
                                         int sil, int nic_baro, int subtype = 0) {
  std::uint64_t me = 0;
  PutBits(me, 1, 5, 31);
  PutBits(me, 6, 8, static_cast<std::uint64_t>(subtype));
  PutBits(me, 41, 43, static_cast<std::uint64_t>(version));
  PutBits(me, 44, 44, static_cast<std::uint64_t>(nic_a));
  PutBits(me, 45, 48, static_cast<std::uint64_t>(nac_p));
  PutBits(me, 51, 52, static_cast<std::uint64_t>(sil));
  PutBits(me, 53, 53, static_cast<std::uint64_t>(nic_baro));
  return EncodeExtendedSquitter(icao, me);
}

/// DF4/DF5 (7 bytes) or DF20/DF21 (14 bytes, MB all zero) with the 13-bit
/// AC/ID `code` and the address overlaid on the parity.
inline std::vector<std::uint8_t> EncodeSurveillanceReply(int df, std::uint32_t icao,
                                                         std::uint32_t code13, int fs = 0) {
  auto fill = [&](auto& f) {
    f[0] = static_cast<std::uint8_t>((df << 3) | (fs & 7));
    f[1] = 0;  // DR, UM
    f[2] = static_cast<std::uint8_t>((code13 >> 8) & 0x1F);
    f[3] = static_cast<std::uint8_t>(code13);
    SetParity(f, icao);
    return std::vector<std::uint8_t>(f.begin(), f.end());
  };
  if (df >= 16) {
    LongFrame f{};
    return fill(f);
  }
  ShortFrame f{};
  return fill(f);
}

inline std::string Hex(std::span<const std::uint8_t> bytes) {
  static constexpr char kDigits[] = "0123456789ABCDEF";
  std::string s;
  for (const std::uint8_t b : bytes) {
    s += kDigits[b >> 4];
    s += kDigits[b & 15];
  }
  return s;
}

/// AVR raw text: "*HEX;".
inline std::string ToAvr(std::span<const std::uint8_t> frame) { return "*" + Hex(frame) + ";"; }

/// AVR with a 12 MHz timestamp: "@TTTTTTTTTTTTHEX;".
inline std::string ToAvrTimestamped(std::span<const std::uint8_t> frame, std::uint64_t ts) {
  std::array<std::uint8_t, 6> t{};
  for (int i = 0; i < 6; ++i)
    t[static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(ts >> (40 - 8 * i));
  return "@" + Hex(t) + Hex(frame) + ";";
}

/// One Beast binary frame: 0x1A, type ('1' 2 bytes, '2' 7, '3' 14), 6-byte
/// big-endian 12 MHz timestamp, signal byte, payload; every 0x1A after the
/// leading one doubled.
inline std::string ToBeast(std::span<const std::uint8_t> frame, std::uint64_t ts,
                           std::uint8_t signal = 0x80) {
  std::string s = "\x1a";
  s += frame.size() == 2 ? '1' : frame.size() == 7 ? '2' : '3';
  auto put = [&](std::uint8_t b) {
    s += static_cast<char>(b);
    if (b == 0x1A) s += static_cast<char>(b);
  };
  for (int i = 0; i < 6; ++i) put(static_cast<std::uint8_t>(ts >> (40 - 8 * i)));
  put(signal);
  for (const std::uint8_t b : frame) put(b);
  return s;
}

}  // namespace wellclear::feeds::encoder
