#pragma once

/// The recording file format: the 8-byte prefix kMagic + kFormatVersion,
/// then the Header, then Entries, each a length-delimited Protobuf message
/// (varint32 length, then the bytes — protobuf's delimited format) of
/// idl/proto/wellclear/record.proto. Nothing is ever rewritten in place, so a
/// writer killed at any moment leaves a file that reads up to its last whole
/// entry.

#include <cstdint>
#include <cstdio>
#include <memory>
#include <optional>
#include <string>
#include <string_view>

#include "wellclear/core/result.hpp"
#include "wellclear/record/entry.hpp"

namespace wellclear::record {

/// First 7 bytes of every recording.
inline constexpr std::string_view kMagic = "WCLRLOG";
/// The format this build writes and reads (the 8th byte, and Header.format_version).
inline constexpr std::uint8_t kFormatVersion = 1;
/// Largest entry (or header) accepted, in bytes: a bigger length is damage.
inline constexpr std::uint32_t kMaxMessageBytes = 64U << 20U;

/// Appends entries to a new recording (move-only).
class LogWriter {
 public:
  /// Creates or truncates `path`, writes the prefix and `header` (with
  /// format_version set to kFormatVersion) and flushes them. An Error names
  /// the file and the system's reason.
  static Result<LogWriter> Create(const std::string& path, RecordingHeader header);

  /// Buffers one entry (written whole or, if the process dies in between,
  /// cut short at the end of the file, which readers detect).
  Result<void> Append(const RecordedEntry& entry);
  /// Hands what is buffered to the operating system: a kill -9 after this
  /// loses none of it.
  Result<void> Flush();

  [[nodiscard]] std::uint64_t entries_written() const { return entries_written_; }
  [[nodiscard]] std::uint64_t bytes_written() const { return bytes_written_; }
  [[nodiscard]] const std::string& path() const { return path_; }

 private:
  struct CloseFile {
    void operator()(std::FILE* file) const { std::fclose(file); }
  };
  LogWriter(std::string path, std::FILE* file) : path_(std::move(path)), file_(file) {}
  Result<void> WriteDelimited(const std::string& bytes);

  std::string path_;
  std::unique_ptr<std::FILE, CloseFile> file_;
  std::uint64_t entries_written_ = 0;
  std::uint64_t bytes_written_ = 0;
};

/// Reads a recording entry by entry (move-only).
class LogReader {
 public:
  /// Opens `path` and reads its prefix and header. Errors name the file: not
  /// a recording (bad magic), another format version, a damaged or cut
  /// header.
  static Result<LogReader> Open(const std::string& path);

  [[nodiscard]] const RecordingHeader& header() const { return header_; }

  /// The next entry, or nothing at the end of the file — also when the last
  /// entry was cut short (then truncated() is true and the partial bytes are
  /// ignored). An entry that is there whole but does not parse is an Error
  /// naming the file, the entry's index and its byte offset.
  Result<std::optional<RecordedEntry>> Next();

  [[nodiscard]] std::uint64_t entries_read() const { return entries_read_; }
  /// Whether the file ends inside an entry (the writer was killed mid-write).
  [[nodiscard]] bool truncated() const { return truncated_; }
  /// "12 entries" or "truncated after 12 entries".
  [[nodiscard]] std::string Summary() const;

 private:
  struct CloseFile {
    void operator()(std::FILE* file) const { std::fclose(file); }
  };
  enum class Frame { kWhole, kEnd, kCut };
  LogReader(std::string path, std::FILE* file) : path_(std::move(path)), file_(file) {}
  /// Reads one length-delimited message into `bytes`; kEnd at a clean end
  /// of file, kCut when the file ends inside it. An absurd length is an
  /// Error.
  Result<Frame> ReadDelimited(std::string& bytes);
  [[nodiscard]] std::string Where() const;

  std::string path_;
  std::unique_ptr<std::FILE, CloseFile> file_;
  RecordingHeader header_;
  std::uint64_t offset_ = 0;  ///< bytes consumed so far
  std::uint64_t entries_read_ = 0;
  bool truncated_ = false;
};

}  // namespace wellclear::record
