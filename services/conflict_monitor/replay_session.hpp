#pragma once

// wellclear-monitor --replay FILE: a recording served through the live
// dashboard, with a timeline. The session keeps a replay clock (position in
// the recording's time, speed 0.25×–20×, playing or paused), feeds the
// recorded samples up to it into a monitor::Monitor evaluated every cycle
// of recording time, and publishes the snapshot to the DashboardState the
// dashboard serves — with the ConflictAlerts as they were recorded, or as
// the monitor's current configuration recomputes them from the recorded
// states (to try a new profile on old traffic). No DDS.
//
// Seeking uses the recording's time index (record::LogReader::Seek): it
// reads from a warm-up before the instant (staleness + hysteresis hold +
// 1 s, so objects, alerts and their hysteresis are there) up to it.

#include <spdlog/logger.h>

#include <cstdint>
#include <deque>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "dashboard_state.hpp"
#include "monitor_config.hpp"
#include "snapshot.hpp"

#include "wellclear/core/result.hpp"
#include "wellclear/monitor/monitor.hpp"
#include "wellclear/record/log_file.hpp"
#include "wellclear/web/http_server.hpp"

namespace wellclear::conflict_monitor {

inline constexpr double kReplayMinSpeed = 0.25;
inline constexpr double kReplayMaxSpeed = 20.0;

/// Where the replay is.
struct ReplayState {
  std::string path;
  StampNs start_ns = 0;  ///< the first entry's receive time
  StampNs end_ns = 0;    ///< the last one's
  StampNs position_ns = 0;
  double speed = 1.0;
  bool playing = true;
  bool recomputed = false;  ///< alerts recomputed by this monitor, not as recorded
  std::uint64_t entries = 0;
  double last_seek_s = 0.0;  ///< how long the last seek took
};

/// The JSON of a ReplayState (in /api/replay and the snapshot's "replay").
nlohmann::ordered_json ReplayStateJson(const ReplayState& state);

/// A control of POST /api/replay: any of play (0|1), speed
/// (kReplayMinSpeed..kReplayMaxSpeed), seek (ns of recording time, clamped
/// to the recording), alerts (recorded|recomputed). Anything else, a
/// repeated or malformed one is an Error naming it.
struct ReplayControl {
  std::optional<bool> play;
  std::optional<double> speed;
  std::optional<StampNs> seek_ns;
  std::optional<bool> recomputed;
};
Result<ReplayControl> ParseReplayControl(const web::QueryParams& params);

class ReplaySession {
 public:
  /// Opens and indexes the recording (a scan for its span and missions).
  static Result<std::unique_ptr<ReplaySession>> Open(const MonitorOptions& options,
                                                     const std::string& path, spdlog::logger& log);

  /// Applies a control (HTTP threads); the state after it.
  Result<ReplayState> Apply(const ReplayControl& control);
  [[nodiscard]] ReplayState state() const;

  /// Advances the clock by `elapsed_ns` of wall time × speed, feeds and
  /// evaluates up to it, and publishes the snapshot to `dashboard`.
  Result<void> Tick(std::int64_t elapsed_ns, DashboardState& dashboard);

 private:
  ReplaySession(const MonitorOptions& options, record::LogReader reader, spdlog::logger& log);
  Result<void> SeekLocked(StampNs t);
  /// Reads and applies every entry up to `t`, evaluating the monitor every
  /// cycle of recording time on the way.
  Result<void> AdvanceTo(StampNs t);
  void ApplyEntry(record::RecordedEntry& entry);
  void OnRecordedAlert(const ConflictAlert& alert);
  [[nodiscard]] std::string SnapshotText();

  const MonitorOptions& options_;
  spdlog::logger& log_;
  mutable std::mutex mutex_;
  record::LogReader reader_;
  std::optional<record::RecordedEntry> pending_;  ///< read, not yet due
  bool at_end_ = false;
  ReplayState state_;
  StampNs evaluated_ns_ = 0;  ///< recording time of the last evaluation
  std::int64_t cycle_ns_;
  std::optional<monitor::Monitor> monitor_;
  monitor::CycleReport report_;
  std::vector<std::pair<StampNs, Mission>> mission_index_;  ///< every Mission, by receive time
  std::map<std::string, Mission> missions_;
  /// The alerts as recorded: the samples of each pair between its first
  /// non-CLEAR sample and its CLEAR, as an encounter.
  std::map<PairKey, monitor::Encounter> recorded_;
  std::deque<monitor::Encounter> recorded_recent_;  ///< newest first
  std::deque<monitor::Encounter> recomputed_recent_;
  std::map<std::string, std::pair<Peer, StampNs>> peers_;
};

}  // namespace wellclear::conflict_monitor
