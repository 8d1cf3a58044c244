// libFuzzer target: arbitrary bytes as a port-30005 Beast stream (split in
// two chunks, as TCP may deliver them) and as a port-30002 AVR stream, the
// frames through the Mode S decoder. Built by fuzz.sh.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "wellclear/feeds/beast.hpp"
#include "wellclear/feeds/mode_s.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace wellclear::feeds;
  ModeSDecoder decoder({}, nullptr, nullptr);
  wellclear::StampNs t = 0;
  auto decode = [&](const RawFrame& f) { decoder.Decode(f.payload(), t += 1'000'000, f.mlat); };
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  // The refusal callbacks build their messages: fuzzed too.
  std::size_t message_bytes = 0;
  BeastSplitter beast(
      [&](const BeastError& e, std::int64_t) { message_bytes += e.message.size(); });
  AvrSplitter avr([&](const AvrError& e, std::int64_t) { message_bytes += e.message.size(); });
  for (const std::string_view chunk : {bytes.substr(0, size / 2), bytes.substr(size / 2)}) {
    beast.Feed(chunk, decode);
    avr.Feed(chunk, decode);
  }
  return 0;
}
