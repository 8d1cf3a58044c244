// libFuzzer target: arbitrary bytes as Remote ID (our UDP framing, see
// remote_id.hpp) three ways — as one datagram through the decoder; as one
// 25-byte message, decoded and, when it decodes, encoded and decoded again
// (the fields must come back); and behind a good MAC/RSSI and pack header
// with as many messages as the bytes fill, so the fuzzer reaches the field
// decoding past the framing checks. Built by fuzz.sh.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "wellclear/feeds/remote_id.hpp"

namespace {

using namespace wellclear::feeds;

template <typename T>
void CheckBody(const RemoteIdMessage& m) {
  const auto& body = std::get<T>(m.body);
  const RemoteIdMessageBytes again = EncodeRemoteId(body);  // must not throw
  auto decoded = DecodeRemoteIdMessage(again);
  const auto* m2 = std::get_if<RemoteIdMessage>(&decoded);
  if (m2 == nullptr || !(std::get<T>(m2->body) == body) || !m2->dropped_fields.empty()) {
    __builtin_trap();
  }
}

void CheckRoundTrip(std::span<const std::uint8_t> message) {
  auto decoded = DecodeRemoteIdMessage(message);
  const auto* m = std::get_if<RemoteIdMessage>(&decoded);
  if (m == nullptr) return;
  switch (m->type) {
    case RemoteIdMessageType::kBasicId:
      CheckBody<RemoteIdBasicId>(*m);
      break;
    case RemoteIdMessageType::kLocation:
      CheckBody<RemoteIdLocation>(*m);
      break;
    case RemoteIdMessageType::kSelfId:
      CheckBody<RemoteIdSelfId>(*m);
      break;
    case RemoteIdMessageType::kSystem:
      CheckBody<RemoteIdSystem>(*m);
      break;
    case RemoteIdMessageType::kOperatorId:
      CheckBody<RemoteIdOperatorId>(*m);
      break;
    case RemoteIdMessageType::kAuthentication:
    case RemoteIdMessageType::kMessagePack:
      break;
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::span<const std::uint8_t> bytes(data, size);
  wellclear::StampNs t = 0;
  std::size_t reports = 0;
  RemoteIdDecoder decoder(
      [&](const RemoteIdReport& r) {
        ++reports;
        if (!r.location.latitude_deg || !r.location.longitude_deg) __builtin_trap();
      },
      [](const RemoteIdError&, std::int64_t) {}, 4);
  decoder.Feed(bytes, ++t);

  if (size >= kRemoteIdMessageSize) CheckRoundTrip(bytes.first(kRemoteIdMessageSize));

  // Framed: MAC and RSSI from the first bytes, then a pack of what fits.
  const std::size_t count = std::min(kRemoteIdPackMaxMessages, size / kRemoteIdMessageSize);
  if (count > 0) {
    std::vector<std::uint8_t> datagram(bytes.begin(), bytes.begin() + kRemoteIdDatagramHeaderSize);
    datagram.insert(datagram.end(), {0xF2, static_cast<std::uint8_t>(kRemoteIdMessageSize),
                                     static_cast<std::uint8_t>(count)});
    datagram.insert(datagram.end(), bytes.begin(),
                    bytes.begin() + static_cast<std::ptrdiff_t>(count * kRemoteIdMessageSize));
    decoder.Feed(datagram, ++t);
    for (std::size_t i = 1; i < count; ++i) {
      CheckRoundTrip(bytes.subspan(i * kRemoteIdMessageSize, kRemoteIdMessageSize));
    }
  }
  decoder.Expire(t);
  const auto& c = decoder.counters();
  if (c.reports != static_cast<std::int64_t>(reports) || c.reports > c.locations ||
      decoder.drone_count() > 4) {
    __builtin_trap();
  }
  return 0;
}
