// The recording file format: written then read, cut short at every byte of
// its last entry, and files that are not recordings.
#include "wellclear/record/log_file.hpp"

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <gtest/gtest.h>
#include <iterator>
#include <string>
#include <vector>

#include "sample_messages.hpp"

namespace wellclear::record {
namespace {

namespace fs = std::filesystem;

class LogFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("wellclear_record_test_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  [[nodiscard]] std::string Path(const std::string& name) const { return (dir_ / name).string(); }

  static RecordingHeader Header() {
    RecordingHeader header;
    header.origin = GeodeticOrigin{53.35, -6.26, 85.5};
    header.description = "host test, wellclear-record --out x";
    header.start_time_ns = 1'797'286'389'000'000'000;
    return header;
  }

  /// Writes the sample entries; returns the file's size before the last one.
  std::uint64_t WriteSampleFile(const std::string& path) {
    Result<LogWriter> writer = LogWriter::Create(path, Header());
    EXPECT_TRUE(writer.ok()) << writer.error().message;
    const std::vector<RecordedEntry> entries = testing::SampleEntries();
    std::uint64_t before_last = 0;
    for (const RecordedEntry& e : entries) {
      before_last = writer.value().bytes_written();
      EXPECT_TRUE(writer.value().Append(e).ok());
    }
    EXPECT_TRUE(writer.value().Flush().ok());
    return before_last;
  }

  static std::string Bytes(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  }
  static void WriteBytes(const std::string& path, const std::string& bytes) {
    std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
  }

  struct ReadBack {
    RecordingHeader header;
    std::vector<RecordedEntry> entries;
    bool truncated = false;
    std::string summary;
  };
  static ReadBack ReadAll(const std::string& path) {
    Result<LogReader> reader = LogReader::Open(path);
    EXPECT_TRUE(reader.ok()) << reader.error().message;
    ReadBack back;
    if (!reader.ok()) return back;
    back.header = reader.value().header();
    for (;;) {
      Result<std::optional<RecordedEntry>> next = reader.value().Next();
      EXPECT_TRUE(next.ok()) << next.error().message;
      if (!next.ok() || !next.value()) break;
      back.entries.push_back(std::move(*next.value()));
    }
    back.truncated = reader.value().truncated();
    back.summary = reader.value().Summary();
    return back;
  }

  static std::string OpenError(const std::string& path) {
    const Result<LogReader> reader = LogReader::Open(path);
    return reader.ok() ? "(opened)" : reader.error().message;
  }

 private:
  fs::path dir_;
};

TEST_F(LogFileTest, WrittenFileReadsBackTheSameHeaderAndEntries) {
  const std::string path = Path("run.wclog");
  WriteSampleFile(path);
  const ReadBack back = ReadAll(path);
  RecordingHeader expected = Header();
  expected.format_version = kFormatVersion;
  EXPECT_EQ(back.header, expected);
  EXPECT_EQ(back.entries, testing::SampleEntries());
  EXPECT_FALSE(back.truncated);
  EXPECT_EQ(back.summary, "7 entries");
}

TEST_F(LogFileTest, FileStartsWithTheMagicAndVersionByte) {
  const std::string path = Path("run.wclog");
  WriteSampleFile(path);
  const std::string bytes = Bytes(path);
  ASSERT_GT(bytes.size(), kMagic.size() + 1);
  EXPECT_EQ(bytes.substr(0, kMagic.size()), kMagic);
  EXPECT_EQ(static_cast<std::uint8_t>(bytes[kMagic.size()]), kFormatVersion);
}

TEST_F(LogFileTest, HeaderOnlyFileHasNoEntries) {
  const std::string path = Path("empty.wclog");
  ASSERT_TRUE(LogWriter::Create(path, Header()).ok());
  const ReadBack back = ReadAll(path);
  EXPECT_TRUE(back.entries.empty());
  EXPECT_FALSE(back.truncated);
  EXPECT_EQ(back.summary, "0 entries");
}

TEST_F(LogFileTest, CutAtEveryByteOfTheLastEntryReadsUpToThePreviousOne) {
  const std::string full_path = Path("full.wclog");
  const std::uint64_t last_start = WriteSampleFile(full_path);
  const std::string full = Bytes(full_path);
  std::vector<RecordedEntry> expected = testing::SampleEntries();
  expected.pop_back();
  ASSERT_LT(last_start, full.size());
  for (std::uint64_t cut = last_start; cut < full.size(); ++cut) {
    SCOPED_TRACE("cut at byte " + std::to_string(cut) + " of " + std::to_string(full.size()));
    const std::string path = Path("cut.wclog");
    WriteBytes(path, full.substr(0, cut));
    const ReadBack back = ReadAll(path);
    EXPECT_EQ(back.entries, expected);
    // Cut exactly between two entries, the file is simply shorter.
    EXPECT_EQ(back.truncated, cut != last_start);
    EXPECT_EQ(back.summary, cut == last_start ? "6 entries" : "truncated after 6 entries");
  }
}

TEST_F(LogFileTest, CutInsideThePrefixOrHeaderIsAnError) {
  const std::string full_path = Path("full.wclog");
  ASSERT_TRUE(LogWriter::Create(full_path, Header()).ok());
  const std::string full = Bytes(full_path);
  const std::string path = Path("cut.wclog");
  for (std::size_t cut = 0; cut < full.size(); ++cut) {
    SCOPED_TRACE("cut at byte " + std::to_string(cut));
    WriteBytes(path, full.substr(0, cut));
    const std::string error = OpenError(path);
    if (cut < kMagic.size()) {
      EXPECT_EQ(error, path +
                           ": not a wellclear recording (the file does not start with "
                           "\"WCLRLOG\")");
    } else if (cut == kMagic.size()) {
      EXPECT_EQ(error, path + ": truncated before the header");
    } else {
      EXPECT_EQ(error, path + ": truncated in the header");
    }
  }
}

TEST_F(LogFileTest, BadMagicIsAClearError) {
  const std::string path = Path("notes.txt");
  WriteBytes(path, "hello, this is not a recording\n");
  EXPECT_EQ(OpenError(path),
            path + ": not a wellclear recording (the file does not start with \"WCLRLOG\")");
}

TEST_F(LogFileTest, OtherFormatVersionIsAClearError) {
  const std::string path = Path("run.wclog");
  WriteSampleFile(path);
  std::string bytes = Bytes(path);
  bytes[kMagic.size()] = 2;
  WriteBytes(path, bytes);
  EXPECT_EQ(OpenError(path), path + ": recording format version 2, this build reads version 1");
}

TEST_F(LogFileTest, MissingFileIsAnErrorNamingIt) {
  const std::string path = Path("absent.wclog");
  EXPECT_EQ(OpenError(path), path + ": cannot open: No such file or directory");
}

TEST_F(LogFileTest, DamagedEntryIsAnErrorNamingItsIndexAndOffset) {
  const std::string path = Path("run.wclog");
  const std::uint64_t last_start = WriteSampleFile(path);
  std::string bytes = Bytes(path);
  // Keep the last entry's length prefix; make its first byte an invalid tag
  // (field number 0).
  std::size_t body = last_start;
  while ((static_cast<unsigned char>(bytes[body]) & 0x80U) != 0) ++body;
  bytes[body + 1] = 0;
  WriteBytes(path, bytes);
  Result<LogReader> reader = LogReader::Open(path);
  ASSERT_TRUE(reader.ok()) << reader.error().message;
  for (int i = 0; i < 6; ++i) ASSERT_TRUE(reader.value().Next().ok());
  const Result<std::optional<RecordedEntry>> bad = reader.value().Next();
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.error().message, path + ": entry 6 at byte " + std::to_string(last_start) +
                                     ": does not parse (damaged file)");
}

TEST_F(LogFileTest, AbsurdLengthIsAnError) {
  const std::string path = Path("run.wclog");
  ASSERT_TRUE(LogWriter::Create(path, Header()).ok());
  std::string bytes = Bytes(path);
  bytes += std::string("\xff\xff\xff\xff\x0f", 5);  // 2^32 - 1
  WriteBytes(path, bytes);
  Result<LogReader> reader = LogReader::Open(path);
  ASSERT_TRUE(reader.ok()) << reader.error().message;
  const Result<std::optional<RecordedEntry>> bad = reader.value().Next();
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.error().message.find("length 4294967295 is beyond the limit"), std::string::npos)
      << bad.error().message;
}

}  // namespace
}  // namespace wellclear::record
