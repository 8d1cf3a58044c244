#pragma once

// Test helpers over the library encoder (wellclear/feeds/asterix_encode.hpp):
// records as maps FRN → item bytes, so a test can add, drop or corrupt one
// item, and builders for each length class [P1 items] written from the
// layouts of [P1] apart from the library. The FSPEC of Record() has as few
// octets as the highest FRN present needs [P1 record].

#include <cstdint>
#include <initializer_list>
#include <map>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "wellclear/feeds/asterix.hpp"
#include "wellclear/feeds/asterix_encode.hpp"

namespace wellclear::feeds::asterix_encoder {

using Bytes = std::vector<std::uint8_t>;
using Items = std::map<int, Bytes>;  // FRN (1-based) → the item's bytes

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
/// Repetitive FX: the elements, FX (bit 1 of each element's last byte) set
/// on all but the last.
inline Bytes RepetitiveFx(const std::vector<Bytes>& elements) {
  Bytes out;
  for (std::size_t i = 0; i < elements.size(); ++i) {
    Bytes e = elements[i];
    e.back() = static_cast<std::uint8_t>((e.back() & 0xFE) | (i + 1 < elements.size() ? 1 : 0));
    out.insert(out.end(), e.begin(), e.end());
  }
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

/// ICAO Annex 10 Vol IV Table 3-9: 'A'–'Z' → 1–26, space → 32, '0'–'9' →
/// 48–57 (anything else → 0); padded with spaces to 8.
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

/// The library's record for `value`; a refusal is a test failure (thrown).
template <typename T>
Bytes RecordOf(const T& value) {
  auto r = EncodeAsterixRecord(value);
  if (!r) throw std::invalid_argument(r.error().message);
  return r.value();
}
inline Bytes PlotRecord(const AsterixPlot& p) { return RecordOf(p); }
inline Bytes ServiceRecord(const AsterixServiceMessage& m) { return RecordOf(m); }
inline Bytes AdsbRecord(const AsterixAdsbReport& r) { return RecordOf(r); }
inline Bytes TrackRecord(const AsterixSystemTrack& t) { return RecordOf(t); }

/// A record of `category` cut into its items by the FSPEC and the UAP's
/// length classes (the decoder's AsterixItemLength); throws when it cannot be.
inline Items SplitRecord(std::uint8_t category, const Bytes& record) {
  const auto uap = AsterixUap(category);
  std::size_t fspec = 0;
  while (fspec < record.size() && (record[fspec] & 1) != 0) ++fspec;
  ++fspec;
  Items items;
  std::size_t at = fspec;
  for (std::size_t i = 0; i < fspec * 7; ++i) {
    if ((record[i / 7] & (0x80 >> (i % 7))) == 0) continue;
    auto n = AsterixItemLength(uap[i], std::span(record).subspan(at));
    if (auto* e = std::get_if<AsterixError>(&n)) throw std::invalid_argument(e->message);
    const std::size_t length = std::get<std::size_t>(n);
    items[static_cast<int>(i + 1)] =
        Bytes(record.begin() + static_cast<std::ptrdiff_t>(at),
              record.begin() + static_cast<std::ptrdiff_t>(at + length));
    at += length;
  }
  if (at != record.size()) throw std::invalid_argument("record has bytes after its items");
  return items;
}
inline Items PlotItems(const AsterixPlot& p) { return SplitRecord(kAsterixCat048, PlotRecord(p)); }
inline Items ServiceItems(const AsterixServiceMessage& m) {
  return SplitRecord(kAsterixCat034, ServiceRecord(m));
}
inline Items AdsbItems(const AsterixAdsbReport& r) {
  return SplitRecord(kAsterixCat021, AdsbRecord(r));
}
inline Items TrackItems(const AsterixSystemTrack& t) {
  return SplitRecord(kAsterixCat062, TrackRecord(t));
}

}  // namespace wellclear::feeds::asterix_encoder
