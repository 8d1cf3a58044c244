// Accuracy of the tracker in process (no DDS): truth from libs/sim obstacle
// motion, plots from the simulated radar of libs/sim, 300 s per run.
//
// Given a radar at 10 Hz with σ = 2 m, Pd = 0.9, 5 false plots per scan over
// its 2.5 km disc and 50 ms latency, and two targets at 12 m/s whose paths
// cross at 30° — both pass the crossing point at t = 150 s, so for about a
// second they are within 2σ of each other — when the default tracker runs on
// every scan, then from t = 3 s on, in each of ten seeded runs:
// - position RMSE ≤ 1.5 m and velocity RMSE ≤ 1.0 m/s (2D error norms, both
//   targets, every scan);
// - each target keeps the one track it had at 3 s, within 10 m of it at every
//   scan: no identity swap at the crossing;
// - no track is ever CONFIRMED or COASTING more than 30 m from both targets;
// - OSPA (cutoff c = 10 m, order p = 2; CONFIRMED and COASTING tracks
//   against the two truths) has a mean ≤ 1.5 m.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <gtest/gtest.h>
#include <iomanip>
#include <iostream>
#include <limits>
#include <numbers>
#include <set>
#include <string>
#include <vector>

#include "test_radar.hpp"

#include "wellclear/sim/obstacle_motion.hpp"
#include "wellclear/sim/radar.hpp"
#include "wellclear/tracking/ospa.hpp"
#include "wellclear/tracking/tracker.hpp"

namespace wellclear::tracking {
namespace {

constexpr StampNs kT0 = 1'700'000'000 * kNsPerSecond;
constexpr double kDurationS = 300.0;
constexpr double kSettleS = 3.0;
constexpr double kOspaCutoffM = 10.0;
constexpr double kOspaOrder = 2.0;
constexpr double kSwapDistanceM = 10.0;
constexpr double kFalseTrackDistanceM = 30.0;

sim::ObstacleSpec Crossing(std::string id, double heading_rad, double speed_mps,
                           double crossing_time_s) {
  sim::ObstacleSpec spec;
  spec.id = std::move(id);
  spec.radius_m = 5.0;
  spec.motion = sim::MotionKind::kConstantVelocity;
  spec.velocity = speed_mps * Vec2(std::cos(heading_rad), std::sin(heading_rad));
  spec.position = -crossing_time_s * spec.velocity;  // at the origin at crossing_time_s
  return spec;
}

Plot ToPlot(const sim::RadarPlot& r) {
  Plot p;
  p.sensor_id = r.sensor_id;
  p.stamp_ns = r.stamp_ns;
  p.position = r.position;
  p.covariance = r.covariance;
  p.external_id = r.external_id;
  p.callsign = r.callsign;
  p.source = r.external_id.empty() ? TrackSource::kRadar : TrackSource::kAdsb;
  p.altitude_m = r.altitude_m;
  return p;
}

bool Established(const Track& t) {
  return t.status == TrackStatus::kConfirmed || t.status == TrackStatus::kCoasting;
}

struct RunResult {
  double position_rmse_m = 0.0;
  double velocity_rmse_mps = 0.0;
  double worst_error_m = 0.0;
  double closest_approach_m = std::numeric_limits<double>::infinity();
  double ospa_mean_m = 0.0;
  double ospa_max_m = 0.0;
  long lost_or_swapped = 0;  // scans where a target's track was gone or > 10 m off
  bool distinct_tracks = false;
  bool all_covered = true;
  bool all_bound = true;
  std::set<std::string> ever_established;
  std::set<std::string> false_tracks;
  TrackerCounters counters;
};

RunResult RunCrossing(std::uint64_t seed) {
  sim::RadarParams radar_params = sim::Sigma2Radar("radar1", Vec2(0.0, -500.0), 2500.0);
  radar_params.detection_probability = 0.9;
  radar_params.false_plots_per_scan = 5.0;
  radar_params.latency_s = 0.05;
  sim::RadarModel radar(radar_params, seed);

  const std::vector<sim::ObstacleSpec> specs = {
      Crossing("east", 0.0, 12.0, 150.0),
      Crossing("north_east", std::numbers::pi / 6.0, 12.0, 150.0)};
  std::vector<sim::ObstacleState> truth;
  truth.reserve(specs.size());
  for (const sim::ObstacleSpec& s : specs) truth.push_back(sim::InitialObstacleState(s, {}, -1));

  Tracker tracker;
  RunResult result;
  std::vector<std::string> bound(specs.size());
  double position_square_sum = 0.0;
  double velocity_square_sum = 0.0;
  long samples = 0;
  double ospa_sum = 0.0;
  long ospa_samples = 0;
  const auto scans = static_cast<int>(std::lround(kDurationS / radar_params.update_period_s));
  for (int k = 0; k <= scans; ++k) {
    const StampNs stamp = radar.ScanStampNs(kT0, k);
    std::vector<sim::RadarTarget> targets;
    for (std::size_t i = 0; i < specs.size(); ++i) {
      result.all_covered = result.all_covered && radar.Covers(truth[i].position);
      targets.push_back({specs[i].id, truth[i].position, "", "", {}});
    }
    result.closest_approach_m =
        std::min(result.closest_approach_m, (truth[0].position - truth[1].position).norm());

    const sim::RadarScan scan = radar.Scan(stamp, targets);
    std::vector<Plot> plots;
    for (const sim::RadarPlot& r : scan.plots) plots.push_back(ToPlot(r));
    const std::vector<Error> errors = tracker.Update(plots, scan.delivery_stamp_ns);
    EXPECT_TRUE(errors.empty()) << errors.front().message;

    const std::vector<Track>& tracks = tracker.Tracks();
    std::vector<Vec2> estimates;
    for (const Track& track : tracks) {
      if (!Established(track)) continue;
      result.ever_established.insert(track.track_id);
      estimates.push_back(track.position);
      const double distance = std::min((track.position - truth[0].position).norm(),
                                       (track.position - truth[1].position).norm());
      if (distance > kFalseTrackDistanceM) result.false_tracks.insert(track.track_id);
    }

    if (NsToSeconds(stamp - kT0) >= kSettleS - 1e-9) {
      for (std::size_t i = 0; i < specs.size(); ++i) {
        if (bound[i].empty()) {  // the track of target i: the nearest one at 3 s
          double best = kSwapDistanceM;
          for (const Track& track : tracks) {
            const double d = (track.position - truth[i].position).norm();
            if (Established(track) && d < best) {
              best = d;
              bound[i] = track.track_id;
            }
          }
          result.all_bound = result.all_bound && !bound[i].empty();
        }
        const auto it = std::find_if(tracks.begin(), tracks.end(),
                                     [&](const Track& x) { return x.track_id == bound[i]; });
        if (it == tracks.end() || !Established(*it)) {
          ++result.lost_or_swapped;
          continue;
        }
        // A scan without a single plot leaves the tracks at the previous
        // stamp; bring the estimate to the scan time as a consumer would.
        const Vec2 position = it->position + it->velocity * NsToSeconds(stamp - it->stamp_ns);
        const double error = (position - truth[i].position).norm();
        result.worst_error_m = std::max(result.worst_error_m, error);
        if (error > kSwapDistanceM) ++result.lost_or_swapped;
        position_square_sum += (position - truth[i].position).squaredNorm();
        velocity_square_sum += (it->velocity - truth[i].velocity).squaredNorm();
        ++samples;
      }
      const std::vector<Vec2> truths = {truth[0].position, truth[1].position};
      const double ospa = Ospa(estimates, truths, kOspaCutoffM, kOspaOrder);
      ospa_sum += ospa;
      result.ospa_max_m = std::max(result.ospa_max_m, ospa);
      ++ospa_samples;
    }

    for (std::size_t i = 0; i < specs.size(); ++i) {
      sim::AdvanceObstacle(specs[i], radar_params.update_period_s, truth[i]);
      sim::AimObstacle(specs[i], Vec2::Zero(), truth[i]);
    }
  }
  result.position_rmse_m = std::sqrt(position_square_sum / static_cast<double>(samples));
  result.velocity_rmse_mps = std::sqrt(velocity_square_sum / static_cast<double>(samples));
  result.ospa_mean_m = ospa_sum / static_cast<double>(ospa_samples);
  result.distinct_tracks = !bound[0].empty() && bound[0] != bound[1];
  for (const std::string& id : bound) result.false_tracks.erase(id);
  result.counters = tracker.counters();
  return result;
}

TEST(Accuracy, TwoTargetsCrossingAtThirtyDegreesUnderARadar) {
  double worst_position_rmse = 0.0;
  double worst_velocity_rmse = 0.0;
  double worst_ospa_mean = 0.0;
  std::size_t false_tracks = 0;
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    const RunResult r = RunCrossing(seed);
    const TrackerCounters& c = r.counters;
    std::cout << std::fixed << std::setprecision(3) << "[accuracy] seed " << seed
              << ": position RMSE " << r.position_rmse_m << " m, velocity RMSE "
              << r.velocity_rmse_mps << " m/s, worst " << r.worst_error_m
              << " m; OSPA(c = " << kOspaCutoffM << " m, p = " << kOspaOrder << ") mean "
              << r.ospa_mean_m << " m, max " << r.ospa_max_m << " m; tracks ever confirmed "
              << r.ever_established.size() << ", false " << r.false_tracks.size() << "; plots in "
              << c.plots_in << ", used " << c.plots_used << ", ambiguous " << c.plots_ambiguous
              << ", excluded " << c.plots_excluded << "\n";
    ASSERT_TRUE(r.all_covered) << "the targets must stay inside the radar's coverage";
    ASSERT_LT(r.closest_approach_m, 1.0) << "the geometry must bring the targets together";
    ASSERT_TRUE(r.all_bound) << "seed " << seed << ": a target has no track at 3 s";
    EXPECT_TRUE(r.distinct_tracks) << "seed " << seed;
    EXPECT_EQ(r.lost_or_swapped, 0) << "seed " << seed << ": scans with the track lost or swapped";
    EXPECT_LE(r.position_rmse_m, 1.5) << "seed " << seed;
    EXPECT_LE(r.velocity_rmse_mps, 1.0) << "seed " << seed;
    EXPECT_TRUE(r.false_tracks.empty()) << "seed " << seed << ": " << r.false_tracks.size();
    EXPECT_LE(r.ospa_mean_m, 1.5) << "seed " << seed;
    worst_position_rmse = std::max(worst_position_rmse, r.position_rmse_m);
    worst_velocity_rmse = std::max(worst_velocity_rmse, r.velocity_rmse_mps);
    worst_ospa_mean = std::max(worst_ospa_mean, r.ospa_mean_m);
    false_tracks += r.false_tracks.size();
  }
  RecordProperty("worst_position_rmse_m", std::to_string(worst_position_rmse));
  RecordProperty("worst_velocity_rmse_mps", std::to_string(worst_velocity_rmse));
  RecordProperty("worst_ospa_mean_m", std::to_string(worst_ospa_mean));
  RecordProperty("false_confirmed_tracks", static_cast<int>(false_tracks));
}

}  // namespace
}  // namespace wellclear::tracking
