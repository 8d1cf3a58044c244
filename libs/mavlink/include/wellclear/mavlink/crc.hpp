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
// The same checksum through tables, four bytes a step ("slicing by 4": the
// register is linear in its input, so four bytes are four independent
// lookups). kCrcTables[k][b] is the register after byte b then k zero
// bytes, from a zero register; kCrcTables[0] is the usual byte table.
inline constexpr std::array<std::array<std::uint16_t, 256>, 4> kCrcTables = [] {
  std::array<std::array<std::uint16_t, 256>, 4> tables{};
  for (unsigned b = 0; b < 256; ++b) tables[0][b] = CrcAccumulate(static_cast<std::uint8_t>(b), 0);
  for (std::size_t k = 1; k < 4; ++k) {
    for (unsigned b = 0; b < 256; ++b) {
      const std::uint16_t previous = tables[k - 1][b];
      tables[k][b] = static_cast<std::uint16_t>((previous >> 8) ^ tables[0][previous & 0xFF]);
    }
  }
  return tables;
}();
}  // namespace detail

/// Checksum of `bytes` continued from `crc`.
constexpr std::uint16_t Crc16(std::span<const std::uint8_t> bytes, std::uint16_t crc = kCrcInit) {
  const auto& t = detail::kCrcTables;
  std::size_t i = 0;
  for (; i + 4 <= bytes.size(); i += 4) {
    crc = static_cast<std::uint16_t>(t[3][(bytes[i] ^ crc) & 0xFF] ^
                                     t[2][(bytes[i + 1] ^ (crc >> 8)) & 0xFF] ^ t[1][bytes[i + 2]] ^
                                     t[0][bytes[i + 3]]);
  }
  for (; i < bytes.size(); ++i) {
    crc = static_cast<std::uint16_t>((crc >> 8) ^ t[0][(crc ^ bytes[i]) & 0xFF]);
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
static_assert(Crc16(std::span<const std::uint8_t>(std::array<std::uint8_t, 11>{
                        0xFD, 0x00, 0x12, 0x34, 0x56, 0x78, 0x9A, 0xBC, 0xDE, 0xF0, 0x01}),
                    0x1D0F) ==
                  Crc16(std::string_view("\xFD\x00\x12\x34\x56\x78\x9A\xBC\xDE\xF0\x01", 11),
                        0x1D0F),
              "slicing by 4 equals crc_accumulate() from any register value");

}  // namespace wellclear::mavlink
