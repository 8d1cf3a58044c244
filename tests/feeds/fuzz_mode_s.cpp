// libFuzzer target: arbitrary bytes cut into 7- and 14-byte Mode S frames
// (the first byte of each chunk picks the length and the flags) through
// the decoder, with a reference so local CPR decoding runs too. Built by fuzz.sh.
#include <cstddef>
#include <cstdint>
#include <span>

#include "wellclear/feeds/mode_s.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace wellclear::feeds;
  ModeSConfig config;
  config.reference = LatLon{52.0, 4.0};
  config.allow_surface = size % 2 == 0;
  ModeSDecoder decoder(
      config, [](const AircraftReport&) {}, [](const ModeSError&, std::int64_t) {});
  wellclear::StampNs t = 0;
  std::span<const std::uint8_t> bytes(data, size);
  while (!bytes.empty()) {
    const std::uint8_t control = bytes[0];
    bytes = bytes.subspan(1);
    const std::size_t n = std::min<std::size_t>((control & 1) != 0 ? 14 : 7, bytes.size());
    t += (control >> 1) * 50'000'000LL;  // 0–6.35 s apart
    decoder.Decode(bytes.first(n), t, (control & 0x80) != 0);
    bytes = bytes.subspan(n);
  }
  decoder.Expire(t / 2);
  return 0;
}
