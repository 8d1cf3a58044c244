#pragma once

// wellclear-replay: republishes a recording on the bus with its original
// inter-arrival timing scaled by a rate, or prints it as JSON lines.

#include <spdlog/logger.h>

#include <cstdint>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include "wellclear/core/result.hpp"
#include "wellclear/core/sectors.hpp"

namespace wellclear::recorder {

struct ReplayOptions {
  std::string file;
  std::vector<std::string> topics;  ///< short names; empty = all seven
  double rate = 1.0;                ///< 2 = twice as fast
  bool loop = false;                ///< start again at the end, until SIGINT/SIGTERM
  bool restamp = false;             ///< shift stamps to the replay's wall clock
  double wait_match_s = 2.0;        ///< wait this long for a reader of every replayed topic
  std::int64_t domain = -1;         ///< DDS domain id; -1 = Cyclone's default
  double progress_interval_s = 5.0;
  /// Airspace sectors (`--sectors SIDE`, `--sector-reach M`): tracks and
  /// vehicle states into the cells within reach of their positions (as a
  /// sectored tracker and agents write them), not the default partition.
  std::optional<SectorSettings> sectors;
};

/// Prints each entry of the selected topics as one JSON line on `out`:
/// {"topic": ..., "receive_time_ns": ..., "sample": {fields as
/// `wellclear-topic echo` prints them}}. No DDS. A truncated file prints
/// up to its last whole entry and says so through `log`; a file that is not
/// a recording, or is damaged, is an Error.
Result<void> PrintRecording(const ReplayOptions& options, std::ostream& out, spdlog::logger& log);

/// Prints what the recording `options.file` holds, without DDS: its format
/// version and header, the entries per topic (all seven, 0 for a topic it
/// does not hold), the time span of their receive times, its chunks and
/// bytes (compressed and not), and whether it was cut short. Reads every
/// entry, so a damaged file is an Error, as for a replay.
Result<void> PrintInfo(const ReplayOptions& options, std::ostream& out);

/// Publishes the entries of the selected topics on their topics (writers
/// with each topic's QoS), entry i at (receive_time_i − receive_time_0) / rate
/// after the start, stamps as recorded unless `restamp`: then each sample's
/// stamps move by (now − its receive time), so it looks as fresh as it was
/// when recorded. Reads the file once first, so a damaged file fails before
/// anything is published. Returns at the end (or at SIGINT/SIGTERM), after
/// reliable readers acknowledged; DDS failures throw bus::DdsError.
Result<void> RunReplay(const ReplayOptions& options, spdlog::logger& log);

}  // namespace wellclear::recorder
