// Writes the seed corpus of fuzz_mavlink (tests/mavlink/fuzz.sh): one file
// per sample message (MAVLink 2 full and truncated, MAVLink 1), a stream of
// all of them, and one with a signed frame. Each file starts with the
// chunk-size byte fuzz_mavlink reads first.
//   make_seeds OUT_DIR

#include <fstream>
#include <string>
#include <vector>

#include "sample_messages.hpp"

#include "wellclear/mavlink/codec.hpp"

namespace {

using wellclear::mavlink::FrameHeader;

void Write(const std::string& path, const std::vector<std::uint8_t>& frame) {
  std::ofstream out(path, std::ios::binary);
  const char chunk = 7;
  out.write(&chunk, 1);
  out.write(reinterpret_cast<const char*>(frame.data()),
            static_cast<std::streamsize>(frame.size()));
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) return 2;
  const std::string dir = argv[1];
  std::vector<std::uint8_t> all;
  int index = 0;
  auto add = [&](const auto& msg, const char* kind) {
    std::vector<std::uint8_t> v2;
    wellclear::mavlink::Encode(FrameHeader{static_cast<std::uint8_t>(index), 1, 1}, msg, v2);
    Write(dir + "/" + std::to_string(index) + "_" + kind + "_v2", v2);
    std::vector<std::uint8_t> v1;
    wellclear::mavlink::EncodeV1(FrameHeader{static_cast<std::uint8_t>(index), 1, 1}, msg, v1);
    Write(dir + "/" + std::to_string(index) + "_" + kind + "_v1", v1);
    all.insert(all.end(), v2.begin(), v2.end());
    all.push_back(0x55);  // a garbage byte between frames
    all.insert(all.end(), v1.begin(), v1.end());
    ++index;
  };
  std::apply([&](const auto&... m) { (add(m, "full"), ...); }, wellclear::mavlink::testing::Full());
  std::apply([&](const auto&... m) { (add(m, "zeros"), ...); },
             wellclear::mavlink::testing::TrailingZeros());
  Write(dir + "/stream", all);
  std::vector<std::uint8_t> signed_frame;
  wellclear::mavlink::Encode(FrameHeader{}, wellclear::mavlink::Heartbeat{}, signed_frame);
  signed_frame[2] = wellclear::mavlink::kIncompatFlagSigned;
  signed_frame.insert(signed_frame.end(), wellclear::mavlink::kSignatureLength, 0xAB);
  Write(dir + "/signed", signed_frame);
  return 0;
}
