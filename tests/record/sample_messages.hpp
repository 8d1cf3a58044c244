#pragma once

// A recording's entries: one message of every topic type with every field
// set to a value other than its default (tests/bus/test_messages.hpp), so
// that a conversion that drops a field cannot pass a round trip.

#include <filesystem>
#include <string>
#include <vector>

#include "wellclear/record/entry.hpp"

namespace wellclear::record::testing {

/// One entry per topic type, in the order of Sample's alternatives, with
/// increasing receive times.
std::vector<RecordedEntry> SampleEntries();

/// A directory of its own for the running test (its name and the pid),
/// removed with everything in it at the end.
class TestDirectory {
 public:
  TestDirectory();
  ~TestDirectory();
  TestDirectory(const TestDirectory&) = delete;
  TestDirectory& operator=(const TestDirectory&) = delete;
  [[nodiscard]] std::string Path(const std::string& name) const { return (dir_ / name).string(); }

 private:
  std::filesystem::path dir_;
};

/// Writes a version-1 recording as the version-1 LogWriter did: the prefix
/// with version byte 1, then `header` (its format_version set to 1) and the
/// entries, each length-delimited. Returns the byte offset of the last
/// entry (of the end of the header when there is none).
std::uint64_t WriteVersion1File(const std::string& path, RecordingHeader header,
                                const std::vector<RecordedEntry>& entries);

}  // namespace wellclear::record::testing
