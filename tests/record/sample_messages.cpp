#include "sample_messages.hpp"

#include <google/protobuf/util/delimited_message_util.h>
#include <unistd.h>

#include <algorithm>
#include <fstream>
#include <gtest/gtest.h>
#include <sstream>

#include "../bus/test_messages.hpp"

#include "wellclear/record/convert.hpp"
#include "wellclear/record/log_file.hpp"

namespace wellclear::record::testing {

std::vector<RecordedEntry> SampleEntries() {
  const StampNs t0 = 1'797'286'390'000'000'000;
  return {
      {"wellclear/vehicle_state", t0, bus::testing::FullVehicleState()},
      {"wellclear/mission", t0 + 1, bus::testing::FullMission()},
      {"wellclear/plot", t0 + 2, bus::testing::FullPlot()},
      {"wellclear/track", t0 + 3, bus::testing::FullTrack()},
      {"wellclear/conflict", t0 + 4, bus::testing::FullConflictAlert()},
      {"wellclear/truth", t0 + 5, bus::testing::FullTruthState()},
      {"wellclear/status", t0 + 6, bus::testing::FullServiceStatus()},
  };
}

TestDirectory::TestDirectory() {
  std::string name = ::testing::UnitTest::GetInstance()->current_test_info()->name();
  std::replace(name.begin(), name.end(), '/', '_');  // parameterised tests: "Name/V1"
  dir_ = std::filesystem::temp_directory_path() /
         ("wellclear_record_test_" + std::to_string(::getpid()) + "_" + name);
  std::filesystem::create_directories(dir_);
}

TestDirectory::~TestDirectory() {
  std::error_code ignored;
  std::filesystem::remove_all(dir_, ignored);
}

std::uint64_t WriteVersion1File(const std::string& path, RecordingHeader header,
                                const std::vector<RecordedEntry>& entries) {
  std::ostringstream out;
  out << kMagic << '\x01';
  header.format_version = 1;
  google::protobuf::util::SerializeDelimitedToOstream(ToProto(header), &out);
  std::uint64_t last = out.str().size();
  for (const RecordedEntry& e : entries) {
    last = out.str().size();
    google::protobuf::util::SerializeDelimitedToOstream(ToProto(e), &out);
  }
  std::ofstream(path, std::ios::binary | std::ios::trunc) << out.str();
  return last;
}

}  // namespace wellclear::record::testing
