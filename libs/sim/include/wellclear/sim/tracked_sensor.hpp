#pragma once

// What a vehicle agent really knows of the obstacles of a Monte Carlo
// encounter (issue 24, `--sensor tracked`): the project's own tracker
// (libs/tracking, tracking::Tracker) running on the plots of the simulated
// radar (radar.hpp, RadarModel), instead of the truth delayed and noised
// afresh every control step. Pure, seeded, deterministic: no clock, no
// global random state.
//
// Model:
// - scan k is measured at t_k = k · period_s (k = 0, 1, ...; encounter clock,
//   t = 0 → 0 ns) on the obstacles' true positions p(t_k) = p(0) + v t_k;
//   each obstacle is detected with probability Pd and gives a plot
//   p(t_k) + w, w ~ N(0, σ² I), covariance σ² I (RadarModel, its random model
//   and draw order; coverage is unlimited — the radar's range is set far
//   beyond any encounter — and there are no false plots);
// - the scan is delivered at t_k + latency_s and then goes through the
//   tracker at once (Tracker::Update(plots, delivery time)): the scans are
//   processed in order, each only once its delivery time has come;
// - the vehicle sees the CONFIRMED and COASTING tracks (what the tracker
//   service publishes, and what an agent keeps: not TENTATIVE, not DELETED)
//   at their own stamps, unpropagated: a guidance::World propagates them to
//   the control instant, as the agent does.
//
// The radar measures no size: each track takes the radius of the truth
// obstacle nearest to the track's position at the track's stamp.

#include <cstdint>
#include <span>
#include <vector>

#include "wellclear/avoidance/combine.hpp"
#include "wellclear/core/time.hpp"
#include "wellclear/core/vec2.hpp"
#include "wellclear/sim/radar.hpp"
#include "wellclear/tracking/tracker.hpp"
#include "wellclear/tracking/types.hpp"

namespace wellclear::sim {

struct TrackedSensorSettings {
  double period_s = 0.1;               ///< radar scan period (> 0)
  double sigma_m = 2.0;                ///< plot noise per coordinate (> 0)
  double detection_probability = 1.0;  ///< Pd per scan, in [0, 1]
  double latency_s = 0.1;  ///< scan measurement instant → delivered to the tracker (≥ 0)
  /// The tracker's configuration: libs/tracking's defaults, which are also
  /// what deploy/configs/tracker.textproto writes out and what the demo's
  /// tracker_demo.textproto keeps for its radar tracks (q = 0.5 m²/s³, 99 %
  /// gate, 3 of 5 to confirm, COASTING after 1 miss, deleted after 3 s
  /// without an update, new tracks' velocity σ = 30 m/s).
  tracking::TrackerConfig tracker;
};

/// What the vehicle knows of one obstacle at the control instant (the
/// fields of a guidance::KnownObstacle).
struct SensedObstacle {
  /// The track's position at its stamp (not propagated to the control
  /// instant).
  Vec2 position = Vec2::Zero();
  Vec2 velocity = Vec2::Zero();  ///< the track's, m/s
  /// The radius of the truth obstacle nearest to the track's position at
  /// the track's stamp.
  double radius_m = 0.0;
  /// The time the track's state refers to, on the encounter's clock: the
  /// measurement time of the last scan the tracker processed with a plot
  /// in it (the tracker predicts every live track to each scan's time).
  StampNs stamp_ns = 0;
  Mat2 position_covariance = Mat2::Zero();  ///< the track's, m²
};

class TrackedSensor {
 public:
  /// Preconditions (std::invalid_argument): period_s > 0, sigma_m > 0,
  /// Pd in [0, 1], latency_s ≥ 0 (all finite), and a valid tracker
  /// configuration (tracking::CheckTrackerConfig).
  TrackedSensor(const TrackedSensorSettings& settings, std::uint64_t seed);

  /// Called at every control instant t (seconds from 0, non-decreasing,
  /// e.g. every 0.01 s) with the obstacles' t = 0 states (constant velocity).
  /// Runs every scan whose delivery time (scan time + latency) is ≤ t, in
  /// order, through the tracker, and returns the confirmed tracks as
  /// delivered by then, in the tracker's order (oldest track first). The
  /// span is valid until the next call. Precondition (std::invalid_argument):
  /// t finite, ≥ 0 and not less than the last call's.
  std::span<const SensedObstacle> Observe(double t_s,
                                          std::span<const avoidance::MovingObstacle> truth);

  /// Scans delivered to the tracker so far.
  [[nodiscard]] std::int64_t scans_delivered() const { return next_scan_; }
  /// Measurement time of the last scan delivered (-1 before the first).
  [[nodiscard]] StampNs last_scan_stamp_ns() const { return last_scan_stamp_ns_; }
  [[nodiscard]] const tracking::Tracker& tracker() const { return tracker_; }
  [[nodiscard]] const TrackedSensorSettings& settings() const { return settings_; }

 private:
  void RunScan(StampNs scan_ns, StampNs delivery_ns,
               std::span<const avoidance::MovingObstacle> truth);
  void CollectTracks(std::span<const avoidance::MovingObstacle> truth);

  TrackedSensorSettings settings_;
  RadarModel radar_;
  tracking::Tracker tracker_;
  StampNs latency_ns_ = 0;
  std::int64_t next_scan_ = 0;  // index of the next scan to deliver
  StampNs last_scan_stamp_ns_ = -1;
  StampNs last_t_ns_ = 0;
  // Reused buffers.
  std::vector<RadarTarget> targets_;
  std::vector<tracking::Plot> plots_;
  std::vector<SensedObstacle> sensed_;
};

}  // namespace wellclear::sim
