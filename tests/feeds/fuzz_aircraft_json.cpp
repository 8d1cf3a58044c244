// libFuzzer target: arbitrary bytes as an aircraft.json document. Built by
// fuzz.sh.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "wellclear/feeds/aircraft_json.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  (void)wellclear::feeds::ParseAircraftJson(
      std::string_view(reinterpret_cast<const char*>(data), size));
  return 0;
}
