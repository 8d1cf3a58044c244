#include "wellclear/record/log_file.hpp"

#include <google/protobuf/io/zero_copy_stream_impl_lite.h>
#include <google/protobuf/util/delimited_message_util.h>

#include <cerrno>
#include <cstring>
#include <string>
#include <utility>

#include "wellclear/record/convert.hpp"

namespace wellclear::record {
namespace {

std::string SystemError(const std::string& path, const char* what) {
  return path + ": " + what + ": " + std::strerror(errno);
}

/// The message as protobuf's delimited format: varint32 length, then bytes.
std::string Delimited(const google::protobuf::MessageLite& message) {
  std::string bytes;
  {
    google::protobuf::io::StringOutputStream stream(&bytes);
    google::protobuf::util::SerializeDelimitedToZeroCopyStream(message, &stream);
  }  // the stream's destructor trims the string to what was written
  return bytes;
}

}  // namespace

// --- writer ------------------------------------------------------------------

Result<LogWriter> LogWriter::Create(const std::string& path, RecordingHeader header) {
  std::FILE* file = std::fopen(path.c_str(), "wb");
  if (file == nullptr) return Error{SystemError(path, "cannot create")};
  LogWriter writer(path, file);
  header.format_version = kFormatVersion;
  std::string prefix(kMagic);
  prefix.push_back(static_cast<char>(kFormatVersion));
  if (const Result<void> r = writer.WriteDelimited(prefix + Delimited(ToProto(header))); !r) {
    return r.error();
  }
  if (const Result<void> r = writer.Flush(); !r) return r.error();
  return writer;
}

Result<void> LogWriter::Append(const RecordedEntry& entry) {
  if (Result<void> r = WriteDelimited(Delimited(ToProto(entry))); !r) return r;
  ++entries_written_;
  return {};
}

Result<void> LogWriter::WriteDelimited(const std::string& bytes) {
  if (std::fwrite(bytes.data(), 1, bytes.size(), file_.get()) != bytes.size()) {
    return Error{SystemError(path_, "write failed")};
  }
  bytes_written_ += bytes.size();
  return {};
}

Result<void> LogWriter::Flush() {
  if (std::fflush(file_.get()) != 0) return Error{SystemError(path_, "flush failed")};
  return {};
}

// --- reader ------------------------------------------------------------------

Result<LogReader> LogReader::Open(const std::string& path) {
  std::FILE* file = std::fopen(path.c_str(), "rb");
  if (file == nullptr) return Error{SystemError(path, "cannot open")};
  LogReader reader(path, file);

  std::string prefix(kMagic.size() + 1, '\0');
  const std::size_t got = std::fread(prefix.data(), 1, prefix.size(), file);
  if (got < kMagic.size() || std::string_view(prefix).substr(0, kMagic.size()) != kMagic) {
    return Error{path + ": not a wellclear recording (the file does not start with \"" +
                 std::string(kMagic) + "\")"};
  }
  if (got < prefix.size()) return Error{path + ": truncated before the header"};
  const auto version = static_cast<std::uint8_t>(prefix.back());
  if (version != kFormatVersion) {
    return Error{path + ": recording format version " + std::to_string(version) +
                 ", this build reads version " + std::to_string(kFormatVersion)};
  }
  reader.offset_ = prefix.size();

  std::string bytes;
  const Result<Frame> frame = reader.ReadDelimited(bytes);
  if (!frame) return frame.error();
  pb::Header header;
  if (frame.value() != Frame::kWhole) return Error{path + ": truncated in the header"};
  if (!header.ParseFromString(bytes)) return Error{path + ": the header does not parse"};
  reader.header_ = FromProto(header);
  if (reader.header_.format_version != version) {
    return Error{path + ": header says format version " +
                 std::to_string(reader.header_.format_version) + ", the prefix " +
                 std::to_string(version)};
  }
  return reader;
}

Result<LogReader::Frame> LogReader::ReadDelimited(std::string& bytes) {
  // varint32: 7 bits per byte, least significant first, high bit = more.
  std::uint32_t size = 0;
  for (int shift = 0;; shift += 7) {
    const int c = std::fgetc(file_.get());
    if (c == EOF) return shift == 0 ? Frame::kEnd : Frame::kCut;
    ++offset_;
    if (shift == 28 && (c & 0xF0) != 0) return Error{Where() + ": bad length prefix"};
    size |= static_cast<std::uint32_t>(c & 0x7F) << static_cast<unsigned>(shift);
    if ((c & 0x80) == 0) break;
  }
  if (size > kMaxMessageBytes) {
    return Error{Where() + ": length " + std::to_string(size) + " is beyond the limit of " +
                 std::to_string(kMaxMessageBytes) + " bytes (damaged file)"};
  }
  bytes.resize(size);
  const std::size_t got = std::fread(bytes.data(), 1, size, file_.get());
  offset_ += got;
  return got == size ? Frame::kWhole : Frame::kCut;
}

Result<std::optional<RecordedEntry>> LogReader::Next() {
  if (truncated_) return std::optional<RecordedEntry>();
  const std::uint64_t start = offset_;
  std::string bytes;
  const Result<Frame> frame = ReadDelimited(bytes);
  if (!frame) return frame.error();
  if (frame.value() == Frame::kCut) truncated_ = true;
  if (frame.value() != Frame::kWhole) return std::optional<RecordedEntry>();
  pb::Entry entry;
  const auto at = [&] {
    return path_ + ": entry " + std::to_string(entries_read_) + " at byte " + std::to_string(start);
  };
  if (!entry.ParseFromString(bytes)) return Error{at() + ": does not parse (damaged file)"};
  Result<RecordedEntry> converted = FromProto(entry);
  if (!converted) return Error{at() + ": " + converted.error().message};
  ++entries_read_;
  return std::optional<RecordedEntry>(std::move(converted).value());
}

std::string LogReader::Where() const { return path_ + ": byte " + std::to_string(offset_); }

std::string LogReader::Summary() const {
  const std::string n = std::to_string(entries_read_) + " entries";
  return truncated_ ? "truncated after " + n : n;
}

}  // namespace wellclear::record
