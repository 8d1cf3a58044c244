#pragma once

/// Decoding a serialised sample straight into a domain message: the bytes
/// Cyclone DDS holds for a sample (dds_takecdr) read field by field into the
/// reader's reused message, walking the field lists of fields.hpp. Where
/// dds_take + FromSampleInto convert twice (CDR into the idlc sample,
/// allocating its strings, then the sample into the message), this converts
/// once. Readers use it for the messages whose fields are all of the kinds
/// below (kDecodable<T>) and fall back to Cyclone's deserialiser for any
/// sample it does not take. Cyclone hands every sample over in the host's
/// byte order (it converts a big-endian writer's as it receives it), so on
/// our little-endian hosts that fallback does not happen; a big-endian host
/// would get D_CDR2_BE, which is left to Cyclone.
///
/// The encoding, as Cyclone 0.10 writes our @appendable types (DDS-XTypes
/// 1.3 §7.4.3, "XCDR version 2"): the 4-byte encapsulation header
/// D_CDR2_LE = {0x00, 0x09} and two option bytes (§7.6.3.1.2); a DHEADER, the
/// body's length in bytes (§7.4.3.5.3: appendable structures are
/// delimited); then the members in declaration order, each aligned to
/// min(its size, 4) from the start of the body's stream (§7.4.3.3: XCDR2's
/// maximum alignment is 4). Strings: uint32 length counting the final NUL,
/// the bytes, the NUL (§7.4.3.5.3 "string"). Enums: 4 bytes (bit bound 32,
/// §7.4.3.5.3). Booleans: one byte. Primitive arrays and the @final nested
/// Vec2: their elements, no header (only non-primitive collections and
/// appendable members are delimited). A body shorter than the members is an
/// older writer's: the members it lacks get the value a zeroed sample gives
/// (what Cyclone's deserialiser does); a longer one is a newer writer's: the
/// rest is skipped.

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <span>
#include <string>
#include <type_traits>

#include "wellclear/bus/fields.hpp"
#include "wellclear/bus/samples.hpp"

namespace wellclear::bus::cdr {

/// Bounds-checked little-endian reads from a byte range, aligned from its
/// start. Every read returns false rather than leave the range.
class Input {
 public:
  explicit Input(std::span<const unsigned char> bytes) : bytes_(bytes), end_(bytes.size()) {}

  template <typename V>
  requires std::is_arithmetic_v<V>
  bool Read(V& value) {
    constexpr std::size_t n = sizeof(V);
    if (!Align(n < 4 ? n : 4) || end_ - pos_ < n) return false;
    std::memcpy(&value, bytes_.data() + pos_, n);
    pos_ += n;
    return true;
  }
  bool ReadBool(bool& value) {
    std::uint8_t byte = 0;
    if (!Read(byte)) return false;
    value = byte != 0;
    return true;
  }
  bool ReadString(std::string& value) {
    std::uint32_t n = 0;
    if (!Read(n) || n == 0 || end_ - pos_ < n || bytes_[pos_ + n - 1] != 0) return false;
    value.assign(reinterpret_cast<const char*>(bytes_.data() + pos_), n - 1);
    pos_ += n;
    return true;
  }
  /// Ends the range `length` bytes from here (a DHEADER's body).
  bool Limit(std::uint32_t length) {
    if (end_ - pos_ < length) return false;
    end_ = pos_ + length;
    return true;
  }
  [[nodiscard]] bool at_end() const { return pos_ >= end_; }

 private:
  bool Align(std::size_t a) {
    const std::size_t aligned = (pos_ + a - 1) / a * a;
    if (aligned > end_) return false;
    pos_ = aligned;
    return true;
  }

  std::span<const unsigned char> bytes_;
  std::size_t pos_ = 0;
  std::size_t end_;
};

/// Whether a member of sample type S is one of the kinds decoded here.
template <typename S>
constexpr bool kMemberKind =
    std::is_same_v<S, char*> || std::is_arithmetic_v<S> || std::is_enum_v<S> ||
    std::is_same_v<S, wellclear_Vec2> || std::is_same_v<S, double[2][2]>;

template <typename F>
struct SampleMemberOf;
template <typename D, typename DM, typename S, typename SM>
struct SampleMemberOf<Field<D, DM, S, SM>> {
  using type = SM;
};

/// Whether every field of T is of a kind decoded here.
template <typename T>
constexpr bool kDecodable = [] {
  if constexpr (!HasFields<T>) {
    return false;
  } else {
    return std::apply(
        [](const auto&... f) {
          return (kMemberKind<typename SampleMemberOf<std::decay_t<decltype(f)>>::type> && ...);
        },
        Fields<T>::kAll);
  }
}();

/// One member: its sample type S on the wire, into domain member `value`.
template <typename S, typename D>
bool ReadMember(Input& in, D& value) {
  if constexpr (std::is_same_v<S, char*>) {
    return in.ReadString(value);
  } else if constexpr (std::is_same_v<S, bool>) {
    return in.ReadBool(value);
  } else if constexpr (std::is_arithmetic_v<S>) {
    S v{};
    if (!in.Read(v)) return false;
    detail::Get(v, value);
    return true;
  } else if constexpr (std::is_enum_v<S>) {
    // Straight into the domain enum (int32, as on the wire): a value outside
    // the C enum's range may not be held in S. Validation refuses values
    // that are not enumerators.
    static_assert(std::is_same_v<std::underlying_type_t<D>, std::int32_t>);
    std::int32_t v = 0;
    if (!in.Read(v)) return false;
    value = static_cast<D>(v);
    return true;
  } else if constexpr (std::is_same_v<S, wellclear_Vec2>) {
    wellclear_Vec2 v{};
    if (!in.Read(v.x) || !in.Read(v.y)) return false;
    detail::Get(v, value);
    return true;
  } else {
    static_assert(std::is_same_v<S, double[2][2]>);
    double v[2][2]{};
    for (auto& row : v) {
      for (double& x : row) {
        if (!in.Read(x)) return false;
      }
    }
    detail::Get(v, value);
    return true;
  }
}

/// The serialised sample `bytes` (encapsulation header first) into `value`,
/// every field assigned. False, with `value` partly assigned, when the bytes
/// are not a D_CDR2_LE body of T's fields.
template <typename T>
requires kDecodable<T>
bool FromCdrInto(std::span<const unsigned char> bytes, T& value) {
  if (bytes.size() < 8 || bytes[0] != 0x00 || bytes[1] != 0x09) return false;
  Input in(bytes.subspan(4));
  std::uint32_t length = 0;
  if (!in.Read(length) || !in.Limit(length)) return false;
  bool ok = true;
  ForEachField<T>([&](const auto& field) {
    using S = typename SampleMemberOf<std::decay_t<decltype(field)>>::type;
    if (!ok) return;
    if (in.at_end()) {  // an older writer's body: the member it lacks, as zero
      const S zero{};
      detail::Get(zero, value.*field.domain);
      return;
    }
    ok = ReadMember<S>(in, value.*field.domain);
  });
  return ok;
}

}  // namespace wellclear::bus::cdr
