#pragma once

// A simulated surveillance radar (wellclear-traffic): pure, seeded,
// deterministic. Model of one scan at time t (all of it at once — the
// scan is taken as instantaneous):
//
// - a target within range_m of the site is detected with probability Pd
//   (independently each scan) and gives a plot z = p + w, w ~ N(0, σ² I),
//   covariance σ² I, stamped t (the measurement time, DESIGN.md §2);
// - a target with a transponder (a non-empty transponder_id) also gives an
//   identified report — a plot with external_id (and the target's callsign
//   and altitude), as Mode S / ADS-B would — with probability
//   transponder_probability and noise σ_t;
// - every plot of a target carries the target's category (the scenario
//   obstacle's kind, CategoryOfKind): this radar classifies what it
//   detects, as bird and counter-UAS radars do from micro-Doppler and track
//   behaviour. A reply of a target of unknown kind says manned aircraft (a
//   transponder without an emitter category, as every feed takes it); a
//   false plot says nothing. A plain primary radar, which cannot tell, is
//   one whose plots say CATEGORY_UNKNOWN — and since only manned categories
//   change what the monitor does (manned_profile), telling the category
//   can only make it judge a pair more strictly, never less;
// - false plots: their number is Poisson with mean false_plots_per_scan,
//   each uniform over the coverage disc (radius range_m around the site);
// - the scan is delivered latency_s after t (delivery_stamp_ns); plots keep
//   the measurement stamp.
//
// The plots of a scan come in random order. Random numbers come from
// sim::Random (random.hpp) seeded at construction — uniform and normal
// (Box–Muller) variates — and Poisson (Knuth) ones by this file, rather than by
// <random>'s distributions, whose algorithms the standard leaves to the
// library: the same seed gives the same plots with any standard library
// (up to the last bits of libm's log, sin and cos).

#include <cstdint>
#include <optional>
#include <random>
#include <span>
#include <string>
#include <vector>

#include "wellclear/core/messages.hpp"
#include "wellclear/core/time.hpp"
#include "wellclear/core/vec2.hpp"
#include "wellclear/sim/random.hpp"
#include "wellclear/sim/scenario.hpp"

namespace wellclear::sim {

struct RadarParams {
  std::string sensor_id = "radar";
  Vec2 site_position = Vec2::Zero();  ///< m
  double range_m = 5000.0;            ///< coverage radius around the site
  double update_period_s = 0.1;       ///< time between scans
  double position_sigma_m = 2.0;      ///< σ of each position coordinate
  double detection_probability = 0.9;
  double false_plots_per_scan = 0.0;          ///< Poisson mean
  double latency_s = 0.0;                     ///< measurement to delivery
  double transponder_probability = 1.0;       ///< identified report per scan, transponder targets
  std::optional<double> transponder_sigma_m;  ///< σ_t; unset = position_sigma_m
};

/// Errors of radar parameters, paths relative to the radar: range and period
/// > 0, σs ≥ 0, probabilities in [0, 1], false plots ≥ 0, latency ≥ 0.
std::vector<Finding> CheckRadarParams(const RadarParams& params);

/// A true object as the radar sees it at the scan time.
struct RadarTarget {
  std::string object_id;
  Vec2 position = Vec2::Zero();  ///< m, at the scan time
  std::string transponder_id;    ///< e.g. ICAO hex; empty = no transponder
  std::string callsign;          ///< sent with the identified reports
  std::optional<double> altitude_m;
  ObjectCategory category = ObjectCategory::kUnknown;  ///< CategoryOfKind(the scenario's kind)
};

struct RadarPlot {
  std::string sensor_id;
  StampNs stamp_ns = 0;  ///< measurement time
  Vec2 position = Vec2::Zero();
  Mat2 covariance = Mat2::Zero();    ///< σ² I
  std::string external_id;           ///< identified report: the transponder id
  std::string callsign;              ///< identified reports carry the target's
  std::optional<double> altitude_m;  ///< identified reports carry the target's
  /// The target's category, on primary plots and replies alike; a reply of
  /// a target of unknown category says manned aircraft, a false plot
  /// CATEGORY_UNKNOWN.
  ObjectCategory category = ObjectCategory::kUnknown;
  /// Truth label for tests and ground-truth displays, never published: the
  /// object_id of the target, empty for a false plot.
  std::string object_id;
};

struct RadarScan {
  StampNs stamp_ns = 0;           ///< measurement time
  StampNs delivery_stamp_ns = 0;  ///< stamp_ns + latency
  std::vector<RadarPlot> plots;
};

class RadarModel {
 public:
  /// Precondition (std::invalid_argument): CheckRadarParams has no errors.
  RadarModel(RadarParams params, std::uint64_t seed);

  /// One scan of the given targets at measurement time stamp_ns.
  RadarScan Scan(StampNs stamp_ns, std::span<const RadarTarget> targets);

  /// Measurement time of scan k when scan 0 is at first_stamp_ns.
  [[nodiscard]] StampNs ScanStampNs(StampNs first_stamp_ns, std::int64_t k) const;

  /// Whether a position is inside the coverage disc.
  [[nodiscard]] bool Covers(const Vec2& position) const;

  [[nodiscard]] const RadarParams& params() const { return params_; }

 private:
  std::int64_t Poisson(double mean);

  RadarParams params_;
  Random random_;
};

}  // namespace wellclear::sim
