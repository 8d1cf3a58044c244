#include "wellclear/sim/tracked_sensor.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "wellclear/core/format.hpp"

namespace wellclear::sim {
namespace {

// Far beyond any encounter (they span a few km): the radar covers everything.
constexpr double kUnlimitedRangeM = 1.0e12;

RadarParams RadarParamsOf(const TrackedSensorSettings& s) {
  auto require = [](bool ok, const char* field, double value, const char* why) {
    if (!ok) {
      throw std::invalid_argument(std::string("TrackedSensor: ") + field + " = " +
                                  FormatNumber(value) + ": " + why);
    }
  };
  require(std::isfinite(s.period_s) && s.period_s > 0.0, "period_s", s.period_s, "must be > 0");
  require(std::isfinite(s.sigma_m) && s.sigma_m > 0.0, "sigma_m", s.sigma_m, "must be > 0");
  require(s.detection_probability >= 0.0 && s.detection_probability <= 1.0, "detection_probability",
          s.detection_probability, "must be in [0, 1]");
  require(std::isfinite(s.latency_s) && s.latency_s >= 0.0, "latency_s", s.latency_s,
          "must be >= 0");
  RadarParams p;
  p.sensor_id = "radar";
  p.site_position = Vec2::Zero();
  p.range_m = kUnlimitedRangeM;
  p.update_period_s = s.period_s;
  p.position_sigma_m = s.sigma_m;
  p.detection_probability = s.detection_probability;
  p.false_plots_per_scan = 0.0;
  p.latency_s = s.latency_s;
  return p;
}

}  // namespace

TrackedSensor::TrackedSensor(const TrackedSensorSettings& settings, std::uint64_t seed)
    : settings_(settings),
      radar_(RadarParamsOf(settings), seed),
      tracker_(settings.tracker),
      latency_ns_(SecondsToNs(settings.latency_s)) {}

std::span<const SensedObstacle> TrackedSensor::Observe(
    double t_s, std::span<const avoidance::MovingObstacle> truth) {
  if (!(std::isfinite(t_s) && t_s >= 0.0)) {
    throw std::invalid_argument("TrackedSensor::Observe: t = " + FormatNumber(t_s) +
                                " s: must be finite and >= 0");
  }
  const StampNs now_ns = SecondsToNs(t_s);
  if (now_ns < last_t_ns_) {
    throw std::invalid_argument("TrackedSensor::Observe: t = " + FormatNumber(t_s) +
                                " s is before the last call's " +
                                FormatNumber(NsToSeconds(last_t_ns_)) + " s");
  }
  last_t_ns_ = now_ns;
  bool any = false;
  for (;;) {
    const StampNs scan_ns = radar_.ScanStampNs(0, next_scan_);
    const StampNs delivery_ns = scan_ns + latency_ns_;
    if (delivery_ns > now_ns) break;
    RunScan(scan_ns, delivery_ns, truth);
    last_scan_stamp_ns_ = scan_ns;
    ++next_scan_;
    any = true;
  }
  // The tracks change only with a scan; their radii only with the truth,
  // which is the same encounter's at every call.
  if (any) CollectTracks(truth);
  return sensed_;
}

void TrackedSensor::RunScan(StampNs scan_ns, StampNs delivery_ns,
                            std::span<const avoidance::MovingObstacle> truth) {
  const double t = NsToSeconds(scan_ns);
  targets_.resize(truth.size());
  for (std::size_t k = 0; k < truth.size(); ++k) {
    targets_[k].position = truth[k].position + truth[k].velocity * t;
  }
  const RadarScan scan = radar_.Scan(scan_ns, targets_);
  plots_.resize(scan.plots.size());
  for (std::size_t i = 0; i < scan.plots.size(); ++i) {
    const RadarPlot& in = scan.plots[i];
    tracking::Plot& out = plots_[i];
    out.sensor_id = in.sensor_id;
    out.stamp_ns = in.stamp_ns;
    out.source = TrackSource::kRadar;
    out.position = in.position;
    out.covariance = in.covariance;
  }
  const std::vector<Error> errors = tracker_.Update(plots_, delivery_ns);
  if (!errors.empty()) {
    // Only a non-finite truth gets here (the plots are in time order and σ > 0).
    throw std::invalid_argument("TrackedSensor::Observe: " + errors.front().message);
  }
}

void TrackedSensor::CollectTracks(std::span<const avoidance::MovingObstacle> truth) {
  sensed_.clear();
  for (const tracking::Track& track : tracker_.Tracks()) {
    if (track.status != TrackStatus::kConfirmed && track.status != TrackStatus::kCoasting) continue;
    SensedObstacle& s = sensed_.emplace_back();
    s.position = track.position;
    s.velocity = track.velocity;
    s.stamp_ns = track.stamp_ns;
    s.position_covariance = track.position_covariance;
    s.radius_m = track.radius_m;  // the tracker's default, should there be no truth
    const double t = NsToSeconds(track.stamp_ns);
    double best = std::numeric_limits<double>::infinity();
    for (const avoidance::MovingObstacle& o : truth) {
      const double d2 = (o.position + o.velocity * t - track.position).squaredNorm();
      if (d2 < best) {
        best = d2;
        s.radius_m = o.radius_m;
      }
    }
  }
}

}  // namespace wellclear::sim
