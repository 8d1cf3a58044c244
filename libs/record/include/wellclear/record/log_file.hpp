#pragma once

/// The recording file format (docs/record-replay.md, "File format").
///
/// Both versions start with the 8-byte prefix kMagic + a format-version
/// byte, then the Header as one length-delimited Protobuf message (varint32
/// length, then the bytes — protobuf's delimited format) of
/// idl/proto/wellclear/record.proto.
///
/// Version 1 (read only): then Entries, each length-delimited.
///
/// Version 2 (written): then chunks. A chunk is a fixed kChunkHeaderBytes
/// header (all little-endian: u32 kChunkMagic, u32 entry count, i64
/// smallest and i64 largest receive_time_ns of its entries, u32
/// uncompressed and u32 compressed payload size, u32 flags (kChunkStartsFrame,
/// kChunkEndsFrame), u32 CRC-32 of the payload, u32 CRC-32 of the 40 bytes
/// before it), then the payload: the chunk's entries, each length-delimited
/// as in version 1, compressed as a piece of one zstd stream. The writer
/// closes a chunk at every Flush() (zstd's ZSTD_e_flush: what was written
/// decodes without what follows) and when it holds kChunkTargetBytes; a
/// zstd frame (the unit of compression history, with zstd's checksum at its
/// end) spans the chunks of up to kFrameTargetBytes, so chunks of 100 ms
/// compress as well as a megabyte would. Decoding a chunk needs the chunks
/// of its frame before it. Nothing is ever rewritten in place, so a writer
/// killed at any moment leaves a file that reads up to its last whole
/// chunk. There is no trailer: the reader builds the index (ChunkInfo per
/// chunk) at Open by walking the chunk headers and skipping the payloads,
/// which is what Seek() uses.

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "wellclear/core/result.hpp"
#include "wellclear/record/entry.hpp"

namespace wellclear::record {

/// First 7 bytes of every recording.
inline constexpr std::string_view kMagic = "WCLRLOG";
/// The format this build writes (the 8th byte, and Header.format_version).
inline constexpr std::uint8_t kFormatVersion = 2;
/// The oldest format this build reads.
inline constexpr std::uint8_t kOldestFormatVersion = 1;
/// Largest entry (or header) accepted, in bytes: a bigger length is damage.
inline constexpr std::uint32_t kMaxMessageBytes = 64U << 20U;
/// "WCCK" read as a little-endian u32: the first 4 bytes of every chunk.
inline constexpr std::uint32_t kChunkMagic = 0x4B434357;
/// Size of a chunk's fixed header.
inline constexpr std::size_t kChunkHeaderBytes = 44;
/// Chunk header flags: the chunk begins a zstd frame / ends it.
inline constexpr std::uint32_t kChunkStartsFrame = 1U;
inline constexpr std::uint32_t kChunkEndsFrame = 2U;
/// The writer closes a chunk once its entries reach this many bytes...
inline constexpr std::size_t kChunkTargetBytes = 1U << 20U;
/// ...and ends the zstd frame with the chunk that brings it to this many.
inline constexpr std::size_t kFrameTargetBytes = 1U << 20U;
/// zstd's compression level the writer uses unless told otherwise, and the
/// range it takes (docs/record-replay.md has the sizes and CPU of each).
inline constexpr int kDefaultCompressionLevel = 9;
inline constexpr int kMinCompressionLevel = 1;
inline constexpr int kMaxCompressionLevel = 19;
/// Largest chunk (uncompressed or compressed) accepted: a bigger size is damage.
inline constexpr std::uint32_t kMaxChunkBytes = 256U << 20U;

/// One chunk of a version-2 file, as its header describes it.
struct ChunkInfo {
  std::uint64_t offset = 0;       ///< byte offset of the chunk header in the file
  std::uint64_t first_entry = 0;  ///< index in the file of the chunk's first entry
  std::uint32_t entries = 0;
  StampNs min_stamp_ns = 0;  ///< smallest receive_time_ns of its entries
  StampNs max_stamp_ns = 0;  ///< largest receive_time_ns of its entries
  std::uint32_t uncompressed_bytes = 0;
  std::uint32_t compressed_bytes = 0;  ///< payload only, without the header
  std::uint32_t flags = 0;             ///< kChunkStartsFrame, kChunkEndsFrame
};

/// Appends entries to a new version-2 recording (move-only). The destructor
/// flushes (ignoring errors): call Flush() to see them.
class LogWriter {
 public:
  /// Creates or truncates `path`, writes the prefix and `header` (with
  /// format_version set to kFormatVersion) and flushes them. An Error names
  /// the file and the system's reason. `compression_level`: zstd's, from
  /// kMinCompressionLevel to kMaxCompressionLevel.
  static Result<LogWriter> Create(const std::string& path, RecordingHeader header,
                                  int compression_level = kDefaultCompressionLevel);
  LogWriter(LogWriter&&) noexcept;
  LogWriter& operator=(LogWriter&&) noexcept;
  ~LogWriter();

  /// Adds one entry to the open chunk; a chunk that reaches
  /// kChunkTargetBytes is compressed and written.
  Result<void> Append(const RecordedEntry& entry);
  /// Closes the open chunk (if it holds entries) and hands everything to
  /// the operating system: a kill -9 after this loses none of it.
  Result<void> Flush();

  [[nodiscard]] std::uint64_t entries_written() const;
  /// Bytes in the file so far (prefix, header, closed chunks).
  [[nodiscard]] std::uint64_t bytes_written() const;
  /// Bytes of the entries before compression, the open chunk's too.
  [[nodiscard]] std::uint64_t uncompressed_bytes() const;
  [[nodiscard]] std::uint64_t chunks_written() const;
  [[nodiscard]] const std::string& path() const;

 private:
  struct Impl;
  explicit LogWriter(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

/// Reads a recording of either version entry by entry (move-only).
class LogReader {
 public:
  /// Opens `path`, reads its prefix and header and, for version 2, the
  /// index (every chunk header). Errors name the file: not a recording (bad
  /// magic), an unknown format version, a damaged or cut header, a damaged
  /// chunk header ("chunk N at byte B").
  static Result<LogReader> Open(const std::string& path);
  LogReader(LogReader&&) noexcept;
  LogReader& operator=(LogReader&&) noexcept;
  ~LogReader();

  [[nodiscard]] const RecordingHeader& header() const;
  /// 1 or 2 (the prefix's byte).
  [[nodiscard]] std::uint32_t format_version() const;

  /// The next entry, or nothing at the end of the file — also when the file
  /// was cut short (then truncated() is true and the partial bytes are
  /// ignored). An entry or chunk that is there whole but does not
  /// decompress or parse is an Error naming the file, the chunk (version 2)
  /// and the entry with byte offsets.
  Result<std::optional<RecordedEntry>> Next();

  /// Positions the reader so that Next() returns the first entry (in file
  /// order) whose receive_time_ns is ≥ `stamp_ns`, or nothing when there is
  /// none. Version 2: an index lookup and the decompression of one chunk
  /// (and of the chunks of its frame before it, at most kFrameTargetBytes);
  /// version 1: a scan from the first entry. Errors as Next().
  Result<void> Seek(StampNs stamp_ns);

  /// Version 2: every whole chunk, in file order (empty for version 1).
  [[nodiscard]] const std::vector<ChunkInfo>& chunks() const;

  /// Entries Next() has returned since Open.
  [[nodiscard]] std::uint64_t entries_read() const;
  /// Whether the file ends inside an entry (version 1, known once read to
  /// there) or inside a chunk (version 2, known at Open): the writer was
  /// killed mid-write.
  [[nodiscard]] bool truncated() const;
  /// "12 entries" or "truncated after 12 entries".
  [[nodiscard]] std::string Summary() const;

 private:
  struct Impl;
  explicit LogReader(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace wellclear::record
