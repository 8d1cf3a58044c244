// libFuzzer target of the MAVLink stream parser (tests/mavlink/fuzz.sh).
// The first byte picks a chunk size, so that frames split between Feed()
// calls at every place; every message decoded must survive a round trip
// through Encode and the parser again (the truncated payload re-encodes to
// the same fields).

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <vector>

#include "wellclear/mavlink/codec.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace wellclear::mavlink;
  if (size == 0) return 0;
  const std::size_t chunk = 1 + data[0] % 64;
  ++data;
  --size;
  Parser parser;
  std::vector<std::uint8_t> reencoded;
  auto check = [&](const Received& received) {
    reencoded.clear();
    Encode(FrameHeader{received.header.sequence, received.header.system_id,
                       received.header.component_id},
           received.message, reencoded);
    Parser again;
    int count = 0;
    again.Parse(reencoded, [&](const Received& r) {
      ++count;
      if (!(r.message == received.message)) {
        // NaN payloads compare unequal to themselves: compare the bytes.
        std::vector<std::uint8_t> twice;
        Encode(FrameHeader{r.header.sequence, r.header.system_id, r.header.component_id}, r.message,
               twice);
        if (twice != reencoded) std::abort();
      }
    });
    if (count != 1 || again.stats().bad_crc != 0) std::abort();
  };
  for (std::size_t at = 0; at < size; at += chunk) {
    const std::size_t n = size - at < chunk ? size - at : chunk;
    parser.Feed(std::span<const std::uint8_t>(data + at, n));
    while (auto received = parser.Next()) check(*received);
  }
  parser.Finish();
  while (auto received = parser.Next()) check(*received);
  const ParserStats& s = parser.stats();
  if (s.mavlink1 > s.messages) std::abort();
  return 0;
}
