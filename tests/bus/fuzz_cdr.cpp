// libFuzzer target: arbitrary bytes as a serialised sample of each type the
// readers decode themselves (bus/cdr.hpp), into a reused message as a reader
// does. Built by tests/bus/fuzz.sh.
#include <cstddef>
#include <cstdint>
#include <span>

#include "wellclear/bus/cdr.hpp"

namespace {

template <typename T>
void Decode(std::span<const unsigned char> bytes) {
  static T message;  // reused across inputs, as a reader's buffer is
  (void)wellclear::bus::cdr::FromCdrInto(bytes, message);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::span<const unsigned char> bytes(data, size);
  Decode<wellclear::Track>(bytes);
  Decode<wellclear::VehicleState>(bytes);
  Decode<wellclear::Plot>(bytes);
  Decode<wellclear::ConflictAlert>(bytes);
  Decode<wellclear::TruthState>(bytes);
  return 0;
}
