#pragma once

// MAVLink 2 framing (https://mavlink.io/en/guide/serialization.html,
// "Packet Format"), with MAVLink 1 frames read too:
//
//   v2: STX 0xFD | len | incompat_flags | compat_flags | seq | sysid | compid |
//       msgid (3 bytes, little-endian) | payload (len) | checksum (2, LE) |
//       signature (13, when incompat_flags & 0x01)
//   v1: STX 0xFE | len | seq | sysid | compid | msgid (1) | payload | checksum
//
// The checksum (crc.hpp) covers every byte after STX up to the end of the
// payload, then the message's CRC_EXTRA. MAVLink 2 senders drop the
// payload's trailing zero bytes, keeping at least one ("Payload
// Truncation"); readers zero-extend the payload to the message's length
// (extension fields a MAVLink 1 frame never carries read as zero).
//
// NOT SUPPORTED YET: message signing (https://mavlink.io/en/guide/message_signing.html).
// Signed frames are recognised, their checksum is checked, and they are
// skipped and counted (ParserStats::signed_skipped); Encode never signs.
// Frames with incompatibility flags other than 0x01 are skipped and counted
// as the spec requires ("must discard a packet if it does not understand any
// flag in incompat_flags").

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <stdexcept>
#include <variant>
#include <vector>

#include "wellclear/mavlink/messages.hpp"
#include "wellclear/mavlink/wire.hpp"

namespace wellclear::mavlink {

inline constexpr std::uint8_t kStxV2 = 0xFD;
inline constexpr std::uint8_t kStxV1 = 0xFE;
inline constexpr std::uint8_t kIncompatFlagSigned = 0x01;  ///< MAVLINK_IFLAG_SIGNED
inline constexpr std::size_t kHeaderLengthV2 = 10;         ///< STX to msgid
inline constexpr std::size_t kHeaderLengthV1 = 6;
inline constexpr std::size_t kChecksumLength = 2;
inline constexpr std::size_t kSignatureLength =
    13;  ///< link id, 6-byte timestamp, 6-byte signature
inline constexpr std::size_t kMaxPayloadLength = 255;
inline constexpr std::size_t kMaxFrameLength =
    kHeaderLengthV2 + kMaxPayloadLength + kChecksumLength + kSignatureLength;  // 280

/// Every message this codec knows.
using Message = std::variant<Heartbeat, SysStatus, LocalPositionNed, GlobalPositionInt,
                             GpsGlobalOrigin, CommandLong, CommandAck, SetPositionTargetLocalNed,
                             PositionTargetLocalNed, HomePosition, ExtendedSysState, AdsbVehicle>;

namespace detail {
template <class Msg>
constexpr bool CheckWire() {
  static_assert(kComputedCrcExtra<Msg> == Msg::kCrcExtra,
                "CRC_EXTRA of the field list differs from the definition's");
  static_assert(SortedBySize<Msg>(std::make_index_sequence<Wire<Msg>::base_field_count>{}),
                "non-extension fields must be in wire order (largest type first)");
  static_assert(kFullLength<Msg> <= kMaxPayloadLength);
  return true;
}
template <class... Msg>
constexpr bool CheckAll(std::variant<Msg...>*) {
  return (CheckWire<Msg>() && ...);
}
static_assert(CheckAll(static_cast<Message*>(nullptr)));
}  // namespace detail

/// What a sender puts in a frame's header besides the message.
struct FrameHeader {
  std::uint8_t sequence = 0;      ///< per-link counter, wraps at 256
  std::uint8_t system_id = 0;     ///< sender's system (1–255; 0 is broadcast)
  std::uint8_t component_id = 0;  ///< sender's component (MAV_COMPONENT)
};

/// The largest frame Encode writes for Msg (untruncated, unsigned).
template <class Msg>
inline constexpr std::size_t kMaxEncodedLength =
    kHeaderLengthV2 + kFullLength<Msg> + kChecksumLength;

/// Writes one unsigned MAVLink 2 frame of `msg` at the start of `out` and
/// returns its length. Throws std::length_error when `out` is shorter than
/// kMaxEncodedLength<Msg> (a broken precondition, not bad input).
template <class Msg>
std::size_t Encode(const FrameHeader& header, const Msg& msg, std::span<std::uint8_t> out) {
  if (out.size() < kMaxEncodedLength<Msg>) {
    throw std::length_error("mavlink::Encode: output span shorter than the largest frame");
  }
  std::uint8_t* frame = out.data();
  WritePayload(msg, frame + kHeaderLengthV2);
  // Payload truncation: trailing zeros dropped, the first byte always kept.
  std::size_t length = kFullLength<Msg>;
  while (length > 1 && frame[kHeaderLengthV2 + length - 1] == 0) --length;
  frame[0] = kStxV2;
  frame[1] = static_cast<std::uint8_t>(length);
  frame[2] = 0;  // incompat_flags: unsigned
  frame[3] = 0;  // compat_flags
  frame[4] = header.sequence;
  frame[5] = header.system_id;
  frame[6] = header.component_id;
  frame[7] = static_cast<std::uint8_t>(Msg::kId & 0xFF);
  frame[8] = static_cast<std::uint8_t>((Msg::kId >> 8) & 0xFF);
  frame[9] = static_cast<std::uint8_t>((Msg::kId >> 16) & 0xFF);
  std::uint16_t crc = Crc16(std::span<const std::uint8_t>(frame + 1, kHeaderLengthV2 - 1 + length));
  crc = CrcAccumulate(Msg::kCrcExtra, crc);
  frame[kHeaderLengthV2 + length] = static_cast<std::uint8_t>(crc & 0xFF);
  frame[kHeaderLengthV2 + length + 1] = static_cast<std::uint8_t>(crc >> 8);
  return kHeaderLengthV2 + length + kChecksumLength;
}

/// Appends one unsigned MAVLink 2 frame of `msg` to `out`.
template <class Msg>
void Encode(const FrameHeader& header, const Msg& msg, std::vector<std::uint8_t>& out) {
  const std::size_t start = out.size();
  out.resize(start + kMaxEncodedLength<Msg>);
  out.resize(start + Encode(header, msg, std::span<std::uint8_t>(out).subspan(start)));
}

/// The same for a message held in the variant.
inline void Encode(const FrameHeader& header, const Message& msg, std::vector<std::uint8_t>& out) {
  std::visit([&](const auto& m) { Encode(header, m, out); }, msg);
}

/// Appends one MAVLink 1 frame of `msg` (no extension fields, no truncation:
/// MAVLink 1 has neither). For tests and for talking to MAVLink 1-only peers.
template <class Msg>
void EncodeV1(const FrameHeader& header, const Msg& msg, std::vector<std::uint8_t>& out) {
  static_assert(Msg::kId <= 0xFF, "MAVLink 1 carries 8-bit message ids only");
  std::array<std::uint8_t, kFullLength<Msg>> payload{};
  WritePayload(msg, payload.data());
  const std::size_t start = out.size();
  out.insert(out.end(),
             {kStxV1, static_cast<std::uint8_t>(kBaseLength<Msg>), header.sequence,
              header.system_id, header.component_id, static_cast<std::uint8_t>(Msg::kId)});
  out.insert(out.end(), payload.begin(), payload.begin() + kBaseLength<Msg>);
  std::uint16_t crc =
      Crc16(std::span<const std::uint8_t>(out).subspan(start + 1, out.size() - start - 1));
  crc = CrcAccumulate(Msg::kCrcExtra, crc);
  out.push_back(static_cast<std::uint8_t>(crc & 0xFF));
  out.push_back(static_cast<std::uint8_t>(crc >> 8));
}

/// The header of a frame the parser accepted.
struct ReceivedHeader {
  std::uint8_t version = 2;         ///< 1 (STX 0xFE) or 2 (STX 0xFD)
  std::uint8_t payload_length = 0;  ///< on the wire, before zero-extension
  std::uint8_t incompat_flags = 0;  ///< 0 for v1
  std::uint8_t compat_flags = 0;    ///< 0 for v1
  std::uint8_t sequence = 0;
  std::uint8_t system_id = 0;
  std::uint8_t component_id = 0;
  std::uint32_t message_id = 0;
};

struct Received {
  ReceivedHeader header;
  Message message;
};

/// What the parser saw besides the messages it returned. Every counter only
/// grows; the parser never throws on input.
struct ParserStats {
  std::uint64_t messages = 0;    ///< frames decoded and returned (v1 and v2)
  std::uint64_t mavlink1 = 0;    ///< of which MAVLink 1 frames
  std::uint64_t bad_crc = 0;     ///< checksum mismatch: resynchronised at the next STX after
  std::uint64_t unknown_id = 0;  ///< message id not in Message: skipped by its length, unchecked
  std::uint64_t signed_skipped =
      0;                           ///< signed v2 frames with a good checksum (signing unsupported)
  std::uint64_t incompatible = 0;  ///< v2 frames with an incompat flag other than signing
  std::uint64_t truncated = 0;     ///< streams that ended inside a frame (Finish)
  std::uint64_t bytes_discarded = 0;  ///< bytes skipped looking for a frame start

  /// Adds another parser's counts (a link that had several streams).
  ParserStats& operator+=(const ParserStats& other) {
    messages += other.messages;
    mavlink1 += other.mavlink1;
    bad_crc += other.bad_crc;
    unknown_id += other.unknown_id;
    signed_skipped += other.signed_skipped;
    incompatible += other.incompatible;
    truncated += other.truncated;
    bytes_discarded += other.bytes_discarded;
    return *this;
  }
};

/// A stream parser: feed it byte chunks of any size and take the messages
/// out. Constant memory (one frame's worth of bytes for a frame split
/// between chunks); it reads only inside the chunk it was given.
///
///   parser.Feed(chunk);
///   while (auto received = parser.Next()) Handle(*received);
///
/// A chunk must stay valid until Next() returns std::nullopt. A frame whose
/// payload is longer than the message this codec knows (a newer dialect's
/// extension fields) decodes to the fields known here.
class Parser {
 public:
  /// Hands the parser the next bytes of the stream. Bytes of a previous chunk
  /// that Next() has not consumed yet are dropped (call Next() to exhaustion).
  void Feed(std::span<const std::uint8_t> chunk);

  /// The next message, or nullopt when the bytes fed so far hold no more.
  std::optional<Received> Next();

  /// The end of the stream: a frame still incomplete is counted as truncated
  /// and the bytes after its STX are scanned again (call Next() afterwards).
  void Finish();

  /// Convenience: Feed, then `on_message(const Received&)` for each message.
  template <class OnMessage>
  void Parse(std::span<const std::uint8_t> chunk, OnMessage&& on_message) {
    Feed(chunk);
    while (auto received = Next()) on_message(*received);
  }

  const ParserStats& stats() const { return stats_; }

 private:
  enum class Outcome { kMessage, kSkipFrame, kSkipStx };
  // Decides what the complete candidate frame at `frame` is (FrameLength bytes).
  Outcome Examine(const std::uint8_t* frame, std::optional<Received>& out);
  // Drops the first `count` pending bytes and any non-STX bytes after them.
  void ConsumePending(std::size_t count);

  std::span<const std::uint8_t> chunk_;
  std::size_t position_ = 0;
  std::array<std::uint8_t, kMaxFrameLength> pending_{};  // a frame split between chunks
  std::size_t pending_length_ = 0;
  bool finished_ = false;
  bool truncation_counted_ = false;
  ParserStats stats_;
};

}  // namespace wellclear::mavlink
