#include "wellclear/record/log_file.hpp"

#include <zstd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <string>
#include <utility>

#include "wellclear/record/convert.hpp"

namespace wellclear::record {
namespace {

std::string SystemError(const std::string& path, const char* what) {
  return path + ": " + what + ": " + std::strerror(errno);
}

struct CloseFile {
  void operator()(std::FILE* file) const { std::fclose(file); }
};
using FilePtr = std::unique_ptr<std::FILE, CloseFile>;
struct FreeCCtx {
  void operator()(ZSTD_CCtx* c) const { ZSTD_freeCCtx(c); }
};
struct FreeDCtx {
  void operator()(ZSTD_DCtx* d) const { ZSTD_freeDCtx(d); }
};

/// Appends `message` in protobuf's delimited format: varint32 length, then bytes.
void AppendDelimited(const google::protobuf::MessageLite& message, std::string& out) {
  auto size = static_cast<std::uint32_t>(message.ByteSizeLong());
  while (size >= 0x80U) {
    out.push_back(static_cast<char>((size & 0x7FU) | 0x80U));
    size >>= 7U;
  }
  out.push_back(static_cast<char>(size));
  message.AppendToString(&out);
}

/// Decodes one varint32 length from `next_byte()` (−1 at the end): nullopt
/// when the bytes end inside it; an Error (through `bad`) when it is longer
/// than 5 bytes or beyond kMaxMessageBytes.
enum class Frame { kWhole, kEnd, kCut };
template <typename NextByte>
Result<Frame> ReadLength(NextByte&& next_byte, std::uint32_t& size, const std::string& where) {
  size = 0;
  for (int shift = 0;; shift += 7) {
    const int c = next_byte();
    if (c < 0) return shift == 0 ? Frame::kEnd : Frame::kCut;
    if (shift == 28 && (c & 0xF0) != 0) return Error{where + ": bad length prefix"};
    size |= static_cast<std::uint32_t>(c & 0x7F) << static_cast<unsigned>(shift);
    if ((c & 0x80) == 0) break;
  }
  if (size > kMaxMessageBytes) {
    return Error{where + ": length " + std::to_string(size) + " is beyond the limit of " +
                 std::to_string(kMaxMessageBytes) + " bytes (damaged file)"};
  }
  return Frame::kWhole;
}

// CRC-32 (IEEE, reflected, as zlib's crc32) of a chunk header.
constexpr std::array<std::uint32_t, 256> kCrcTable = [] {
  std::array<std::uint32_t, 256> table{};
  for (std::uint32_t i = 0; i < 256; ++i) {
    std::uint32_t c = i;
    for (int k = 0; k < 8; ++k) c = (c & 1U) != 0 ? 0xEDB88320U ^ (c >> 1U) : c >> 1U;
    table[i] = c;
  }
  return table;
}();
std::uint32_t Crc32(const unsigned char* data, std::size_t size) {
  std::uint32_t c = 0xFFFFFFFFU;
  for (std::size_t i = 0; i < size; ++i) c = kCrcTable[(c ^ data[i]) & 0xFFU] ^ (c >> 8U);
  return c ^ 0xFFFFFFFFU;
}

using ChunkHeaderBytes = std::array<unsigned char, kChunkHeaderBytes>;
template <typename T>
void Put(ChunkHeaderBytes& b, std::size_t at, T value) {
  const auto u = static_cast<std::uint64_t>(value);
  for (std::size_t i = 0; i < sizeof(T); ++i) b[at + i] = static_cast<unsigned char>(u >> (8 * i));
}
template <typename T>
T Get(const ChunkHeaderBytes& b, std::size_t at) {
  std::uint64_t u = 0;
  for (std::size_t i = 0; i < sizeof(T); ++i) u |= std::uint64_t{b[at + i]} << (8 * i);
  return static_cast<T>(u);
}
// Field offsets of the chunk header (log_file.hpp).
constexpr std::size_t kAtMagic = 0, kAtEntries = 4, kAtMin = 8, kAtMax = 16, kAtRaw = 24,
                      kAtPacked = 28, kAtFlags = 32, kAtPayloadCrc = 36, kAtCrc = 40;

ChunkHeaderBytes EncodeChunkHeader(const ChunkInfo& c, std::uint32_t payload_crc) {
  ChunkHeaderBytes b{};
  Put(b, kAtMagic, kChunkMagic);
  Put(b, kAtEntries, c.entries);
  Put(b, kAtMin, c.min_stamp_ns);
  Put(b, kAtMax, c.max_stamp_ns);
  Put(b, kAtRaw, c.uncompressed_bytes);
  Put(b, kAtPacked, c.compressed_bytes);
  Put(b, kAtFlags, c.flags);
  Put(b, kAtPayloadCrc, payload_crc);
  Put(b, kAtCrc, Crc32(b.data(), kAtCrc));
  return b;
}

/// The chunk header's fields and its payload's CRC, or nothing when its
/// magic, CRC or sizes are wrong.
std::optional<std::pair<ChunkInfo, std::uint32_t>> DecodeChunkHeader(const ChunkHeaderBytes& b) {
  if (Get<std::uint32_t>(b, kAtMagic) != kChunkMagic ||
      Get<std::uint32_t>(b, kAtCrc) != Crc32(b.data(), kAtCrc)) {
    return std::nullopt;
  }
  ChunkInfo c;
  c.entries = Get<std::uint32_t>(b, kAtEntries);
  c.min_stamp_ns = Get<StampNs>(b, kAtMin);
  c.max_stamp_ns = Get<StampNs>(b, kAtMax);
  c.uncompressed_bytes = Get<std::uint32_t>(b, kAtRaw);
  c.compressed_bytes = Get<std::uint32_t>(b, kAtPacked);
  c.flags = Get<std::uint32_t>(b, kAtFlags);
  if (c.uncompressed_bytes > kMaxChunkBytes || c.compressed_bytes > kMaxChunkBytes) {
    return std::nullopt;
  }
  return std::pair(c, Get<std::uint32_t>(b, kAtPayloadCrc));
}

}  // namespace

// --- writer ------------------------------------------------------------------

struct LogWriter::Impl {
  std::string path;
  FilePtr file;
  std::unique_ptr<ZSTD_CCtx, FreeCCtx> cctx{ZSTD_createCCtx()};
  std::string open;  ///< the open chunk's delimited entries
  ChunkInfo open_chunk;
  std::string packed;           ///< scratch: the compressed payload
  std::size_t frame_bytes = 0;  ///< uncompressed bytes of the open frame's closed chunks
  std::uint64_t entries = 0;
  std::uint64_t bytes = 0;
  std::uint64_t uncompressed = 0;
  std::uint64_t chunks = 0;

  Result<void> Write(const void* data, std::size_t size) {
    if (std::fwrite(data, 1, size, file.get()) != size) {
      return Error{SystemError(path, "write failed")};
    }
    bytes += size;
    return {};
  }

  /// Compresses the open chunk as the next piece of the zstd stream (the
  /// frame's last when it reaches kFrameTargetBytes) and writes it.
  Result<void> CloseChunk() {
    if (open_chunk.entries == 0) return {};
    const bool ends = frame_bytes + open.size() >= kFrameTargetBytes;
    open_chunk.flags = (frame_bytes == 0 ? kChunkStartsFrame : 0U) | (ends ? kChunkEndsFrame : 0U);
    packed.resize(ZSTD_compressBound(open.size()) + 1024);
    ZSTD_inBuffer in{open.data(), open.size(), 0};
    ZSTD_outBuffer out{packed.data(), packed.size(), 0};
    for (;;) {
      const std::size_t left =
          ZSTD_compressStream2(cctx.get(), &out, &in, ends ? ZSTD_e_end : ZSTD_e_flush);
      if (ZSTD_isError(left) != 0U) {
        return Error{path + ": zstd compression failed: " + ZSTD_getErrorName(left)};
      }
      if (left == 0) break;
      packed.resize(packed.size() * 2);
      out.dst = packed.data();
      out.size = packed.size();
    }
    open_chunk.uncompressed_bytes = static_cast<std::uint32_t>(open.size());
    open_chunk.compressed_bytes = static_cast<std::uint32_t>(out.pos);
    const ChunkHeaderBytes header = EncodeChunkHeader(
        open_chunk, Crc32(reinterpret_cast<const unsigned char*>(packed.data()), out.pos));
    if (Result<void> r = Write(header.data(), header.size()); !r) return r;
    if (Result<void> r = Write(packed.data(), out.pos); !r) return r;
    ++chunks;
    frame_bytes = ends ? 0 : frame_bytes + open.size();
    open.clear();
    open_chunk = ChunkInfo{};
    return {};
  }
};

LogWriter::LogWriter(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
LogWriter::LogWriter(LogWriter&&) noexcept = default;
LogWriter& LogWriter::operator=(LogWriter&& other) noexcept {
  if (this != &other) {
    if (impl_) (void)Flush();
    impl_ = std::move(other.impl_);
  }
  return *this;
}
LogWriter::~LogWriter() {
  if (impl_) (void)Flush();
}

Result<LogWriter> LogWriter::Create(const std::string& path, RecordingHeader header,
                                    int compression_level) {
  if (compression_level < kMinCompressionLevel || compression_level > kMaxCompressionLevel) {
    return Error{path + ": compression level " + std::to_string(compression_level) + " is not in " +
                 std::to_string(kMinCompressionLevel) + ".." +
                 std::to_string(kMaxCompressionLevel)};
  }
  std::FILE* file = std::fopen(path.c_str(), "wb");
  if (file == nullptr) return Error{SystemError(path, "cannot create")};
  auto impl = std::make_unique<Impl>();
  impl->path = path;
  impl->file.reset(file);
  if (impl->cctx == nullptr ||
      ZSTD_isError(ZSTD_CCtx_setParameter(impl->cctx.get(), ZSTD_c_compressionLevel,
                                          compression_level)) != 0U ||
      ZSTD_isError(ZSTD_CCtx_setParameter(impl->cctx.get(), ZSTD_c_checksumFlag, 1)) != 0U) {
    return Error{path + ": cannot set up zstd compression"};
  }
  header.format_version = kFormatVersion;
  std::string prefix(kMagic);
  prefix.push_back(static_cast<char>(kFormatVersion));
  AppendDelimited(ToProto(header), prefix);
  if (const Result<void> r = impl->Write(prefix.data(), prefix.size()); !r) return r.error();
  LogWriter writer(std::move(impl));
  if (const Result<void> r = writer.Flush(); !r) return r.error();
  return writer;
}

Result<void> LogWriter::Append(const RecordedEntry& entry) {
  Impl& w = *impl_;
  const std::size_t before = w.open.size();
  AppendDelimited(ToProto(entry), w.open);
  ChunkInfo& c = w.open_chunk;
  if (c.entries == 0) {
    c.min_stamp_ns = c.max_stamp_ns = entry.receive_time_ns;
  } else {
    c.min_stamp_ns = std::min(c.min_stamp_ns, entry.receive_time_ns);
    c.max_stamp_ns = std::max(c.max_stamp_ns, entry.receive_time_ns);
  }
  ++c.entries;
  ++w.entries;
  w.uncompressed += w.open.size() - before;
  if (w.open.size() >= kChunkTargetBytes) return w.CloseChunk();
  return {};
}

Result<void> LogWriter::Flush() {
  if (Result<void> r = impl_->CloseChunk(); !r) return r;
  if (std::fflush(impl_->file.get()) != 0) return Error{SystemError(impl_->path, "flush failed")};
  return {};
}

std::uint64_t LogWriter::entries_written() const { return impl_->entries; }
std::uint64_t LogWriter::bytes_written() const { return impl_->bytes; }
std::uint64_t LogWriter::uncompressed_bytes() const { return impl_->uncompressed; }
std::uint64_t LogWriter::chunks_written() const { return impl_->chunks; }
const std::string& LogWriter::path() const { return impl_->path; }

// --- reader ------------------------------------------------------------------

struct LogReader::Impl {
  std::string path;
  FilePtr file;
  RecordingHeader header;
  std::uint32_t version = 0;
  std::uint64_t data_start = 0;  ///< byte after the header
  std::uint64_t entries_read = 0;
  bool truncated = false;
  std::optional<RecordedEntry> pending;  ///< found by Seek, returned by the next Next
  // Version 1.
  std::uint64_t offset = 0;      ///< bytes consumed so far
  std::uint64_t next_entry = 0;  ///< index in the file of the next entry
  // Version 2.
  static constexpr std::size_t kNone = static_cast<std::size_t>(-1);
  std::vector<ChunkInfo> chunks;
  std::vector<std::uint32_t> payload_crcs;  ///< one per chunk
  std::size_t decoded = kNone;              ///< the last chunk the zstd stream decoded
  std::size_t next_chunk = 0;               ///< the chunk to load when `payload` is used up
  std::size_t chunk = 0;                    ///< the chunk `payload` holds (when loaded)
  bool loaded = false;
  std::string payload;  ///< the loaded chunk's entries, decompressed
  std::string packed;   ///< scratch: its compressed bytes
  std::size_t cursor = 0;
  std::uint32_t chunk_entry = 0;  ///< entries of the loaded chunk taken so far
  std::unique_ptr<ZSTD_DCtx, FreeDCtx> dctx{ZSTD_createDCtx()};

  [[nodiscard]] std::string ChunkWhere(std::size_t i) const {
    return path + ": chunk " + std::to_string(i) + " at byte " + std::to_string(chunks[i].offset);
  }

  /// Version 1: one length-delimited message from the file into `bytes`.
  Result<Frame> ReadDelimited(std::string& bytes) {
    std::uint32_t size = 0;
    const Result<Frame> length = ReadLength(
        [&] {
          const int c = std::fgetc(file.get());
          if (c != EOF) ++offset;
          return c == EOF ? -1 : c;
        },
        size, path + ": byte " + std::to_string(offset));
    if (!length || length.value() != Frame::kWhole) return length;
    bytes.resize(size);
    const std::size_t got = std::fread(bytes.data(), 1, size, file.get());
    offset += got;
    return got == size ? Frame::kWhole : Frame::kCut;
  }

  /// Parses and converts one entry; `where` names it in errors.
  static Result<RecordedEntry> Parse(const char* data, std::size_t size, const std::string& where) {
    pb::Entry entry;
    if (!entry.ParseFromArray(data, static_cast<int>(size))) {
      return Error{where + ": does not parse (damaged file)"};
    }
    Result<RecordedEntry> converted = FromProto(entry);
    if (!converted) return Error{where + ": " + converted.error().message};
    return converted;
  }

  Result<std::optional<RecordedEntry>> ReadV1() {
    if (truncated) return std::optional<RecordedEntry>();
    const std::uint64_t start = offset;
    std::string bytes;
    const Result<Frame> frame = ReadDelimited(bytes);
    if (!frame) return frame.error();
    if (frame.value() == Frame::kCut) truncated = true;
    if (frame.value() != Frame::kWhole) return std::optional<RecordedEntry>();
    Result<RecordedEntry> entry =
        Parse(bytes.data(), bytes.size(),
              path + ": entry " + std::to_string(next_entry) + " at byte " + std::to_string(start));
    if (!entry) return entry.error();
    ++next_entry;
    return std::optional<RecordedEntry>(std::move(entry).value());
  }

  /// Version 2: decompresses chunk `i` into `out`, continuing the zstd
  /// stream of chunk i − 1 unless chunk i starts a frame.
  Result<void> Decode(std::size_t i, std::string& out) {
    const ChunkInfo& c = chunks[i];
    decoded = kNone;
    packed.resize(c.compressed_bytes);
    if (fseeko(file.get(), static_cast<off_t>(c.offset + kChunkHeaderBytes), SEEK_SET) != 0 ||
        std::fread(packed.data(), 1, packed.size(), file.get()) != packed.size()) {
      return Error{SystemError(ChunkWhere(i), "read failed")};
    }
    const auto damaged = [&](const std::string& what) {
      return Error{ChunkWhere(i) + ": " + what + " (damaged file)"};
    };
    if (Crc32(reinterpret_cast<const unsigned char*>(packed.data()), packed.size()) !=
        payload_crcs[i]) {
      return damaged("its payload does not match its CRC-32");
    }
    if ((c.flags & kChunkStartsFrame) != 0U) {
      (void)ZSTD_DCtx_reset(dctx.get(), ZSTD_reset_session_only);
    }
    out.resize(std::size_t{c.uncompressed_bytes} + 1);  // room for one byte too many
    ZSTD_inBuffer in{packed.data(), packed.size(), 0};
    ZSTD_outBuffer to{out.data(), out.size(), 0};
    std::size_t left = 0;
    do {
      const std::size_t before = in.pos + to.pos;
      left = ZSTD_decompressStream(dctx.get(), &to, &in);
      if (ZSTD_isError(left) != 0U) {
        return damaged(std::string("does not decompress: ") + ZSTD_getErrorName(left));
      }
      if (in.pos + to.pos == before) break;
    } while (in.pos < in.size || (to.pos < to.size && left != 0));
    if (to.pos != c.uncompressed_bytes || in.pos != in.size) {
      return damaged("decompresses to " + std::to_string(to.pos) + " bytes, its header says " +
                     std::to_string(c.uncompressed_bytes));
    }
    if ((c.flags & kChunkEndsFrame) != 0U && left != 0) {
      return damaged("does not end its zstd frame");
    }
    out.resize(to.pos);
    decoded = i;
    return {};
  }

  /// Version 2: chunk `i` into `payload`, after the chunks of its frame
  /// before it if the stream is not at i − 1.
  Result<void> Load(std::size_t i) {
    loaded = false;
    if ((chunks[i].flags & kChunkStartsFrame) == 0U && (decoded == kNone || decoded + 1 != i)) {
      std::size_t start = i;
      while (start > 0 && (chunks[start].flags & kChunkStartsFrame) == 0U) --start;
      for (std::size_t k = start; k < i; ++k) {
        if (Result<void> r = Decode(k, payload); !r) return r;
      }
    }
    if (Result<void> r = Decode(i, payload); !r) return r;
    chunk = i;
    next_chunk = i + 1;
    cursor = 0;
    chunk_entry = 0;
    loaded = true;
    return {};
  }

  Result<std::optional<RecordedEntry>> ReadV2() {
    while (!loaded || chunk_entry == chunks[chunk].entries) {
      if (loaded && cursor != payload.size()) {
        return Error{ChunkWhere(chunk) + ": " + std::to_string(payload.size() - cursor) +
                     " bytes after its last entry (damaged file)"};
      }
      if (next_chunk >= chunks.size()) {
        loaded = false;
        return std::optional<RecordedEntry>();
      }
      if (Result<void> r = Load(next_chunk); !r) return r.error();
    }
    const std::string where = ChunkWhere(chunk) + ", entry " + std::to_string(chunk_entry) +
                              " at byte " + std::to_string(cursor) + " of its entries";
    std::uint32_t size = 0;
    const Result<Frame> length = ReadLength(
        [&] {
          return cursor < payload.size() ? static_cast<unsigned char>(payload[cursor++]) : -1;
        },
        size, where);
    if (!length) return length.error();
    if (length.value() != Frame::kWhole || payload.size() - cursor < size) {
      return Error{where + ": cut short inside a whole chunk (damaged file)"};
    }
    Result<RecordedEntry> entry = Parse(payload.data() + cursor, size, where);
    if (!entry) return entry.error();
    cursor += size;
    ++chunk_entry;
    return std::optional<RecordedEntry>(std::move(entry).value());
  }

  Result<std::optional<RecordedEntry>> Read() { return version == 1 ? ReadV1() : ReadV2(); }

  /// Version 2: the chunk headers from `data_start` to the end of the file.
  Result<void> BuildIndex() {
    if (fseeko(file.get(), 0, SEEK_END) != 0) return Error{SystemError(path, "seek failed")};
    const auto size = static_cast<std::uint64_t>(ftello(file.get()));
    std::uint64_t at = data_start;
    std::uint64_t first_entry = 0;
    while (at < size) {
      ChunkHeaderBytes bytes{};
      if (size - at < kChunkHeaderBytes) break;  // cut inside the header
      if (fseeko(file.get(), static_cast<off_t>(at), SEEK_SET) != 0 ||
          std::fread(bytes.data(), 1, bytes.size(), file.get()) != bytes.size()) {
        return Error{SystemError(path, "read failed")};
      }
      std::optional<std::pair<ChunkInfo, std::uint32_t>> decoded_header = DecodeChunkHeader(bytes);
      if (!decoded_header) {
        return Error{path + ": chunk " + std::to_string(chunks.size()) + " at byte " +
                     std::to_string(at) + ": bad chunk header (damaged file)"};
      }
      auto& [c, payload_crc] = *decoded_header;
      if (size - at - kChunkHeaderBytes < c.compressed_bytes) break;  // cut inside the payload
      c.offset = at;
      c.first_entry = first_entry;
      first_entry += c.entries;
      at += kChunkHeaderBytes + c.compressed_bytes;
      chunks.push_back(c);
      payload_crcs.push_back(payload_crc);
    }
    truncated = at < size;
    return {};
  }

  Result<void> Seek(StampNs stamp_ns) {
    pending.reset();
    if (version == 1) {
      if (fseeko(file.get(), static_cast<off_t>(data_start), SEEK_SET) != 0) {
        return Error{SystemError(path, "seek failed")};
      }
      offset = data_start;
      next_entry = 0;
      truncated = false;
    } else {
      // The first entry at or after stamp_ns is in the first chunk whose
      // largest stamp reaches it (stamps need not be monotonic).
      const auto it = std::find_if(chunks.begin(), chunks.end(),
                                   [&](const ChunkInfo& c) { return c.max_stamp_ns >= stamp_ns; });
      loaded = false;
      next_chunk = static_cast<std::size_t>(it - chunks.begin());
    }
    for (;;) {
      Result<std::optional<RecordedEntry>> next = Read();
      if (!next) return next.error();
      if (!next.value() || next.value()->receive_time_ns >= stamp_ns) {
        pending = std::move(next).value();
        return {};
      }
    }
  }
};

LogReader::LogReader(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
LogReader::LogReader(LogReader&&) noexcept = default;
LogReader& LogReader::operator=(LogReader&&) noexcept = default;
LogReader::~LogReader() = default;

Result<LogReader> LogReader::Open(const std::string& path) {
  std::FILE* file = std::fopen(path.c_str(), "rb");
  if (file == nullptr) return Error{SystemError(path, "cannot open")};
  auto r = std::make_unique<Impl>();
  r->path = path;
  r->file.reset(file);

  std::string prefix(kMagic.size() + 1, '\0');
  const std::size_t got = std::fread(prefix.data(), 1, prefix.size(), file);
  if (got < kMagic.size() || std::string_view(prefix).substr(0, kMagic.size()) != kMagic) {
    return Error{path + ": not a wellclear recording (the file does not start with \"" +
                 std::string(kMagic) + "\")"};
  }
  if (got < prefix.size()) return Error{path + ": truncated before the header"};
  r->version = static_cast<std::uint8_t>(prefix.back());
  if (r->version < kOldestFormatVersion || r->version > kFormatVersion) {
    return Error{path + ": recording format version " + std::to_string(r->version) +
                 ", this build reads versions " + std::to_string(kOldestFormatVersion) + " to " +
                 std::to_string(kFormatVersion)};
  }
  if (r->dctx == nullptr) return Error{path + ": cannot set up zstd decompression"};
  r->offset = prefix.size();

  std::string bytes;
  const Result<Frame> frame = r->ReadDelimited(bytes);
  if (!frame) return frame.error();
  pb::Header header;
  if (frame.value() != Frame::kWhole) return Error{path + ": truncated in the header"};
  if (!header.ParseFromString(bytes)) return Error{path + ": the header does not parse"};
  r->header = FromProto(header);
  if (r->header.format_version != r->version) {
    return Error{path + ": header says format version " + std::to_string(r->header.format_version) +
                 ", the prefix " + std::to_string(r->version)};
  }
  r->data_start = r->offset;
  if (r->version >= 2) {
    if (Result<void> indexed = r->BuildIndex(); !indexed) return indexed.error();
  }
  return LogReader(std::move(r));
}

Result<std::optional<RecordedEntry>> LogReader::Next() {
  Result<std::optional<RecordedEntry>> next = std::optional<RecordedEntry>();
  if (impl_->pending) {
    next = std::exchange(impl_->pending, std::nullopt);
  } else {
    next = impl_->Read();
  }
  if (next && next.value()) ++impl_->entries_read;
  return next;
}

Result<void> LogReader::Seek(StampNs stamp_ns) { return impl_->Seek(stamp_ns); }

const RecordingHeader& LogReader::header() const { return impl_->header; }
std::uint32_t LogReader::format_version() const { return impl_->version; }
const std::vector<ChunkInfo>& LogReader::chunks() const { return impl_->chunks; }
std::uint64_t LogReader::entries_read() const { return impl_->entries_read; }
bool LogReader::truncated() const { return impl_->truncated; }

std::string LogReader::Summary() const {
  const std::string n = std::to_string(impl_->entries_read) + " entries";
  return impl_->truncated ? "truncated after " + n : n;
}

}  // namespace wellclear::record
