#pragma once

// wellclear-record: subscribes to the chosen wellclear topics and appends
// every valid sample, with its receive time, to a recording
// (libs/record/include/wellclear/record/log_file.hpp), flushed (a chunk
// closed) every flush_interval so that a killed recorder leaves a file
// readable up to its last whole chunk.

#include <spdlog/logger.h>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "wellclear/core/result.hpp"
#include "wellclear/record/entry.hpp"
#include "wellclear/record/log_file.hpp"

namespace wellclear::recorder {

struct RecordOptions {
  std::string out;                               ///< file to create (truncated if it exists)
  std::vector<std::string> topics;               ///< short names; empty = all seven
  double duration_s = 0.0;                       ///< stop after this long; 0 = at SIGINT/SIGTERM
  std::int64_t domain = -1;                      ///< DDS domain id; -1 = Cyclone's default
  std::optional<record::GeodeticOrigin> origin;  ///< written into the header
  std::string description;                       ///< header free text (host, command line)
  /// Buffered entries reach the file (as a chunk) this often: what a kill
  /// loses at most. Shorter chunks compress less (docs/record-replay.md).
  double flush_interval_s = 0.2;
  double progress_interval_s = 5.0;  ///< a progress line this often
  bool every_sector = false;         ///< also the airspace sectors' partitions (docs/sectors.md)
  int compression_level = record::kDefaultCompressionLevel;  ///< zstd's, 1..19
};

/// Records until the duration is over or SIGINT/SIGTERM; then flushes,
/// closes the file, logs a summary and returns 0. A file that cannot be
/// created or written is an Error (the caller prints it, exit 1); DDS
/// failures throw bus::DdsError.
Result<void> RunRecord(const RecordOptions& options, spdlog::logger& log);

}  // namespace wellclear::recorder
