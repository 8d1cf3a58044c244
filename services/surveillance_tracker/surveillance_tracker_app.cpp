#include "surveillance_tracker_app.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <functional>
#include <iterator>
#include <map>
#include <optional>
#include <set>
#include <unordered_map>
#include <utility>

#include "feed_sources.hpp"

#include "wellclear/bus/fields.hpp"
#include "wellclear/bus/sectored.hpp"
#include "wellclear/core/format.hpp"
#include "wellclear/service/runtime.hpp"
#include "wellclear/tracking/shard.hpp"
#include "wellclear/tracking/tracker.hpp"

namespace wellclear::surveillance {
namespace {

// A feed's counters as feed.<name>.<counter>.
void PublishFeedCounters(const FeedStatus& f, bus::StatusPublisher& status) {
  const std::string prefix = "feed." + f.name + ".";
  status.SetCounter(prefix + "connected", f.state == FeedState::kConnected ? 1 : 0);
  status.SetCounter(prefix + "connects", f.connects);
  status.SetCounter(prefix + "lines", f.sbs.lines);
  if (f.frames > 0) status.SetCounter(prefix + "frames", f.frames);
  status.SetCounter(prefix + "reports", f.sbs.reports + f.frame_reports);
  status.SetCounter(prefix + "plots", f.plots);
  status.SetCounter(prefix + "outside_layer", f.outside_layer);
  std::int64_t frame_refused = 0;
  for (const auto& [reason, n] : f.frame_refused) {
    frame_refused += n;
    status.SetCounter(prefix + "refused." + reason, n);
  }
  status.SetCounter(prefix + "refused",
                    f.sbs.rejected_total() + f.refused_whole + f.aircraft_refused + frame_refused);
  // aircraft.json entries by reason (a JSON feed has no SBS-1 lines).
  for (const auto& [reason, n] : f.aircraft_refused_by)
    status.SetCounter(prefix + "refused." + reason, n);
  status.SetCounter(prefix + "mlat", f.mlat);
  // aircraft.json: the schema as a counter of its own name, the unusable
  // fields by name.
  if (!f.json_schema.empty()) status.SetCounter(prefix + "schema." + f.json_schema, 1);
  for (const auto& [field, n] : f.unusable) status.SetCounter(prefix + "unusable." + field, n);
  for (const auto& [key, n] : f.counters) status.SetCounter(prefix + key, n);
  for (int r = 0; r < feeds::kSbsRejectCount; ++r) {
    if (const std::int64_t n = f.sbs.rejected[static_cast<std::size_t>(r)]; n > 0)
      status.SetCounter(
          prefix + "refused." + feeds::SbsRejectName(static_cast<feeds::SbsReject>(r)), n);
  }
}

// The fusion of system tracks: the tracker's gate and q, the radius of
// their source.
tracking::SystemTrackConfig SystemTrackOptions(const TrackerOptions& o) {
  tracking::SystemTrackConfig c;
  c.gate = o.tracker.gate;
  c.process_noise_q = o.tracker.process_noise_q;
  c.radius_m = o.tracker.default_radius.For(TrackSource::kSystem);
  return c;
}

// The tracker's status counters.
void PublishTrackerCounters(const tracking::TrackerCounters& n, bus::StatusPublisher& status) {
  status.SetCounter("scans", n.scans);
  status.SetCounter("plots_in", n.plots_in);
  status.SetCounter("plots_used", n.plots_used);
  status.SetCounter("plots_initiated", n.plots_initiated);
  status.SetCounter("plots_ambiguous", n.plots_ambiguous);
  status.SetCounter("plots_excluded", n.plots_excluded);
  status.SetCounter("plots_rejected", n.plots_rejected);
  status.SetCounter("tracks_initiated", n.tracks_initiated);
  status.SetCounter("tracks_confirmed", n.tracks_confirmed);
  status.SetCounter("tracks_deleted", n.tracks_deleted);
  status.SetCounter("vehicles_fused", n.vehicles_fused);
}

// The tracker's handlers: plots and vehicle reports in, one scan per tick,
// tracks out. The runtime owns the loop.
class TrackerLoop {
 public:
  TrackerLoop(const TrackerOptions& options, service::Runtime& runtime)
      : options_(options),
        runtime_(runtime),
        log_(runtime.log()),
        tracker_(options.tracker),
        system_tracks_(SystemTrackOptions(options)),
        plot_sensors_(options.plot_sensors.begin(), options.plot_sensors.end()) {
    if (options.shard && options.sectors) {
      shard_.emplace(options.sectors->grid(), *options.shard, options.tracker.track_id_prefix);
    }
    if (options.dds_plots) {
      runtime.Subscribe<Plot>(
          [this](const Plot& p) {
            if (!plot_sensors_.empty() && plot_sensors_.count(p.sensor_id) == 0) {
              ++plots_other_sensors_;
              return;
            }
            batch_.push_back(FromBusPlot(p));
          },
          options.publish_on_plot ? service::Wake::kOnData : service::Wake::kAtTick);
    }
    // With sectors: every cell's vehicles (to fuse them), each track into
    // the cells around it.
    runtime.KeepNewestStates(latest_, options.sectors.has_value());
    if (shard_) {
      // The other shards' tracks around the block: the border rule's.
      runtime.Subscribe<Track>(
          [this](const Track& t) { shard_->OnBusTrack(t); }, service::Wake::kAtTick, {},
          bus::InSectors(bus::TopicTraits<Track>::ReaderQos(), shard_->block().WithRing().Cells()));
    }
    track_writer_ = runtime.PublishAirspace<Track>(options.sectors, &Track::track_id);
  }

  // With publish_on_plot a feed thread that queued plots wakes the loop.
  void StartFeeds() {
    if (options_.feeds.empty()) return;
    const FeedOptions& f = options_.feeds;
    log_.info(
        "feeds: {} SBS-1, {} Beast, {} raw, {} GDL 90, {} ASTERIX, {} Remote ID, {} aircraft.json, "
        "{} capture; origin {}, {}, {} m; altitude layer {}",
        f.sbs.size(), f.beast.size(), f.raw.size(), f.gdl90.size(), f.asterix.size(),
        f.remote_id.size(), f.json.size(), f.capture.size(), f.origin.latitude_deg,
        f.origin.longitude_deg, f.origin.height_m,
        f.altitude_layer ? FormatNumber(f.altitude_layer->altitude_m) + " ± " +
                               FormatNumber(f.altitude_layer->band_m) + " m"
                         : std::string("off"));
    log_.info("altitudes: barometric through QNH {} hPa; geoid undulation {}", f.qnh_hpa,
              f.geoid_undulation_m ? FormatNumber(*f.geoid_undulation_m) + " m" : "unset (0 m)");
    // Feeds that carry geometric (ellipsoidal) heights beside barometric
    // ones: without N the two differ by the geoid undulation.
    if (!f.geoid_undulation_m && (!f.beast.empty() || !f.raw.empty() || !f.json.empty() ||
                                  !f.asterix.empty() || !f.remote_id.empty())) {
      log_.warn(
          "geoid_undulation_m unset: barometric altitudes (above mean sea level through QNH) and "
          "geometric heights (above the WGS-84 ellipsoid) both come from these feeds and differ "
          "by the geoid undulation at the origin (EGM96, up to ±100 m); set it");
    }
    std::function<void()> on_plots;
    if (options_.publish_on_plot) on_plots = [this] { runtime_.Notify(); };
    feeds_.emplace(f, runtime_.logger(), std::move(on_plots));
  }

  // A periodic tick ends the tracker's scan: the plots due are used, the
  // tracks managed (M of N, coasting, deletion) and every track published
  // that the plot arrivals since the last scan did not publish as it is now.
  // A tick for data (publish_on_plot) only uses the plots that came and
  // publishes the tracks they updated.
  void Tick(const service::Cycle& cycle) {
    now_ = cycle.now;
    if (shard_) shard_->Expire(now_);
    if (feeds_) {
      for (tracking::Plot& p : feeds_->TakePlots()) batch_.push_back(std::move(p));
      for (const tracking::SystemTrack& t : feeds_->TakeSystemTracks()) system_tracks_.Update(t);
    }
    IngestDue(cycle.now);
    const bool fusing_system_tracks =
        system_tracks_.size() > 0 || system_tracks_.counters().updates > 0;
    if (cycle.data_woke) {
      if (fusing_system_tracks) return;  // published fused, at the scan
      for (const tracking::Track& t : tracker_.Updated()) {
        if (PublishTrack(t)) published_since_scan_[t.track_id] = t.status;
      }
      return;
    }
    tracker_.EndScan(cycle.now);
    FuseVehicles(cycle.now);
    if (fusing_system_tracks) {
      for (const tracking::Track& t : system_tracks_.Fuse(tracker_.Tracks(), cycle.now))
        PublishTrack(t);
    } else {
      for (const tracking::Track& t : tracker_.Tracks()) {
        const auto it = published_since_scan_.find(t.track_id);
        const bool current = it != published_since_scan_.end() && it->second == t.status &&
                             t.source != TrackSource::kFused;
        if (!current) PublishTrack(t);
      }
    }
    published_since_scan_.clear();
  }

  // The plots of batch_ that are due (not held by the reorder window) into
  // the tracker.
  void IngestDue(StampNs now) {
    std::stable_sort(
        batch_.begin(), batch_.end(),
        [](const tracking::Plot& a, const tracking::Plot& b) { return a.stamp_ns < b.stamp_ns; });
    // Plots newer than now − reorder_window wait for a later cycle, so that
    // a slower sensor's older plots can still come before them.
    const StampNs hold_after = now - SecondsToNs(options_.reorder_window_s);
    const auto held =
        options_.reorder_window_s > 0.0
            ? std::find_if(batch_.begin(), batch_.end(),
                           [&](const tracking::Plot& p) { return p.stamp_ns > hold_after; })
            : batch_.end();
    std::vector<tracking::Plot> later(std::make_move_iterator(held),
                                      std::make_move_iterator(batch_.end()));
    batch_.erase(held, batch_.end());
    for (const Error& e : tracker_.Ingest(batch_)) {
      // A misordered feed repeats itself.
      if (ShouldLog(++plots_rejected_logged_)) log_.warn("plot rejected: {}", e.message);
    }
    batch_ = std::move(later);
  }

  void FillStatus(bus::StatusPublisher& status) const {
    std::string unhealthy;
    if (feeds_) {
      for (const FeedStatus& f : feeds_->Status()) {
        PublishFeedCounters(f, status);
        if (!f.healthy()) {
          unhealthy += (unhealthy.empty() ? "feed " : "; feed ") + f.name + " " +
                       FeedStateName(f.state) + (f.detail.empty() ? "" : ": " + f.detail);
        }
      }
    }
    status.SetState(unhealthy.empty() ? ServiceState::kRunning : ServiceState::kDegraded,
                    unhealthy);
    PublishTrackerCounters(tracker_.counters(), status);
    status.SetCounter("tracks_live", static_cast<std::int64_t>(tracker_.Tracks().size()));
    status.SetCounter("tracks_on_bus", static_cast<std::int64_t>(published_.size()));
    status.SetCounter("vehicles_reporting", static_cast<std::int64_t>(reports_.size()));
    if (!plot_sensors_.empty()) status.SetCounter("plots_other_sensors", plots_other_sensors_);
    if (shard_) {
      status.SetCounter("tracks_yielded", tracks_yielded_);
      status.SetCounter("peer_tracks", static_cast<std::int64_t>(shard_->peers()));
    }
    if (system_tracks_.counters().updates > 0) {
      const tracking::SystemTrackCounters& c = system_tracks_.counters();
      status.SetCounter("system_tracks.live", static_cast<std::int64_t>(system_tracks_.size()));
      status.SetCounter("system_tracks.fused_by_identity", c.fused_by_identity);
      status.SetCounter("system_tracks.fused_by_gate", c.fused_by_gate);
      status.SetCounter("system_tracks.published_alone", c.published_alone);
      status.SetCounter("system_tracks.ended", c.ended);
      status.SetCounter("system_tracks.expired", c.expired);
      status.SetCounter("system_tracks.rejected", c.rejected);
    }
  }

  // Disposes every track on the bus.
  void Stop() {
    log_.info("shutting down: dispose {} track(s) ({} track samples published)", published_.size(),
              tracks_published_);
    for (const std::string& id : published_) {
      Track t;
      t.track_id = id;
      if (auto d = track_writer_.Dispose(t); !d) log_.warn("{}", d.error().message);
    }
  }

 private:
  void FuseVehicles(StampNs now) {
    reports_.clear();
    std::erase_if(latest_, [&](const auto& kv) {
      return NsToSeconds(now - kv.second.stamp_ns) > options_.vehicle_report_max_age_s;
    });
    for (const auto& [id, v] : latest_)
      reports_.push_back({id, v.stamp_ns, v.position, v.velocity});
    if (const int fused = tracker_.FuseCooperative(reports_); fused > 0)
      log_.debug("{} track(s) fused with a cooperative vehicle", fused);
  }

  // Returns whether it wrote the track.
  bool PublishTrack(const tracking::Track& t) {
    const bool on_bus = published_.count(t.track_id) != 0;
    if (t.status == TrackStatus::kTentative && !options_.publish_tentative) return false;
    if (t.status == TrackStatus::kDeleted && !on_bus) return false;  // never shown
    Track out = ToBusTrack(t);
    if (out.status != TrackStatus::kDeleted && shard_ && !shard_->Publishes(t, now_)) {
      if (!on_bus) return false;
      // The border rule (tracking/shard.hpp): deleted on the bus, the
      // neighbour shard's track of it goes on; published again should it
      // come back.
      out.status = TrackStatus::kDeleted;
      ++tracks_yielded_;
    }
    if (auto w = track_writer_.Write(out, out.position); !w) log_.warn("{}", w.error().message);
    ++tracks_published_;
    if (out.status == TrackStatus::kDeleted) {
      if (auto d = track_writer_.Dispose(out); !d) log_.warn("{}", d.error().message);
      published_.erase(t.track_id);
    } else if (!on_bus) {
      published_.insert(t.track_id);
      log_.debug("track {} published ({}, {})", t.track_id, bus::EnumName(t.source),
                 bus::EnumName(t.status));
    }
    return true;
  }

  const TrackerOptions& options_;
  const service::Runtime& runtime_;
  spdlog::logger& log_;
  tracking::Tracker tracker_;
  tracking::SystemTrackFusion system_tracks_;  // ASTERIX CAT062 tracks, fused when published
  std::optional<FeedSources> feeds_;
  bus::AirspaceWriter<Track> track_writer_;
  std::vector<tracking::Plot> batch_;
  std::map<std::string, VehicleState> latest_;  // per vehicle
  std::vector<tracking::VehicleReport> reports_;
  std::set<std::string> published_;  // live tracks on the bus
  // Tracks published for plot arrivals since the last scan, with the status
  // they were published with: the scan need not publish them again.
  std::unordered_map<std::string, TrackStatus> published_since_scan_;
  std::int64_t plots_rejected_logged_ = 0;
  std::int64_t tracks_published_ = 0;
  std::set<std::string> plot_sensors_;         // empty: every sensor's plots
  std::optional<tracking::TrackShard> shard_;  // set for a shard (--sectors)
  StampNs now_ = 0;
  std::int64_t plots_other_sensors_ = 0;
  std::int64_t tracks_yielded_ = 0;
};

}  // namespace

SurveillanceTrackerApp::SurveillanceTrackerApp(TrackerOptions options,
                                               std::shared_ptr<spdlog::logger> logger)
    : options_(std::move(options)), log_(std::move(logger)) {}

int SurveillanceTrackerApp::Run() {
  service::Runtime runtime(options_.domain_id, options_.service_id, service_kind::kTracker, log_);
  TrackerLoop loop(options_, runtime);
  const tracking::TrackerConfig& c = options_.tracker;
  log_->info("tracker {}: {} Hz, q {} m²/s³, gate {}, confirm {} of {}, coast {} s{}{}",
             options_.service_id, options_.publish_rate_hz, c.process_noise_q, c.gate,
             c.confirm_hits, c.confirm_window, c.coast_time_s,
             options_.publish_tentative ? ", tentative tracks published" : "",
             options_.publish_on_plot ? ", plots used and tracks published as they arrive" : "");
  if (options_.shard) {
    const SectorBlock& b = *options_.shard;
    log_->info("shard: publishes the tracks in cells {}..{} x {}..{} of {} m, ids {}<n>", b.low.i,
               b.high.i, b.low.j, b.high.j, options_.sectors->side_m, c.track_id_prefix);
  }
  if (!options_.plot_sensors.empty()) {
    std::string names;
    for (const std::string& n : options_.plot_sensors) names += (names.empty() ? "" : ", ") + n;
    log_->info("plots of {} only", names);
  }
  loop.StartFeeds();

  service::LoopHandlers handlers =
      service::HandlersOf(loop, service::PeriodNs(options_.publish_rate_hz));
  handlers.receive_in_listener = options_.receive_in_listener;
  runtime.Run(handlers);
  return 0;
}

}  // namespace wellclear::surveillance
