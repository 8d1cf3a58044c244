// The recording file format: version 2 (compressed chunks) written then
// read, cut at every byte of its last chunk, damaged, sought; version 1
// (written here byte by byte, as the old recorder wrote it) still read; and
// files that are not recordings.
#include "wellclear/record/log_file.hpp"

#include <filesystem>
#include <fstream>
#include <gtest/gtest.h>
#include <iterator>
#include <set>
#include <string>
#include <vector>

#include "sample_messages.hpp"

namespace wellclear::record {
namespace {

namespace fs = std::filesystem;

class LogFileTest : public ::testing::Test {
 public:
  [[nodiscard]] std::string Path(const std::string& name) const { return dir_.Path(name); }

  static RecordingHeader Header() {
    RecordingHeader header;
    header.origin = GeodeticOrigin{53.35, -6.26, 85.5};
    header.description = "host test, wellclear-record --out x";
    header.start_time_ns = 1'797'286'389'000'000'000;
    return header;
  }

  /// Writes `entries` as version 2, flushing (closing a chunk) after the
  /// entries whose index is in `flush_after`; returns the file's size
  /// before the last chunk.
  static std::uint64_t WriteFile(const std::string& path, const std::vector<RecordedEntry>& entries,
                                 const std::set<std::size_t>& flush_after) {
    Result<LogWriter> writer = LogWriter::Create(path, Header());
    EXPECT_TRUE(writer.ok()) << writer.error().message;
    if (!writer.ok()) return 0;
    std::uint64_t before_last = 0;
    for (std::size_t i = 0; i < entries.size(); ++i) {
      EXPECT_TRUE(writer.value().Append(entries[i]).ok());
      if (flush_after.count(i) != 0) {
        EXPECT_TRUE(writer.value().Flush().ok());
        if (i + 1 < entries.size()) before_last = writer.value().bytes_written();
      }
    }
    EXPECT_TRUE(writer.value().Flush().ok());
    return before_last;
  }
  /// The sample entries in three chunks: 0-2, 3-4, 5-6.
  static std::uint64_t WriteSampleFile(const std::string& path) {
    return WriteFile(path, testing::SampleEntries(), {2, 4});
  }

  /// A version-1 file as the old LogWriter wrote it; returns the offset of
  /// the last entry.
  static std::uint64_t WriteV1File(const std::string& path,
                                   const std::vector<RecordedEntry>& entries) {
    return testing::WriteVersion1File(path, Header(), entries);
  }

  /// `count` copies of the sample entries' cycle, entry i at t0 + i * step.
  static std::vector<RecordedEntry> ManyEntries(std::size_t count, StampNs step_ns) {
    const std::vector<RecordedEntry> samples = testing::SampleEntries();
    std::vector<RecordedEntry> entries;
    for (std::size_t i = 0; i < count; ++i) {
      RecordedEntry e = samples[i % samples.size()];
      e.receive_time_ns = samples[0].receive_time_ns + static_cast<StampNs>(i) * step_ns;
      entries.push_back(std::move(e));
    }
    return entries;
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
    std::vector<ChunkInfo> chunks;
  };
  static std::vector<RecordedEntry> Rest(LogReader& reader) {
    std::vector<RecordedEntry> entries;
    for (;;) {
      Result<std::optional<RecordedEntry>> next = reader.Next();
      EXPECT_TRUE(next.ok()) << next.error().message;
      if (!next.ok() || !next.value()) break;
      entries.push_back(std::move(*next.value()));
    }
    return entries;
  }
  static ReadBack ReadAll(const std::string& path) {
    Result<LogReader> reader = LogReader::Open(path);
    EXPECT_TRUE(reader.ok()) << reader.error().message;
    ReadBack back;
    if (!reader.ok()) return back;
    back.header = reader.value().header();
    back.entries = Rest(reader.value());
    back.truncated = reader.value().truncated();
    back.summary = reader.value().Summary();
    back.chunks = reader.value().chunks();
    return back;
  }

  static std::string OpenError(const std::string& path) {
    const Result<LogReader> reader = LogReader::Open(path);
    return reader.ok() ? "(opened)" : reader.error().message;
  }

 private:
  testing::TestDirectory dir_;
};

TEST_F(LogFileTest, WrittenFileReadsBackTheSameHeaderEntriesAndChunks) {
  const std::string path = Path("run.wclog");
  WriteSampleFile(path);
  const ReadBack back = ReadAll(path);
  RecordingHeader expected = Header();
  expected.format_version = kFormatVersion;
  EXPECT_EQ(back.header, expected);
  EXPECT_EQ(back.entries, testing::SampleEntries());
  EXPECT_FALSE(back.truncated);
  EXPECT_EQ(back.summary, "7 entries");
  const StampNs t0 = testing::SampleEntries()[0].receive_time_ns;
  ASSERT_EQ(back.chunks.size(), 3U);
  const std::uint64_t firsts[] = {0, 3, 5};
  const std::uint32_t counts[] = {3, 2, 2};
  std::uint64_t offset = back.chunks[0].offset;
  for (std::size_t i = 0; i < 3; ++i) {
    SCOPED_TRACE("chunk " + std::to_string(i));
    const ChunkInfo& c = back.chunks[i];
    EXPECT_EQ(c.first_entry, firsts[i]);
    EXPECT_EQ(c.entries, counts[i]);
    EXPECT_EQ(c.min_stamp_ns, t0 + static_cast<StampNs>(firsts[i]));
    EXPECT_EQ(c.max_stamp_ns, t0 + static_cast<StampNs>(firsts[i] + counts[i] - 1));
    EXPECT_EQ(c.offset, offset);
    EXPECT_GT(c.compressed_bytes, 0U);
    EXPECT_GT(c.uncompressed_bytes, 0U);
    offset += kChunkHeaderBytes + c.compressed_bytes;
  }
  EXPECT_EQ(offset, fs::file_size(path));
}

TEST_F(LogFileTest, FileStartsWithTheMagicAndVersionByte) {
  const std::string path = Path("run.wclog");
  WriteSampleFile(path);
  const std::string bytes = Bytes(path);
  ASSERT_GT(bytes.size(), kMagic.size() + 1);
  EXPECT_EQ(bytes.substr(0, kMagic.size()), kMagic);
  EXPECT_EQ(static_cast<std::uint8_t>(bytes[kMagic.size()]), 2);
  EXPECT_EQ(kFormatVersion, 2);
}

TEST_F(LogFileTest, HeaderOnlyFileHasNoEntries) {
  const std::string path = Path("empty.wclog");
  ASSERT_TRUE(LogWriter::Create(path, Header()).ok());
  const ReadBack back = ReadAll(path);
  EXPECT_TRUE(back.entries.empty());
  EXPECT_TRUE(back.chunks.empty());
  EXPECT_FALSE(back.truncated);
  EXPECT_EQ(back.summary, "0 entries");
}

TEST_F(LogFileTest, RepeatedEntriesCompressAndAChunkClosesAtItsSizeBound) {
  const std::string path = Path("big.wclog");
  Result<LogWriter> writer = LogWriter::Create(path, Header());
  ASSERT_TRUE(writer.ok()) << writer.error().message;
  const std::vector<RecordedEntry> entries = ManyEntries(30'000, 1'000'000);
  for (const RecordedEntry& e : entries) ASSERT_TRUE(writer.value().Append(e).ok());
  // Without a flush, the chunks that reached the bound are in the file.
  const std::uint64_t closed = writer.value().chunks_written();
  EXPECT_GE(closed, 2U);
  ASSERT_TRUE(writer.value().Flush().ok());
  EXPECT_EQ(writer.value().chunks_written(), closed + 1);
  const ReadBack back = ReadAll(path);
  EXPECT_EQ(back.entries, entries);
  ASSERT_EQ(back.chunks.size(), closed + 1);
  std::uint64_t raw = 0;
  for (std::size_t i = 0; i < back.chunks.size(); ++i) {
    raw += back.chunks[i].uncompressed_bytes;
    if (i + 1 < back.chunks.size()) {
      EXPECT_GE(back.chunks[i].uncompressed_bytes, kChunkTargetBytes);
      EXPECT_LT(back.chunks[i].uncompressed_bytes, kChunkTargetBytes + 4096);
    }
  }
  EXPECT_EQ(raw, writer.value().uncompressed_bytes());
  // Seven messages repeated: zstd finds them.
  EXPECT_LT(fs::file_size(path) * 20, raw);
}

TEST_F(LogFileTest, EveryCompressionLevelReadsBackAndOthersAreRefused) {
  const std::vector<RecordedEntry> entries = ManyEntries(700, 1'000'000);
  for (const int level : {kMinCompressionLevel, kDefaultCompressionLevel, kMaxCompressionLevel}) {
    SCOPED_TRACE("level " + std::to_string(level));
    const std::string path = Path("level.wclog");
    {
      Result<LogWriter> writer = LogWriter::Create(path, Header(), level);
      ASSERT_TRUE(writer.ok()) << writer.error().message;
      for (const RecordedEntry& e : entries) ASSERT_TRUE(writer.value().Append(e).ok());
    }  // the destructor flushes
    EXPECT_EQ(ReadAll(path).entries, entries);
  }
  for (const int level : {kMinCompressionLevel - 1, kMaxCompressionLevel + 1}) {
    const std::string path = Path("bad.wclog");
    const Result<LogWriter> writer = LogWriter::Create(path, Header(), level);
    ASSERT_FALSE(writer.ok());
    EXPECT_EQ(writer.error().message,
              path + ": compression level " + std::to_string(level) + " is not in 1..19");
  }
}

TEST_F(LogFileTest, VersionOneFileStillReads) {
  const std::string path = Path("old.wclog");
  WriteV1File(path, testing::SampleEntries());
  Result<LogReader> reader = LogReader::Open(path);
  ASSERT_TRUE(reader.ok()) << reader.error().message;
  EXPECT_EQ(reader.value().format_version(), 1U);
  EXPECT_TRUE(reader.value().chunks().empty());
  const ReadBack back = ReadAll(path);
  RecordingHeader expected = Header();
  expected.format_version = 1;
  EXPECT_EQ(back.header, expected);
  EXPECT_EQ(back.entries, testing::SampleEntries());
  EXPECT_FALSE(back.truncated);
  EXPECT_EQ(back.summary, "7 entries");
}

/// Cuts the file at every byte from `last_start` (where its last entry or
/// chunk begins) to its end: each cut reads the first `whole` sample
/// entries, in `chunks` chunks, and is truncated unless cut at `last_start`.
void ExpectEveryCutReadsTheWholePart(const std::string& full_path, const std::string& path,
                                     std::uint64_t last_start, std::size_t whole,
                                     std::size_t chunks) {
  const std::string full = LogFileTest::Bytes(full_path);
  std::vector<RecordedEntry> expected = testing::SampleEntries();
  expected.resize(whole);
  ASSERT_GT(last_start, 0U);
  ASSERT_LT(last_start + 1, full.size());
  const std::string n = std::to_string(whole) + " entries";
  for (std::uint64_t cut = last_start; cut < full.size(); ++cut) {
    SCOPED_TRACE("cut at byte " + std::to_string(cut) + " of " + std::to_string(full.size()));
    LogFileTest::WriteBytes(path, full.substr(0, cut));
    const LogFileTest::ReadBack back = LogFileTest::ReadAll(path);
    EXPECT_EQ(back.entries, expected);
    EXPECT_EQ(back.chunks.size(), chunks);
    // Cut exactly at the boundary, the file is simply shorter.
    EXPECT_EQ(back.truncated, cut != last_start);
    EXPECT_EQ(back.summary, cut == last_start ? n : "truncated after " + n);
  }
}

TEST_F(LogFileTest, VersionOneCutAtEveryByteOfTheLastEntryReadsUpToThePreviousOne) {
  const std::string full_path = Path("full.wclog");
  const std::uint64_t last_start = WriteV1File(full_path, testing::SampleEntries());
  ExpectEveryCutReadsTheWholePart(full_path, Path("cut.wclog"), last_start, 6, 0);
}

TEST_F(LogFileTest, CutAtEveryByteOfTheLastChunkReadsTheChunksBeforeIt) {
  const std::string full_path = Path("full.wclog");
  const std::uint64_t last_start = WriteSampleFile(full_path);  // chunks 0-2, 3-4, 5-6
  ExpectEveryCutReadsTheWholePart(full_path, Path("cut.wclog"), last_start, 5, 2);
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
  for (const char version : {'\x00', '\x03'}) {
    bytes[kMagic.size()] = version;
    WriteBytes(path, bytes);
    EXPECT_EQ(OpenError(path), path + ": recording format version " +
                                   std::to_string(static_cast<int>(version)) +
                                   ", this build reads versions 1 to 2");
  }
}

TEST_F(LogFileTest, MissingFileIsAnErrorNamingIt) {
  const std::string path = Path("absent.wclog");
  EXPECT_EQ(OpenError(path), path + ": cannot open: No such file or directory");
}

TEST_F(LogFileTest, DamagedChunkPayloadIsAnErrorNamingTheFileChunkAndOffset) {
  const std::string path = Path("run.wclog");
  WriteSampleFile(path);
  const ReadBack good = ReadAll(path);
  ASSERT_EQ(good.chunks.size(), 3U);
  const ChunkInfo middle = good.chunks[1];
  const std::string full = Bytes(path);
  // Every byte of the middle chunk's payload, flipped in turn.
  for (std::uint32_t i = 0; i < middle.compressed_bytes; ++i) {
    SCOPED_TRACE("payload byte " + std::to_string(i));
    std::string bytes = full;
    bytes[middle.offset + kChunkHeaderBytes + i] ^= 0x5A;
    WriteBytes(path, bytes);
    Result<LogReader> reader = LogReader::Open(path);
    ASSERT_TRUE(reader.ok()) << reader.error().message;
    for (int e = 0; e < 3; ++e) ASSERT_TRUE(reader.value().Next().ok());
    const Result<std::optional<RecordedEntry>> bad = reader.value().Next();
    ASSERT_FALSE(bad.ok());
    EXPECT_EQ(bad.error().message, path + ": chunk 1 at byte " + std::to_string(middle.offset) +
                                       ": its payload does not match its CRC-32 (damaged file)");
  }
}

TEST_F(LogFileTest, DamagedChunkHeaderIsAnErrorNamingTheFileChunkAndOffset) {
  const std::string path = Path("run.wclog");
  WriteSampleFile(path);
  const ReadBack good = ReadAll(path);
  ASSERT_EQ(good.chunks.size(), 3U);
  const std::string full = Bytes(path);
  for (std::size_t i = 0; i < kChunkHeaderBytes; ++i) {
    SCOPED_TRACE("header byte " + std::to_string(i));
    std::string bytes = full;
    bytes[good.chunks[1].offset + i] ^= 0x01;
    WriteBytes(path, bytes);
    EXPECT_EQ(OpenError(path), path + ": chunk 1 at byte " + std::to_string(good.chunks[1].offset) +
                                   ": bad chunk header (damaged file)");
  }
}

TEST_F(LogFileTest, VersionOneDamagedEntryIsAnErrorNamingItsIndexAndOffset) {
  const std::string path = Path("run.wclog");
  const std::uint64_t last_start = WriteV1File(path, testing::SampleEntries());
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

TEST_F(LogFileTest, VersionOneAbsurdLengthIsAnError) {
  const std::string path = Path("run.wclog");
  WriteV1File(path, {});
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

// Seek on both versions: 100 entries 10 ms apart, version 2 in chunks of 10.
class SeekTest : public LogFileTest, public ::testing::WithParamInterface<int> {
 protected:
  void SetUp() override {
    entries_ = ManyEntries(100, 10'000'000);
    path_ = Path("seek.wclog");
    if (GetParam() == 1) {
      WriteV1File(path_, entries_);
    } else {
      std::set<std::size_t> flushes;
      for (std::size_t i = 9; i < entries_.size(); i += 10) flushes.insert(i);
      WriteFile(path_, entries_, flushes);
    }
    Result<LogReader> opened = LogReader::Open(path_);
    ASSERT_TRUE(opened.ok()) << opened.error().message;
    reader_.emplace(std::move(opened).value());
    ASSERT_EQ(reader_->format_version(), static_cast<std::uint32_t>(GetParam()));
    ASSERT_EQ(reader_->chunks().size(), GetParam() == 1 ? 0U : 10U);
  }
  /// What Next() gives after Seek(stamp_ns).
  std::vector<RecordedEntry> SeekAndRead(StampNs stamp_ns) {
    const Result<void> sought = reader_->Seek(stamp_ns);
    EXPECT_TRUE(sought.ok()) << sought.error().message;
    return Rest(*reader_);
  }
  [[nodiscard]] std::vector<RecordedEntry> From(std::size_t i) const {
    return {entries_.begin() + static_cast<std::ptrdiff_t>(i), entries_.end()};
  }
  [[nodiscard]] StampNs Stamp(std::size_t i) const { return entries_[i].receive_time_ns; }

  std::vector<RecordedEntry> entries_;
  std::string path_;
  std::optional<LogReader> reader_;
};

TEST_P(SeekTest, BeforeTheFirstEntryGivesEverything) {
  EXPECT_EQ(SeekAndRead(Stamp(0) - 1'000'000'000), entries_);
  EXPECT_EQ(SeekAndRead(Stamp(0)), entries_);
}

TEST_P(SeekTest, InTheMiddleGivesTheFirstEntryAtOrAfterTheStamp) {
  EXPECT_EQ(SeekAndRead(Stamp(55)), From(55));  // inside chunk 5
  EXPECT_EQ(SeekAndRead(Stamp(55) - 1), From(55));
  EXPECT_EQ(SeekAndRead(Stamp(54) + 1), From(55));
  EXPECT_EQ(SeekAndRead(Stamp(60)), From(60));  // first entry of chunk 6
  EXPECT_EQ(SeekAndRead(Stamp(59) + 1), From(60));
  EXPECT_EQ(SeekAndRead(Stamp(99)), From(99));
}

TEST_P(SeekTest, AfterTheLastEntryGivesNothing) {
  EXPECT_TRUE(SeekAndRead(Stamp(99) + 1).empty());
  // And back again.
  EXPECT_EQ(SeekAndRead(Stamp(20)), From(20));
}

TEST_P(SeekTest, SeekAfterReadingPartOfTheFileGoesBackOrForward) {
  for (int i = 0; i < 42; ++i) ASSERT_TRUE(reader_->Next().ok());
  EXPECT_EQ(SeekAndRead(Stamp(7)), From(7));
  EXPECT_EQ(SeekAndRead(Stamp(93)), From(93));
}

INSTANTIATE_TEST_SUITE_P(FormatVersions, SeekTest, ::testing::Values(1, 2),
                         [](const auto& p) { return "V" + std::to_string(p.param); });

TEST_F(LogFileTest, ChunksOfOneFrameContinueItsStreamAndSeekAcrossFramesMatchesAFullRead) {
  // 30,000 entries flushed every 100: 300 chunks in several frames.
  const std::vector<RecordedEntry> entries = ManyEntries(30'000, 1'000'000);
  std::set<std::size_t> flushes;
  for (std::size_t i = 99; i < entries.size(); i += 100) flushes.insert(i);
  const std::string path = Path("frames.wclog");
  WriteFile(path, entries, flushes);
  const ReadBack back = ReadAll(path);
  EXPECT_EQ(back.entries, entries);
  ASSERT_EQ(back.chunks.size(), 300U);
  std::size_t frames = 0;
  for (std::size_t i = 0; i < back.chunks.size(); ++i) {
    const bool starts = (back.chunks[i].flags & kChunkStartsFrame) != 0U;
    const bool after_end = i == 0 || (back.chunks[i - 1].flags & kChunkEndsFrame) != 0U;
    EXPECT_EQ(starts, after_end) << "chunk " << i;
    frames += starts ? 1 : 0;
  }
  EXPECT_GE(frames, 3U);
  EXPECT_LT(frames, 100U);  // not a frame per chunk
  Result<LogReader> reader = LogReader::Open(path);
  ASSERT_TRUE(reader.ok()) << reader.error().message;
  // Forward, backward, into the first, a middle and the last chunk of frames.
  for (const std::size_t i : {29'999UL, 15'050UL, 0UL, 100UL, 7'777UL, 7'778UL, 22'200UL, 150UL}) {
    SCOPED_TRACE("entry " + std::to_string(i));
    ASSERT_TRUE(reader.value().Seek(entries[i].receive_time_ns).ok());
    for (std::size_t k = i; k < std::min(i + 150, entries.size()); ++k) {
      Result<std::optional<RecordedEntry>> next = reader.value().Next();
      ASSERT_TRUE(next.ok()) << next.error().message;
      ASSERT_TRUE(next.value().has_value());
      EXPECT_EQ(*next.value(), entries[k]);
    }
  }
}

TEST_F(LogFileTest, SeekFindsTheFirstEntryInFileOrderWhenStampsGoBack) {
  // A wall clock stepped back: chunk 1's stamps are all below chunk 0's last.
  std::vector<RecordedEntry> entries = ManyEntries(6, 10);
  const StampNs stamps[] = {100, 200, 300, 150, 160, 400};
  for (std::size_t i = 0; i < entries.size(); ++i) entries[i].receive_time_ns = stamps[i];
  const std::string path = Path("back.wclog");
  WriteFile(path, entries, {2, 4});
  Result<LogReader> reader = LogReader::Open(path);
  ASSERT_TRUE(reader.ok()) << reader.error().message;
  ASSERT_EQ(reader.value().chunks().size(), 3U);
  EXPECT_EQ(reader.value().chunks()[0].max_stamp_ns, 300);
  EXPECT_EQ(reader.value().chunks()[1].min_stamp_ns, 150);
  ASSERT_TRUE(reader.value().Seek(155).ok());
  const std::vector<RecordedEntry> rest = Rest(reader.value());
  ASSERT_EQ(rest.size(), 5U);
  EXPECT_EQ(rest[0].receive_time_ns, 200);
  ASSERT_TRUE(reader.value().Seek(350).ok());
  const std::vector<RecordedEntry> last = Rest(reader.value());
  ASSERT_EQ(last.size(), 1U);
  EXPECT_EQ(last[0].receive_time_ns, 400);
}

}  // namespace
}  // namespace wellclear::record
