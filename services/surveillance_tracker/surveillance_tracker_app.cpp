#include "surveillance_tracker_app.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <optional>
#include <set>
#include <utility>

#include "feed_sources.hpp"

#include "wellclear/bus/fields.hpp"
#include "wellclear/bus/participant.hpp"
#include "wellclear/bus/reader.hpp"
#include "wellclear/bus/status.hpp"
#include "wellclear/bus/waitset.hpp"
#include "wellclear/bus/writer.hpp"
#include "wellclear/core/format.hpp"
#include "wellclear/tracking/tracker.hpp"

namespace wellclear::surveillance {
namespace {

// A feed's counters as feed.<name>.<counter>.
void PublishFeedCounters(const FeedStatus& f, bus::StatusPublisher& status) {
  const std::string prefix = "feed." + f.name + ".";
  status.SetCounter(prefix + "connected", f.state == FeedState::kConnected ? 1 : 0);
  status.SetCounter(prefix + "connects", f.connects);
  status.SetCounter(prefix + "lines", f.sbs.lines);
  status.SetCounter(prefix + "reports", f.sbs.reports);
  status.SetCounter(prefix + "plots", f.plots);
  status.SetCounter(prefix + "outside_layer", f.outside_layer);
  status.SetCounter(prefix + "refused",
                    f.sbs.rejected_total() + f.refused_whole + f.aircraft_refused);
  for (int r = 0; r < feeds::kSbsRejectCount; ++r) {
    if (const std::int64_t n = f.sbs.rejected[static_cast<std::size_t>(r)]; n > 0)
      status.SetCounter(
          prefix + "refused." + feeds::SbsRejectName(static_cast<feeds::SbsReject>(r)), n);
  }
}

}  // namespace

SurveillanceTrackerApp::SurveillanceTrackerApp(TrackerOptions options,
                                               std::shared_ptr<spdlog::logger> logger)
    : options_(std::move(options)), log_(std::move(logger)) {}

int SurveillanceTrackerApp::Run() {
  bus::Participant participant(static_cast<dds_domainid_t>(options_.domain_id));
  const bus::ReaderOptions reader_options{log_};
  std::optional<bus::Reader<Plot>> plots;
  if (options_.dds_plots)
    plots.emplace(participant, bus::TopicTraits<Plot>::ReaderQos(), reader_options);
  bus::Reader<VehicleState> vehicles(participant, bus::TopicTraits<VehicleState>::ReaderQos(),
                                     reader_options);
  bus::Writer<Track> track_writer(participant);
  bus::StatusPublisher status(participant, options_.service_id, kTrackerKind);
  if (plots) status.Watch(*plots);
  status.Watch(vehicles);
  status.Watch(track_writer);
  bus::WaitSet waitset(participant);
  bus::ShutdownSignals signals(waitset);
  if (options_.publish_on_plot) waitset.Attach(plots->condition());

  tracking::Tracker tracker(options_.tracker);
  const tracking::TrackerConfig& c = options_.tracker;
  log_->info("tracker {}: {} Hz, q {} m²/s³, gate {}, confirm {} of {}, coast {} s{}{}",
             options_.service_id, options_.publish_rate_hz, c.process_noise_q, c.gate,
             c.confirm_hits, c.confirm_window, c.coast_time_s,
             options_.publish_tentative ? ", tentative tracks published" : "",
             options_.publish_on_plot ? ", a cycle on each plot arrival too" : "");

  std::optional<FeedSources> feeds;
  if (!options_.feeds.empty()) {
    const FeedOptions& f = options_.feeds;
    log_->info(
        "feeds: {} SBS-1, {} aircraft.json, {} capture; origin {}, {}, {} m; altitude layer {}",
        f.sbs.size(), f.json.size(), f.capture.size(), f.origin.latitude_deg,
        f.origin.longitude_deg, f.origin.height_m,
        f.altitude_layer ? FormatNumber(f.altitude_layer->altitude_m) + " ± " +
                               FormatNumber(f.altitude_layer->band_m) + " m"
                         : std::string("off"));
    feeds.emplace(f, log_);
  }

  const auto period = static_cast<std::int64_t>(std::llround(1e9 / options_.publish_rate_hz));
  const std::int64_t status_period = 250'000'000;  // 4 Hz
  std::int64_t next_cycle = MonotonicNowNs();
  std::int64_t next_status = next_cycle;
  std::vector<tracking::Plot> batch;
  std::map<std::string, VehicleState> latest;  // per vehicle
  std::vector<tracking::VehicleReport> reports;
  std::set<std::string> published;  // live tracks on the bus
  std::int64_t plots_rejected_logged = 0, tracks_published = 0;

  while (!bus::ShutdownSignals::requested()) {
    const std::int64_t wait_ns = next_cycle - MonotonicNowNs();
    bool plots_arrived = false;  // a cycle before it is due (publish_on_plot)
    if (wait_ns > 0) {
      const Result<int> woke = waitset.Wait(std::chrono::nanoseconds(wait_ns));
      if (!woke) log_->warn("{}", woke.error().message);
      if (waitset.triggered()) break;
      plots_arrived = woke && woke.value() > 0;
    }
    const StampNs now = WallClockNowNs();
    batch.clear();
    if (plots)
      bus::TakeAllOrWarn(*plots, *log_, [&](Plot&& p) { batch.push_back(FromBusPlot(p)); });
    if (feeds) {
      for (tracking::Plot& p : feeds->TakePlots()) batch.push_back(std::move(p));
    }
    bus::TakeAllOrWarn(vehicles, *log_, [&](VehicleState&& v) {
      auto it = latest.find(v.vehicle_id);
      if (it == latest.end() || v.stamp_ns >= it->second.stamp_ns)
        latest[v.vehicle_id] = std::move(v);
    });
    std::stable_sort(
        batch.begin(), batch.end(),
        [](const tracking::Plot& a, const tracking::Plot& b) { return a.stamp_ns < b.stamp_ns; });
    const std::vector<Error> rejected = tracker.Update(batch, now);
    for (const Error& e : rejected) {
      // A misordered feed repeats itself.
      if (ShouldLog(++plots_rejected_logged)) log_->warn("plot rejected: {}", e.message);
    }

    reports.clear();
    std::erase_if(latest, [&](const auto& kv) {
      return NsToSeconds(now - kv.second.stamp_ns) > options_.vehicle_report_max_age_s;
    });
    for (const auto& [id, v] : latest) {
      reports.push_back({id, v.stamp_ns, v.position, v.velocity});
    }
    if (const int fused = tracker.FuseCooperative(reports); fused > 0)
      log_->debug("{} track(s) fused with a cooperative vehicle", fused);

    for (const tracking::Track& t : tracker.Tracks()) {
      const bool on_bus = published.count(t.track_id) != 0;
      if (t.status == TrackStatus::kTentative && !options_.publish_tentative) continue;
      if (t.status == TrackStatus::kDeleted && !on_bus) continue;  // never shown
      const Track out = ToBusTrack(t);
      if (auto w = track_writer.Write(out); !w) log_->warn("{}", w.error().message);
      ++tracks_published;
      if (t.status == TrackStatus::kDeleted) {
        if (auto d = track_writer.Dispose(out); !d) log_->warn("{}", d.error().message);
        published.erase(t.track_id);
      } else if (!on_bus) {
        published.insert(t.track_id);
        log_->debug("track {} published ({}, {})", t.track_id, bus::EnumName(t.source),
                    bus::EnumName(t.status));
      }
    }

    const std::int64_t mono = MonotonicNowNs();
    if (mono >= next_status) {
      const tracking::TrackerCounters& n = tracker.counters();
      std::string unhealthy;
      if (feeds) {
        for (const FeedStatus& f : feeds->Status()) {
          PublishFeedCounters(f, status);
          if (!f.healthy()) {
            unhealthy += (unhealthy.empty() ? "feed " : "; feed ") + f.name + " " +
                         FeedStateName(f.state) + (f.detail.empty() ? "" : ": " + f.detail);
          }
        }
      }
      status.SetState(unhealthy.empty() ? ServiceState::kRunning : ServiceState::kDegraded,
                      unhealthy);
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
      status.SetCounter("tracks_live", static_cast<std::int64_t>(tracker.Tracks().size()));
      status.SetCounter("tracks_on_bus", static_cast<std::int64_t>(published.size()));
      status.SetCounter("vehicles_reporting", static_cast<std::int64_t>(reports.size()));
      if (auto w = status.Publish(now); !w) log_->warn("{}", w.error().message);
      next_status = mono + status_period;
    }
    if (!plots_arrived) {
      next_cycle += period;
      if (next_cycle < mono - period) next_cycle = mono;  // overran: do not burst
    }
  }

  log_->info("shutting down: dispose {} track(s) ({} track samples published)", published.size(),
             tracks_published);
  for (const std::string& id : published) {
    Track t;
    t.track_id = id;
    if (auto d = track_writer.Dispose(t); !d) log_->warn("{}", d.error().message);
  }
  status.SetState(ServiceState::kStopping);
  (void)status.Publish();
  return 0;
}

}  // namespace wellclear::surveillance
