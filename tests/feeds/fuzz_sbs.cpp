// libFuzzer target: arbitrary bytes as a port-30003 TCP stream through the
// line splitter, the SBS-1 parser and the aggregator. Built by fuzz.sh.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "wellclear/feeds/sbs.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace wellclear::feeds;
  LineSplitter splitter;
  SbsAggregator aggregator;
  wellclear::StampNs t = 0;
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  // Two chunks, split in the middle, as TCP may deliver them.
  for (const std::string_view chunk : {bytes.substr(0, size / 2), bytes.substr(size / 2)}) {
    splitter.Feed(chunk, [&](std::string_view line) {
      auto parsed = ParseSbsLine(line);
      if (auto* m = std::get_if<SbsMessage>(&parsed)) (void)aggregator.Add(*m, ++t);
    });
  }
  aggregator.Expire(t / 2);
  return 0;
}
