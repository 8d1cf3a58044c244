#pragma once

// The conflict monitor's state: the latest sample of every vehicle, track
// and truth object, and one encounter per pair of objects in trouble.
//
// Each Evaluate(now):
// 1. objects older than the staleness leave the picture (vehicles stay, not
//    alive); every object is propagated with its velocity from its stamp to
//    `now` (latency compensation, DESIGN.md §4);
// 2. the pairs within reach are assessed (pairs.hpp, geometry.hpp); a track
//    whose external_id is the id of a live vehicle is that vehicle (FUSED,
//    libs/tracking cooperative.hpp) and not an object of its own;
// 3. hysteresis: a pair's level rises at once to its raw level; it falls
//    below a level only after that level's condition, with every threshold
//    grown by the margin (and WARNING's look-ahead by the time margin), has
//    failed for the hold time;
// 4. lifecycle per pair: BEGIN (first level above CLEAR), UPDATE (level
//    change), END (back to CLEAR, or one of its objects gone or stale), with
//    the worst level, the begin time and the smallest true distance;
// 5. when truth is known, the true clearance of every vehicle from every
//    truth object (distance − body radius − truth radius) and the count of
//    true losses of separation (true distance < r_s + r_truth, counted once
//    per vehicle–truth episode).

#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "wellclear/core/checks.hpp"
#include "wellclear/core/messages.hpp"
#include "wellclear/monitor/pairs.hpp"

namespace wellclear::monitor {

struct MonitorConfig {
  double vehicle_radius_m = 0.5;     ///< physical radius of every vehicle (COLLISION)
  double look_ahead_s = 10.0;        ///< WARNING when the closest approach is this close in time
  double hysteresis_margin_m = 1.0;  ///< a level falls once out by this much...
  double hysteresis_hold_s = 1.0;    ///< ...for this long
  /// WARNING holds while the closest approach is within look_ahead_s + this
  /// (noisy track velocities move t_cpa back and forth across the look-ahead).
  double hysteresis_time_s = 2.0;
  double staleness_s = 2.0;  ///< objects without a sample for this long leave
  PairSearch search = PairSearch::kGrid;
  /// The volumes a vehicle keeps from manned traffic (tracks of category
  /// manned aircraft or rotorcraft); every other pair keeps the paper's.
  WellClearProfile manned_profile = WellClearProfile::kPaper;
};

/// One violated constraint of a MonitorConfig (the one issue type of
/// wellclear/core/checks.hpp).
using ConfigIssue = Issue;

/// Every violated constraint: radius, margin, hold ≥ 0; look-ahead and
/// staleness > 0; all finite.
std::vector<ConfigIssue> CheckMonitorConfig(const MonitorConfig& config);

/// An encounter of one pair, from BEGIN to END.
struct Encounter {
  /// The latest evaluation: level with hysteresis, since_ns = when the pair
  /// entered that level, stamp_ns = evaluation time; first_id < second_id.
  ConflictAlert alert;
  StampNs begin_ns = 0;
  AlertLevel worst_level = AlertLevel::kClear;
  double min_distance_m = 0.0;  ///< smallest true distance so far
  StampNs min_distance_ns = 0;  ///< when it was measured
  StampNs end_ns = 0;           ///< 0 while active
};

enum class AlertEventKind { kBegin, kUpdate, kEnd };

/// "BEGIN", "UPDATE", "END", in enumerator order.
inline constexpr std::array<std::string_view, 3> kAlertEventNames = {"BEGIN", "UPDATE", "END"};

/// A lifecycle event; its time is encounter.alert.stamp_ns. An END carries
/// level CLEAR.
struct AlertEvent {
  AlertEventKind kind = AlertEventKind::kBegin;
  Encounter encounter;
};

/// What the monitor knows of one vehicle.
struct VehicleEntry {
  VehicleState state;                          ///< the newest sample, as received
  bool alive = true;                           ///< heard within the staleness
  std::optional<double> true_clearance_m;      ///< now, from the nearest truth object
  std::optional<double> min_true_clearance_m;  ///< the smallest since the start
};

/// True separation (only when truth is published).
struct TruthSummary {
  std::optional<double> min_clearance_m;      ///< now, over every vehicle
  std::optional<double> min_clearance_run_m;  ///< the smallest since the start
  std::int64_t losses_of_separation = 0;      ///< episodes with true distance < r_s + r_truth
};

/// The outcome of one Evaluate.
struct CycleReport {
  StampNs stamp_ns = 0;
  std::vector<AlertEvent> events;  ///< in pair order
  std::size_t pairs_checked = 0;
  double reach_m = 0.0;
  std::optional<double> min_distance_m;   ///< over the pairs checked
  std::optional<double> min_clearance_m;  ///< distance − both physical radii
};

class Monitor {
 public:
  /// Throws std::invalid_argument when CheckMonitorConfig finds a problem.
  explicit Monitor(MonitorConfig config);

  /// A sample replaces the one of the same id unless it is older.
  void OnVehicleState(const VehicleState& state);
  /// A DELETED track leaves at once.
  void OnTrack(const Track& track);
  void OnTruth(const TruthState& truth);

  /// One cycle at `now` (see the header comment).
  CycleReport Evaluate(StampNs now);

  /// Encounters in progress, most severe first, then the oldest.
  [[nodiscard]] std::vector<Encounter> ActiveEncounters() const;
  [[nodiscard]] const std::map<std::string, VehicleEntry>& vehicles() const { return vehicles_; }
  /// Tracks that are not a live vehicle, by track_id.
  [[nodiscard]] std::vector<Track> Tracks() const;
  [[nodiscard]] const std::map<std::string, TruthState>& truths() const { return truths_; }
  [[nodiscard]] const TruthSummary& truth_summary() const { return truth_summary_; }
  [[nodiscard]] const MonitorConfig& config() const { return config_; }
  /// Where object `id` (a live vehicle, else a track) is at `now`, from its
  /// newest sample and velocity; nullopt when it is not in the picture.
  [[nodiscard]] std::optional<Vec2> PositionAt(const std::string& id, StampNs now) const;

 private:
  using PairKey = std::pair<std::string, std::string>;  // first < second

  struct PairState {
    Encounter encounter;
    AlertLevel level = AlertLevel::kClear;
    /// Per level, since when its condition with margin has failed.
    std::array<std::optional<StampNs>, 5> out_since;
  };

  [[nodiscard]] bool IsCooperative(const Track& track) const;
  void ExpireStale(StampNs now);
  /// The live objects at `now`; `ids[i]` is the id of object i.
  std::vector<Object> PropagatedObjects(StampNs now, std::vector<const std::string*>& ids) const;
  /// Hysteresis and lifecycle of one pair; false when it ended.
  bool Advance(const PairKey& key, PairState& state, const PairAssessment& a, StampNs now,
               std::vector<AlertEvent>& events) const;
  void EvaluateTruth(const std::vector<Object>& objects, const std::vector<const std::string*>& ids,
                     StampNs now);

  MonitorConfig config_;
  std::map<std::string, VehicleEntry> vehicles_;
  std::map<std::string, Track> tracks_;
  std::map<std::string, TruthState> truths_;
  std::map<PairKey, PairState> pairs_;
  std::set<PairKey> truth_losses_;  // (vehicle, truth object) inside r_s + r_truth now
  TruthSummary truth_summary_;
};

}  // namespace wellclear::monitor
