#include <algorithm>
#include <array>
#include <cstring>

#include "wellclear/mavlink/codec.hpp"

namespace wellclear::mavlink {
namespace {

// What the parser needs per known message id.
struct MessageInfo {
  bool known = false;
  std::uint8_t crc_extra = 0;
  std::uint8_t full_length = 0;
  Message (*decode)(const std::uint8_t* payload) = nullptr;
};

template <class Msg>
Message DecodeAs(const std::uint8_t* payload) {
  return ReadPayload<Msg>(payload);
}

// Every id of Message is below 256 (static_assert below), so a flat table.
template <class... Msg>
constexpr std::array<MessageInfo, 256> MakeTable(std::variant<Msg...>*) {
  static_assert(((Msg::kId < 256) && ...));
  std::array<MessageInfo, 256> table{};
  ((table[Msg::kId] = MessageInfo{true, Msg::kCrcExtra, static_cast<std::uint8_t>(kFullLength<Msg>),
                                  &DecodeAs<Msg>}),
   ...);
  return table;
}
constexpr std::array<MessageInfo, 256> kMessages = MakeTable(static_cast<Message*>(nullptr));

constexpr std::size_t kMaxKnownLength = [] {
  std::size_t longest = 0;
  for (const MessageInfo& info : kMessages)
    longest = std::max<std::size_t>(longest, info.full_length);
  return longest;
}();

bool IsStx(std::uint8_t byte) { return byte == kStxV2 || byte == kStxV1; }

// Bytes needed before a candidate's length is known (STX, len, incompat).
constexpr std::size_t kLengthPrefix = 3;

// The whole length of the candidate frame at `frame` (kLengthPrefix bytes
// available): header, payload, checksum and, if flagged, the signature.
std::size_t FrameLength(const std::uint8_t* frame) {
  const std::size_t payload = frame[1];
  if (frame[0] == kStxV1) return kHeaderLengthV1 + payload + kChecksumLength;
  const bool is_signed = (frame[2] & kIncompatFlagSigned) != 0;
  return kHeaderLengthV2 + payload + kChecksumLength + (is_signed ? kSignatureLength : 0);
}

}  // namespace

void Parser::Feed(std::span<const std::uint8_t> chunk) {
  stats_.bytes_discarded += chunk_.size() - position_;
  chunk_ = chunk;
  position_ = 0;
  finished_ = false;
  truncation_counted_ = false;
}

void Parser::Finish() { finished_ = true; }

void Parser::ConsumePending(std::size_t count) {
  std::size_t start = count;
  while (start < pending_length_ && !IsStx(pending_[start])) ++start;
  stats_.bytes_discarded += start - count;
  std::memmove(pending_.data(), pending_.data() + start, pending_length_ - start);
  pending_length_ -= start;
}

Parser::Outcome Parser::Examine(const std::uint8_t* frame, std::optional<Received>& out) {
  const bool v2 = frame[0] == kStxV2;
  const std::size_t header_length = v2 ? kHeaderLengthV2 : kHeaderLengthV1;
  const std::size_t payload_length = frame[1];
  const std::uint32_t message_id =
      v2 ? static_cast<std::uint32_t>(frame[7] | (frame[8] << 8) | (frame[9] << 16)) : frame[5];
  const bool known = message_id < kMessages.size() && kMessages[message_id].known;
  const bool understood_flags = !v2 || (frame[2] & ~kIncompatFlagSigned) == 0;
  if (!known) {
    // An unknown incompat flag may change the framing itself, so the length
    // is not to be trusted: look for the next STX instead.
    if (!understood_flags) {
      ++stats_.incompatible;
      return Outcome::kSkipStx;
    }
    // No CRC_EXTRA for an id we do not know: it cannot be checked, only
    // skipped by its length (as the MAVLink C library and node-mavlink do).
    ++stats_.unknown_id;
    return Outcome::kSkipFrame;
  }
  const MessageInfo& info = kMessages[message_id];
  std::uint16_t crc =
      Crc16(std::span<const std::uint8_t>(frame + 1, header_length - 1 + payload_length));
  crc = CrcAccumulate(info.crc_extra, crc);
  const std::uint8_t* checksum = frame + header_length + payload_length;
  if (crc != static_cast<std::uint16_t>(checksum[0] | (checksum[1] << 8))) {
    ++stats_.bad_crc;
    return Outcome::kSkipStx;
  }
  ReceivedHeader header;
  if (v2) {
    if (!understood_flags) {  // the checksum matched: the length was right
      ++stats_.incompatible;
      return Outcome::kSkipFrame;
    }
    if ((frame[2] & kIncompatFlagSigned) != 0) {
      ++stats_.signed_skipped;
      return Outcome::kSkipFrame;
    }
    header =
        ReceivedHeader{2, frame[1], frame[2], frame[3], frame[4], frame[5], frame[6], message_id};
  } else {
    header = ReceivedHeader{1, frame[1], 0, 0, frame[2], frame[3], frame[4], message_id};
    ++stats_.mavlink1;
  }
  // Zero-extension to the full length; bytes beyond it (a newer dialect's
  // extensions) are ignored.
  std::array<std::uint8_t, kMaxKnownLength> payload;
  const std::size_t copied = std::min<std::size_t>(payload_length, info.full_length);
  std::memcpy(payload.data(), frame + header_length, copied);
  std::memset(payload.data() + copied, 0, info.full_length - copied);
  out.emplace(Received{header, info.decode(payload.data())});
  ++stats_.messages;
  return Outcome::kMessage;
}

std::optional<Received> Parser::Next() {
  std::optional<Received> out;
  for (;;) {
    // A candidate frame begun in an earlier chunk (or left after a resync
    // inside one) comes first.
    while (pending_length_ > 0) {
      const std::size_t need =
          pending_length_ < kLengthPrefix ? kLengthPrefix : FrameLength(pending_.data());
      if (pending_length_ < need) {
        const std::size_t take = std::min(need - pending_length_, chunk_.size() - position_);
        std::memcpy(pending_.data() + pending_length_, chunk_.data() + position_, take);
        position_ += take;
        pending_length_ += take;
        if (pending_length_ < need) {
          if (!finished_) return std::nullopt;
          // Counted once per end of stream; the bytes after this STX may
          // still hold a whole frame, so they are scanned again.
          if (!truncation_counted_) ++stats_.truncated;
          truncation_counted_ = true;
          ConsumePending(1);
        }
        continue;
      }
      const Outcome outcome = Examine(pending_.data(), out);
      ConsumePending(outcome == Outcome::kSkipStx ? 1 : need);
      if (outcome == Outcome::kMessage) return out;
    }
    // The rest straight from the chunk.
    const std::uint8_t* data = chunk_.data();
    const std::size_t size = chunk_.size();
    while (position_ < size) {
      if (!IsStx(data[position_])) {
        std::size_t next = position_ + 1;
        while (next < size && !IsStx(data[next])) ++next;
        stats_.bytes_discarded += next - position_;
        position_ = next;
        continue;
      }
      const std::size_t remaining = size - position_;
      if (remaining < kLengthPrefix || remaining < FrameLength(data + position_)) {
        std::memcpy(pending_.data(), data + position_, remaining);
        pending_length_ = remaining;
        position_ = size;
        break;
      }
      const Outcome outcome = Examine(data + position_, out);
      position_ += outcome == Outcome::kSkipStx ? 1 : FrameLength(data + position_);
      if (outcome == Outcome::kMessage) return out;
    }
    if (pending_length_ == 0) return std::nullopt;
  }
}

}  // namespace wellclear::mavlink
