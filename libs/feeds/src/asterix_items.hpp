#pragma once

// Private to the ASTERIX decoder (asterix.cpp, asterix_cat021.cpp,
// asterix_cat062.cpp): the item access helpers and each category's UAP and
// record decoding. Sources as cited in wellclear/feeds/asterix.hpp.

#include <array>
#include <cstdint>
#include <initializer_list>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <variant>

#include "wellclear/feeds/asterix.hpp"

namespace wellclear::feeds::asterix_detail {

using Class = AsterixItemClass;
using Bytes = std::span<const std::uint8_t>;

constexpr std::uint8_t kFx = 0x01;  // [P1 record], [P1 items]: bit 1 of an FSPEC or extended octet
constexpr int kBitsPerFspecOctet = 7;
constexpr double kSecondsPerTimeUnit = 1.0 / 128.0;  // every time of day: 24 bits × 1/128 s
constexpr double kSecondsPerDay = 86400.0;           // [048] 140: "< 86400"
constexpr double kDegreesPer16 = 360.0 / 65536.0;    // I048/040, /200, I021/160 angles
constexpr double kSecondsPerHour = 3600.0;

/// The largest UAP: [021] has 49 FRNs (43–47 spare, RE, SP).
constexpr std::size_t kMaxFrn = 49;
using Items = std::array<Bytes, kMaxFrn + 1>;  // by FRN; empty = absent
using Present = std::array<bool, kMaxFrn + 1>;

constexpr AsterixItemSpec Fixed(std::string_view name, std::uint8_t size) {
  return {name, Class::kFixed, size, {}};
}
constexpr AsterixItemSpec Of(std::string_view name, Class item_class, std::uint8_t size = 0) {
  return {name, item_class, size, {}};
}
constexpr AsterixItemSpec Compound(std::string_view name,
                                   std::span<const AsterixItemSpec> subitems) {
  return {name, Class::kCompound, 0, subitems};
}
constexpr AsterixItemSpec kSpare{"spare", Class::kSpare, 0, {}};

inline std::uint32_t Be(Bytes b, std::size_t at, int n) {
  std::uint32_t v = 0;
  for (int i = 0; i < n; ++i) v = (v << 8) | b[at + static_cast<std::size_t>(i)];
  return v;
}

inline std::int32_t SignExtend(std::uint32_t value, int bits) {
  if (bits == 32) return static_cast<std::int32_t>(value);
  const std::uint32_t sign = 1u << (bits - 1);
  return static_cast<std::int32_t>((value ^ sign) - sign);
}

/// "0x1F": `value` in hex with `digits` digits, for messages.
std::string Hex(unsigned value, int digits);

/// Octets up to and including the first with FX clear, or nothing when the
/// bytes end first.
inline std::optional<std::size_t> FxChain(Bytes bytes) {
  for (std::size_t i = 0; i < bytes.size(); ++i) {
    if ((bytes[i] & kFx) == 0) return i + 1;
  }
  return std::nullopt;
}

/// The subitems of the compound item `spec` at the start of `bytes`, by
/// subfield index (0-based, primary-subfield bit order) into `subitems`
/// (empty = absent); indices past `subitems` are walked but not kept. The
/// compound's length, or why it cannot be walked [P1 items].
std::variant<std::size_t, AsterixError> WalkCompound(const AsterixItemSpec& spec, Bytes bytes,
                                                     std::span<Bytes> subitems);

/// [048] 240, [021] 170, [062] 380 ID: eight ICAO Annex 10 Vol IV Table 3-9
/// six-bit characters in 6 bytes; trailing spaces (and NUL codes, as some
/// encoders pad) dropped; nullopt when a character is outside the table.
std::optional<std::string> DecodeCallsign(Bytes six);

/// Time of day, 24 bits × 1/128 s; nullopt from 86400 s on.
std::optional<double> TimeOfDay(Bytes b);
/// kValue for the time of day `b` of `item`.
AsterixError TimeError(std::string_view item, Bytes b);

/// Items of `present` not in `decoded` (a bit mask by FRN).
inline int SkippedItems(const Present& present, std::uint64_t decoded) {
  int n = 0;
  for (std::size_t frn = 1; frn < present.size(); ++frn) {
    if (present[frn] && (decoded & (std::uint64_t{1} << frn)) == 0) ++n;
  }
  return n;
}
constexpr std::uint64_t FrnMask(std::initializer_list<int> frns) {
  std::uint64_t m = 0;
  for (const int f : frns) m |= std::uint64_t{1} << f;
  return m;
}

// Each category's UAP and record decoding (FRN-indexed items already walked).
std::span<const AsterixItemSpec> Uap021();
std::variant<AsterixAdsbReport, AsterixError> Decode021(const Items& item, const Present& present);
std::span<const AsterixItemSpec> Uap062();
std::variant<AsterixSystemTrack, AsterixError> Decode062(const Items& item, const Present& present);

}  // namespace wellclear::feeds::asterix_detail
