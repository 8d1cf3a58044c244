#pragma once

// The tracker's surveillance feeds besides DDS plots: SBS-1 over TCP
// (dump1090/readsb port 30003), Beast binary (30005) and raw AVR (30002)
// decoded here, aircraft.json over HTTP or from a file, and SBS-1 captures
// played back. Each feed runs on its own thread; its aircraft
// reports become identified plots (external_id = ICAO address, callsign,
// altitude) in the local frame, which the tracker's cycle takes with
// FeedSources::TakePlots. A bad line or document is counted by reason and
// logged rate-limited; the feed goes on. A TCP feed reconnects with capped
// exponential backoff; every feed's state is in FeedSources::Status.

#include <spdlog/logger.h>

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "feed_options.hpp"

#include "wellclear/feeds/sbs.hpp"
#include "wellclear/tracking/system_tracks.hpp"
#include "wellclear/tracking/types.hpp"

namespace wellclear::surveillance {

enum class FeedState { kConnecting, kConnected, kDisconnected, kFinished, kFailed };
const char* FeedStateName(FeedState state);  ///< "CONNECTED", ...

/// What one feed has done so far.
struct FeedStatus {
  std::string name;
  FeedState state = FeedState::kConnecting;
  std::string detail;                                 ///< the last error, the next retry
  feeds::SbsCounters sbs;                             ///< lines and refusals (SBS-1 and captures)
  std::int64_t frames = 0;                            ///< Mode S (Beast, raw) or GDL 90 frames
  std::int64_t frame_reports = 0;                     ///< positions those gave
  std::map<std::string, std::int64_t> frame_refused;  ///< Mode S and framing refusals by reason
  std::int64_t connects = 0;       ///< connections made (TCP) or polls answered (HTTP)
  std::int64_t refused_whole = 0;  ///< aircraft.json documents or capture lines (bad time) refused
  std::int64_t aircraft_refused = 0;  ///< aircraft entries refused inside documents
  std::map<std::string, std::int64_t> aircraft_refused_by;  ///< the same, by SbsReject name
  std::int64_t mlat = 0;           ///< reports whose position is a multilateration result
  std::int64_t plots = 0;          ///< plots handed to the tracker
  std::int64_t outside_layer = 0;  ///< reports dropped by the altitude layer
  std::string json_schema;         ///< aircraft.json: the schema of the last document
  std::map<std::string, std::int64_t> unusable;  ///< aircraft.json: unusable fields by name
  /// What else a feed counts, published as feed.NAME.KEY (ASTERIX: per
  /// sensor, unknown sources; Remote ID: drones).
  std::map<std::string, std::int64_t> counters;
  /// Whether the feed is doing its job (a capture that finished is).
  [[nodiscard]] bool healthy() const {
    return state == FeedState::kConnected || state == FeedState::kFinished;
  }
};

/// Rate limit for logging repeated problems: the first ten, then one in a
/// hundred (`count` counts from 1).
inline bool ShouldLog(std::int64_t count) { return count <= 10 || count % 100 == 0; }

struct FeedSourcesState;  // feed_sources.cpp

/// Every configured feed, each on its own thread from construction until
/// destruction (which stops and joins them within about 0.2 s).
class FeedSources {
 public:
  /// `on_plots`, when given, is called (on a feed's thread, no lock held)
  /// after a feed queued plots or system tracks.
  FeedSources(const FeedOptions& options, std::shared_ptr<spdlog::logger> logger,
              std::function<void()> on_plots = {});
  ~FeedSources();
  FeedSources(const FeedSources&) = delete;
  FeedSources& operator=(const FeedSources&) = delete;

  /// The plots that arrived since the last call, in arrival order.
  std::vector<tracking::Plot> TakePlots();
  /// The system tracks (ASTERIX CAT062) that arrived since the last call.
  std::vector<tracking::SystemTrack> TakeSystemTracks();
  /// One entry per feed, in configuration order.
  [[nodiscard]] std::vector<FeedStatus> Status() const;

 private:
  std::shared_ptr<FeedSourcesState> shared_;
};

}  // namespace wellclear::surveillance
