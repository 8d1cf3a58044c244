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
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "wellclear/feeds/sbs.hpp"
#include "wellclear/geo/local_frame.hpp"
#include "wellclear/tracking/types.hpp"

namespace wellclear::surveillance {

struct SbsFeedOptions {
  std::string name;
  std::string host;
  std::uint16_t port = 30003;
  double reconnect_initial_s = 0.5;
  double reconnect_max_s = 10.0;
};

struct Gdl90FeedOptions {
  std::string name;
  std::string host = "127.0.0.1";
  std::uint16_t port = 4000;
};

struct JsonFeedOptions {
  std::string name;
  std::string url;   ///< http://HOST[:PORT]/PATH, or empty with `file`
  std::string file;  ///< resolved path of a file the decoder writes
  double period_s = 1.0;
};

struct CaptureFeedOptions {
  std::string name;
  std::string file;  ///< resolved path
  double speed = 1.0;
  bool loop = false;
};

/// Keeps reports within `band_m` of `altitude_m` (m above the origin), and
/// those of unknown altitude unless `drop_unknown_altitude`.
struct AltitudeLayer {
  double altitude_m = 0.0;
  double band_m = 0.0;
  bool drop_unknown_altitude = false;
};

struct FeedOptions {
  geo::Geodetic origin;
  std::vector<SbsFeedOptions> sbs;
  std::vector<SbsFeedOptions> beast;    ///< Beast binary over TCP (30005)
  std::vector<SbsFeedOptions> raw;      ///< AVR raw text over TCP (30002)
  std::vector<Gdl90FeedOptions> gdl90;  ///< GDL 90 over UDP (4000)
  /// The receiver's position for Mode S local decoding; default the origin.
  std::optional<geo::Geodetic> receiver;
  std::vector<JsonFeedOptions> json;
  std::vector<CaptureFeedOptions> capture;
  std::optional<AltitudeLayer> altitude_layer;
  double position_sigma_m = 10.0;   ///< σ per axis of a feed position
  double velocity_sigma_mps = 2.0;  ///< σ per axis of a feed's ground velocity
  [[nodiscard]] bool empty() const {
    return sbs.empty() && json.empty() && capture.empty() && beast.empty() && raw.empty() &&
           gdl90.empty();
  }
};

/// A report → an identified plot in the local frame, or nothing when its
/// altitude is outside the layer. Altitudes: feet of the feed → metres above
/// the origin's height (barometric altitude taken as height, DESIGN.md §2).
/// A ground speed and track received within 2 s of the position become the
/// plot's velocity (east = v sin χ, north = v cos χ).
class ReportToPlot {
 public:
  explicit ReportToPlot(const FeedOptions& options);
  [[nodiscard]] std::optional<tracking::Plot> operator()(const feeds::AircraftReport& report,
                                                         const std::string& sensor_id) const;

 private:
  geo::LocalFrame frame_;
  std::optional<AltitudeLayer> layer_;
  double sigma_m_;
  double velocity_sigma_mps_;
};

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
  std::int64_t aircraft_refused = 0;             ///< aircraft entries refused inside documents
  std::int64_t plots = 0;                        ///< plots handed to the tracker
  std::int64_t outside_layer = 0;                ///< reports dropped by the altitude layer
  std::string json_schema;                       ///< aircraft.json: the schema of the last document
  std::map<std::string, std::int64_t> unusable;  ///< aircraft.json: unusable fields by name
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
  FeedSources(const FeedOptions& options, std::shared_ptr<spdlog::logger> logger);
  ~FeedSources();
  FeedSources(const FeedSources&) = delete;
  FeedSources& operator=(const FeedSources&) = delete;

  /// The plots that arrived since the last call, in arrival order.
  std::vector<tracking::Plot> TakePlots();
  /// One entry per feed, in configuration order.
  [[nodiscard]] std::vector<FeedStatus> Status() const;

 private:
  std::shared_ptr<FeedSourcesState> shared_;
};

}  // namespace wellclear::surveillance
