#pragma once

/// The domain messages exchanged between wellclear services (DESIGN.md §3):
/// plain structs with the field names of `idl/wellclear.idl`, in SI units in
/// the local east/north tangent plane (DESIGN.md §2). libs/bus converts them
/// to and from the IDL samples and validates what it receives; everything
/// else in the project sees only these types.

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "wellclear/core/time.hpp"
#include "wellclear/core/vec2.hpp"

namespace wellclear {

/// What a vehicle agent is doing.
/// LINK_LOST and PILOT come from an autopilot backend (MAVLink): the autopilot
/// is not heard, or it left the offboard mode; the agent does not command.
enum class VehicleMode : std::int32_t {
  kIdle,
  kEnRoute,
  kAvoiding,
  kArrived,
  kFailsafe,
  kLinkLost,
  kPilot
};

/// Where a track comes from.
enum class TrackSource : std::int32_t {
  kRadar,
  kAdsb,
  kRemoteId,
  kFused,
  kSimulated,
  kMlat,
  kSystem
};

/// Track life cycle.
enum class TrackStatus : std::int32_t { kTentative, kConfirmed, kCoasting, kDeleted };

/// Severity of a pairwise encounter, in increasing order.
enum class AlertLevel : std::int32_t { kClear, kAdvisory, kWarning, kConflict, kCollision };

/// Coarse health of a service.
enum class ServiceState : std::int32_t { kStarting, kRunning, kDegraded, kStopping };

/// The datum of a track's altitude: a barometric (pressure) altitude through
/// QNH, or a geometric (GNSS, ellipsoidal) height; both are converted to m
/// above the origin's height before they reach a Track.
enum class AltitudeSource : std::int32_t { kUnknown, kPressure, kGeometric };

/// What an object is, as far as the feeds (ADS-B emitter category, a radar's
/// Mode S reply, Remote ID) or a scenario's obstacle kind tell.
enum class ObjectCategory : std::int32_t {
  kUnknown,
  kMannedAircraft,
  kRotorcraft,
  kUas,
  kBird,
  kBalloon
};

/// The well-clear volumes a conflict is judged by: the paper's areas (with
/// half heights), ASTM F3442 (small UAS against manned traffic) or RTCA
/// DO-365B (DAA against manned traffic, τmod).
enum class WellClearProfile : std::int32_t { kPaper, kAstmF3442, kDo365b };

/// The IDL names of the enumerators, in enumerator order (one table each;
/// libs/bus checks them against the generated IDL enums).
inline constexpr std::array<std::string_view, 7> kVehicleModeNames = {
    "IDLE", "EN_ROUTE", "AVOIDING", "ARRIVED", "FAILSAFE", "LINK_LOST", "PILOT"};
inline constexpr std::array<std::string_view, 7> kTrackSourceNames = {
    "RADAR", "ADSB", "REMOTE_ID", "FUSED", "SIMULATED", "MLAT", "SYSTEM"};
inline constexpr std::array<std::string_view, 4> kTrackStatusNames = {"TENTATIVE", "CONFIRMED",
                                                                      "COASTING", "DELETED"};
inline constexpr std::array<std::string_view, 5> kAlertLevelNames = {"CLEAR", "ADVISORY", "WARNING",
                                                                     "CONFLICT", "COLLISION"};
inline constexpr std::array<std::string_view, 4> kServiceStateNames = {"STARTING", "RUNNING",
                                                                       "DEGRADED", "STOPPING"};
inline constexpr std::array<std::string_view, 3> kAltitudeSourceNames = {"ALTITUDE_UNKNOWN",
                                                                         "PRESSURE", "GEOMETRIC"};
inline constexpr std::array<std::string_view, 6> kObjectCategoryNames = {
    "CATEGORY_UNKNOWN", "MANNED_AIRCRAFT", "ROTORCRAFT", "UAS", "BIRD", "BALLOON"};
inline constexpr std::array<std::string_view, 3> kWellClearProfileNames = {"PAPER", "ASTM_F3442",
                                                                           "DO365B"};

/// Whether an object of this category is manned traffic (the monitor's
/// manned_profile applies to it).
inline bool IsManned(ObjectCategory category) {
  return category == ObjectCategory::kMannedAircraft || category == ObjectCategory::kRotorcraft;
}

/// "EN_ROUTE" for VehicleMode::kEnRoute; "?" for a value outside the enum.
inline std::string_view VehicleModeName(VehicleMode mode) {
  const auto i = static_cast<std::size_t>(mode);
  return i < kVehicleModeNames.size() ? kVehicleModeNames[i] : std::string_view("?");
}

/// State of one vehicle (topic wellclear/vehicle_state).
struct VehicleState {
  std::string vehicle_id;
  StampNs stamp_ns = 0;
  Vec2 position = Vec2::Zero();  ///< m
  Vec2 velocity = Vec2::Zero();  ///< m/s
  Vec2 command = Vec2::Zero();   ///< m/s, last v_c (eq. 20)
  double max_speed_mps = 0.0;    ///< v_m
  double gain_l = 0.0;           ///< 1/s, l
  double safety_radius_m = 0.0;
  double avoidance_radius_m = 0.0;
  VehicleMode mode = VehicleMode::kIdle;
  std::uint32_t waypoint_index = 0;
  std::string nearest_obstacle_id;  ///< empty = none
  double nearest_clearance_m = 0.0;
  /// Newest Track::source_stamp_ns among the tracks the command used; 0 = none.
  StampNs source_stamp_ns = 0;
  double altitude_m = 0.0;          ///< m above the origin's height: the layer it holds
  double vertical_speed_mps = 0.0;  ///< m/s, up
  /// h_s and h_a: half heights of the safety and avoidance volumes; 0 = unbounded.
  double safety_half_height_m = 0.0;
  double avoidance_half_height_m = 0.0;

  bool operator==(const VehicleState&) const = default;
};

/// Ordered waypoints for one vehicle (topic wellclear/mission).
struct Mission {
  std::string vehicle_id;
  StampNs stamp_ns = 0;
  std::vector<Vec2> waypoints;   ///< m
  double speed_limit_mps = 0.0;  ///< 0 = no limit beyond the vehicle's v_m
  std::uint32_t revision = 0;

  bool operator==(const Mission&) const = default;
};

/// One sensor detection (topic wellclear/plot).
struct Plot {
  std::string sensor_id;
  StampNs stamp_ns = 0;
  Vec2 position = Vec2::Zero();    ///< m
  Mat2 covariance = Mat2::Zero();  ///< m²
  std::string external_id;         ///< empty = none
  bool has_altitude = false;
  double altitude_m = 0.0;  ///< meaningful when has_altitude
  ObjectCategory category = ObjectCategory::kUnknown;

  bool operator==(const Plot&) const = default;
};

/// The tracker's estimate of one object (topic wellclear/track).
struct Track {
  std::string track_id;
  StampNs stamp_ns = 0;
  TrackSource source = TrackSource::kRadar;
  std::string external_id;                  ///< e.g. ICAO hex; empty = unknown
  std::string callsign;                     ///< empty = unknown
  Vec2 position = Vec2::Zero();             ///< m
  Vec2 velocity = Vec2::Zero();             ///< m/s
  Mat2 position_covariance = Mat2::Zero();  ///< m²
  double radius_m = 0.0;                    ///< r_k
  double altitude_m = 0.0;
  TrackStatus status = TrackStatus::kTentative;
  double quality = 0.0;  ///< 0..1
  /// Plot::stamp_ns of the newest plot that updated the track; 0 = none.
  StampNs source_stamp_ns = 0;
  bool operator_known = false;            ///< Remote ID: the operator's position is known
  Vec2 operator_position = Vec2::Zero();  ///< m; meaningful when operator_known
  bool has_altitude = false;              ///< whether altitude_m is known
  double vertical_speed_mps = 0.0;        ///< m/s, up; meaningful when has_altitude
  AltitudeSource altitude_source = AltitudeSource::kUnknown;
  ObjectCategory category = ObjectCategory::kUnknown;

  bool operator==(const Track&) const = default;
};

/// State of one pair of objects (topic wellclear/conflict).
struct ConflictAlert {
  std::string first_id;
  std::string second_id;
  AlertLevel level = AlertLevel::kClear;
  double distance_m = 0.0;
  double filtered_distance_m = 0.0;  ///< ‖ξ_1 − ξ_2‖ (eq. 5)
  double time_to_cpa_s = 0.0;
  double distance_at_cpa_m = 0.0;
  StampNs since_ns = 0;
  StampNs stamp_ns = 0;
  double vertical_distance_m = -1.0;  ///< m, |z_1 − z_2|; −1 when an altitude is unknown
  /// s, until the pair's well-clear (safety) volumes are predicted to meet:
  /// 0 when they do now, −1 when not within the profile's look-ahead.
  double time_to_loss_of_well_clear_s = -1.0;
  WellClearProfile profile = WellClearProfile::kPaper;  ///< the volumes this pair is judged by

  bool operator==(const ConflictAlert&) const = default;
};

/// Ground truth of one simulated object (topic wellclear/truth).
struct TruthState {
  std::string object_id;
  StampNs stamp_ns = 0;
  Vec2 position = Vec2::Zero();  ///< m
  Vec2 velocity = Vec2::Zero();  ///< m/s
  double radius_m = 0.0;

  bool operator==(const TruthState&) const = default;
};

/// One named counter of a service status.
struct StatusCounter {
  std::string name;
  std::int64_t value = 0;

  bool operator==(const StatusCounter&) const = default;
};

/// ServiceStatus.kind of each wellclear service: what other services look
/// for in the status (an agent's surveillance heartbeat is any "tracker").
namespace service_kind {
inline constexpr const char* kAgent = "agent";
inline constexpr const char* kTracker = "tracker";
inline constexpr const char* kMonitor = "monitor";
inline constexpr const char* kTraffic = "traffic";
inline constexpr const char* kRecorder = "recorder";
}  // namespace service_kind

/// Health of one service process (topic wellclear/status).
struct ServiceStatus {
  std::string service_id;
  std::string kind;
  ServiceState state = ServiceState::kStarting;
  std::string detail;
  StampNs start_stamp_ns = 0;
  StampNs stamp_ns = 0;
  std::vector<StatusCounter> counters;

  bool operator==(const ServiceStatus&) const = default;
};

}  // namespace wellclear
