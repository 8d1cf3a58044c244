#pragma once

// CRC-16/MCRF4XX, the checksum of every MAVLink frame (MAVLink serialization
// guide, https://mavlink.io/en/guide/serialization.html, "Checksum"; the C
// reference is crc_accumulate() of mavlink/c_library_v2 checksum.h): the
// reflected CCITT polynomial 0x1021 (0x8408 reflected), initial value 0xFFFF,
// no final XOR. Also called X.25 in the MAVLink sources, although X.25 proper
// XORs the result with 0xFFFF. Check value: "123456789" -> 0x6F91.

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>

namespace wellclear::mavlink {

inline constexpr std::uint16_t kCrcInit = 0xFFFF;

/// One byte into the running checksum, bit for bit as crc_accumulate().
constexpr std::uint16_t CrcAccumulate(std::uint8_t byte, std::uint16_t crc) {
  auto tmp = static_cast<std::uint8_t>(byte ^ static_cast<std::uint8_t>(crc & 0xFF));
  tmp = static_cast<std::uint8_t>(tmp ^ static_cast<std::uint8_t>(tmp << 4));
  return static_cast<std::uint16_t>((crc >> 8) ^ (tmp << 8) ^ (tmp << 3) ^ (tmp >> 4));
}

namespace detail {
// The same checksum a byte at a time through a 256-entry table (the usual
// reflected-CRC table: entry b is the CRC of byte b from a zero register).
inline constexpr std::array<std::uint16_t, 256> kCrcTable = [] {
  std::array<std::uint16_t, 256> table{};
  for (unsigned b = 0; b < 256; ++b) {
    table[b] = CrcAccumulate(static_cast<std::uint8_t>(b), 0);
  }
  return table;
}();
}  // namespace detail

/// Checksum of `bytes` continued from `crc`.
constexpr std::uint16_t Crc16(std::span<const std::uint8_t> bytes, std::uint16_t crc = kCrcInit) {
  for (const std::uint8_t b : bytes) {
    crc = static_cast<std::uint16_t>((crc >> 8) ^ detail::kCrcTable[(crc ^ b) & 0xFF]);
  }
  return crc;
}

/// Checksum of the characters of `text` continued from `crc` (CRC_EXTRA).
constexpr std::uint16_t Crc16(std::string_view text, std::uint16_t crc = kCrcInit) {
  for (const char c : text) crc = CrcAccumulate(static_cast<std::uint8_t>(c), crc);
  return crc;
}

static_assert(Crc16(std::string_view("123456789")) == 0x6F91, "CRC-16/MCRF4XX check value");
static_assert(Crc16(std::span<const std::uint8_t>(std::array<std::uint8_t, 9>{
                  '1', '2', '3', '4', '5', '6', '7', '8', '9'})) == 0x6F91,
              "the table-driven checksum equals crc_accumulate()");

}  // namespace wellclear::mavlink
