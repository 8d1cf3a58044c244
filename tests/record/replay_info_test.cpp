// wellclear-replay --info (PrintInfo) on files whose content the test knows:
// a version-2 file in two chunks, the same cut inside its last chunk, and a
// version-1 file.
#include <fmt/format.h>

#include <filesystem>
#include <fstream>
#include <gtest/gtest.h>
#include <iterator>
#include <sstream>
#include <string>
#include <vector>

#include "replay_app.hpp"
#include "sample_messages.hpp"

#include "wellclear/record/log_file.hpp"

namespace wellclear::recorder {
namespace {

namespace fs = std::filesystem;

class ReplayInfoTest : public ::testing::Test {
 protected:
  [[nodiscard]] std::string Path(const std::string& name) const { return dir_.Path(name); }

  static record::RecordingHeader Header() {
    record::RecordingHeader header;
    header.origin = record::GeodeticOrigin{53.35, -6.26, 85.5};
    header.description = "host test, wellclear-record --out x";
    header.start_time_ns = 1'797'286'389'000'000'000;  // 2026-12-14T22:13:09Z
    return header;
  }
  /// The seven sample entries twice, 250 ms apart from 2026-12-14T22:13:10Z.
  static std::vector<record::RecordedEntry> Entries() {
    std::vector<record::RecordedEntry> entries;
    for (int pass = 0; pass < 2; ++pass) {
      for (record::RecordedEntry e : record::testing::SampleEntries()) {
        e.receive_time_ns =
            1'797'286'390'000'000'000 + static_cast<StampNs>(entries.size()) * 250'000'000;
        entries.push_back(std::move(e));
      }
    }
    return entries;
  }

  /// Version 2, a chunk per pass; returns where the second chunk begins.
  static std::uint64_t WriteFile(const std::string& path) {
    Result<record::LogWriter> writer = record::LogWriter::Create(path, Header());
    EXPECT_TRUE(writer.ok()) << writer.error().message;
    std::uint64_t second = 0;
    const std::vector<record::RecordedEntry> entries = Entries();
    for (std::size_t i = 0; i < entries.size(); ++i) {
      EXPECT_TRUE(writer.value().Append(entries[i]).ok());
      if (i == 6) {
        EXPECT_TRUE(writer.value().Flush().ok());
        second = writer.value().bytes_written();
      }
    }
    EXPECT_TRUE(writer.value().Flush().ok());
    return second;
  }

  static std::string Info(const std::string& path) {
    ReplayOptions options;
    options.file = path;
    std::ostringstream out;
    const Result<void> printed = PrintInfo(options, out);
    EXPECT_TRUE(printed.ok()) << printed.error().message;
    return out.str();
  }

  /// The lines every file of these tests has, from "file:" to "time span:".
  static std::string Head(const std::string& path, int version, int per_topic,
                          const std::string& last) {
    std::string text = "file: " + path + "\nformat version: " + std::to_string(version) +
                       "\n"
                       "started: 2026-12-14T22:13:09.000Z\n"
                       "origin: 53.35, -6.26, 85.5 m\n"
                       "description: host test, wellclear-record --out x\n"
                       "entries: " +
                       std::to_string(7 * per_topic) + "\n";
    for (const char* topic :
         {"vehicle_state", "mission", "plot", "track", "conflict", "truth", "status"}) {
      text += fmt::format("  {:<14} {}\n", topic, per_topic);
    }
    return text + "time span: 2026-12-14T22:13:10.000Z to " + last + "\n";
  }

 private:
  record::testing::TestDirectory dir_;
};

TEST_F(ReplayInfoTest, VersionTwoFileShowsTopicsSpanChunksAndBytes) {
  const std::string path = Path("run.wclog");
  WriteFile(path);
  const Result<record::LogReader> reader = record::LogReader::Open(path);
  ASSERT_TRUE(reader.ok()) << reader.error().message;
  const std::vector<record::ChunkInfo>& chunks = reader.value().chunks();
  ASSERT_EQ(chunks.size(), 2U);
  const std::uint64_t raw = chunks[0].uncompressed_bytes + chunks[1].uncompressed_bytes;
  const std::uint64_t packed = chunks[0].compressed_bytes + chunks[1].compressed_bytes;
  EXPECT_EQ(Info(path), Head(path, 2, 2, "2026-12-14T22:13:13.250Z, 3.250 s") + "chunks: 2\n" +
                            fmt::format("entry bytes: {} uncompressed, {} compressed ({:.1f}x)\n",
                                        raw, packed, static_cast<double>(raw) / packed) +
                            "file bytes: " + std::to_string(fs::file_size(path)) +
                            "\n"
                            "truncated: no\n");
}

TEST_F(ReplayInfoTest, FileCutInsideItsLastChunkSaysTruncatedAndCountsTheWholeChunk) {
  const std::string full = Path("full.wclog");
  const std::uint64_t second = WriteFile(full);
  std::ifstream in(full, std::ios::binary);
  const std::string bytes{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  const std::string path = Path("cut.wclog");
  std::ofstream(path, std::ios::binary) << bytes.substr(0, second + 10);
  const std::string info = Info(path);
  EXPECT_EQ(info.substr(0, info.find("chunks:")),
            Head(path, 2, 1, "2026-12-14T22:13:11.500Z, 1.500 s"));
  EXPECT_NE(info.find("\nchunks: 1\n"), std::string::npos) << info;
  EXPECT_NE(info.find("\nfile bytes: " + std::to_string(second + 10) + "\n"), std::string::npos)
      << info;
  EXPECT_NE(info.find("\ntruncated: yes, the bytes after the last whole chunk are ignored\n"),
            std::string::npos)
      << info;
}

TEST_F(ReplayInfoTest, VersionOneFileHasNoChunks) {
  const std::string path = Path("old.wclog");
  record::testing::WriteVersion1File(path, Header(), Entries());
  EXPECT_EQ(Info(path), Head(path, 1, 2, "2026-12-14T22:13:13.250Z, 3.250 s") +
                            "chunks: none (format 1 is neither chunked nor compressed)\n"
                            "file bytes: " +
                            std::to_string(fs::file_size(path)) +
                            "\n"
                            "truncated: no\n");
}

TEST_F(ReplayInfoTest, NotARecordingIsAnError) {
  const std::string path = Path("notes.txt");
  std::ofstream(path) << "hello\n";
  ReplayOptions options;
  options.file = path;
  std::ostringstream out;
  const Result<void> printed = PrintInfo(options, out);
  ASSERT_FALSE(printed.ok());
  EXPECT_EQ(printed.error().message,
            path + ": not a wellclear recording (the file does not start with \"WCLRLOG\")");
  EXPECT_EQ(out.str(), "");
}

}  // namespace
}  // namespace wellclear::recorder
