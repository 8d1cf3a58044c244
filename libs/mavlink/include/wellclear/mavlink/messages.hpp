#pragma once

// The MAVLink messages and enum values the autopilot backend uses, as plain
// structs in raw MAVLink units (no SI conversion here: degE7, mm, cm/s, cdeg
// as the definitions give them). Definitions from mavlink/mavlink
// message_definitions/v1.0 at commit de1e078a3a7c (2026-07-22):
// minimal.xml (HEARTBEAT, MAV_TYPE, MAV_AUTOPILOT, MAV_MODE_FLAG,
// MAV_STATE), standard.xml (GLOBAL_POSITION_INT, moved there from common.xml
// by mavlink PR #2350; id and CRC_EXTRA unchanged) and common.xml (the rest).
//
// Members are declared in the XML's order (designated initialisers read like
// the documentation); the wire order — fields sorted by type size, largest
// first, stable; extension fields after them in declared order
// (https://mavlink.io/en/guide/serialization.html, "Field Reordering") — is
// in wire.hpp. kCrcExtra is the value the MAVLink generator computes from
// the definition ("CRC_EXTRA Calculation"); wire.hpp recomputes it from the
// field list at compile time and checks it.

#include <array>
#include <cstdint>
#include <string_view>

namespace wellclear::mavlink {

// ---- enum values (only the ones the agent needs) ---------------------------

/// MAV_TYPE (minimal.xml).
namespace mav_type {
inline constexpr std::uint8_t kGeneric = 0;
inline constexpr std::uint8_t kFixedWing = 1;
inline constexpr std::uint8_t kQuadrotor = 2;
inline constexpr std::uint8_t kHelicopter = 4;
inline constexpr std::uint8_t kGcs = 6;
inline constexpr std::uint8_t kHexarotor = 13;
inline constexpr std::uint8_t kOctorotor = 14;
inline constexpr std::uint8_t kOnboardController = 18;
}  // namespace mav_type

/// MAV_AUTOPILOT (minimal.xml).
namespace mav_autopilot {
inline constexpr std::uint8_t kGeneric = 0;
inline constexpr std::uint8_t kArdupilotmega = 3;
inline constexpr std::uint8_t kInvalid = 8;  ///< not a flight controller (a GCS, a companion)
inline constexpr std::uint8_t kPx4 = 12;
}  // namespace mav_autopilot

/// MAV_MODE_FLAG bits of HEARTBEAT.base_mode (minimal.xml).
namespace mav_mode_flag {
inline constexpr std::uint8_t kCustomModeEnabled = 1;
inline constexpr std::uint8_t kTestEnabled = 2;
inline constexpr std::uint8_t kAutoEnabled = 4;
inline constexpr std::uint8_t kGuidedEnabled = 8;
inline constexpr std::uint8_t kStabilizeEnabled = 16;
inline constexpr std::uint8_t kHilEnabled = 32;
inline constexpr std::uint8_t kManualInputEnabled = 64;
inline constexpr std::uint8_t kSafetyArmed = 128;
}  // namespace mav_mode_flag

/// MAV_STATE of HEARTBEAT.system_status (minimal.xml).
namespace mav_state {
inline constexpr std::uint8_t kUninit = 0;
inline constexpr std::uint8_t kBoot = 1;
inline constexpr std::uint8_t kCalibrating = 2;
inline constexpr std::uint8_t kStandby = 3;
inline constexpr std::uint8_t kActive = 4;
inline constexpr std::uint8_t kCritical = 5;
inline constexpr std::uint8_t kEmergency = 6;
inline constexpr std::uint8_t kPoweroff = 7;
inline constexpr std::uint8_t kFlightTermination = 8;
}  // namespace mav_state

/// MAV_CMD values for COMMAND_LONG.command (common.xml).
namespace mav_cmd {
inline constexpr std::uint16_t kNavLand = 21;
inline constexpr std::uint16_t kNavTakeoff = 22;  ///< param7 altitude (m)
inline constexpr std::uint16_t kDoSetMode = 176;  ///< param1 MAV_MODE_FLAG, param2 custom mode
inline constexpr std::uint16_t kComponentArmDisarm = 400;  ///< param1 1 arm / 0 disarm
inline constexpr std::uint16_t kSetMessageInterval =
    511;                                               ///< param1 message id, param2 interval (us)
inline constexpr std::uint16_t kRequestMessage = 512;  ///< param1 message id
}  // namespace mav_cmd

/// MAV_RESULT of COMMAND_ACK.result (common.xml).
namespace mav_result {
inline constexpr std::uint8_t kAccepted = 0;
inline constexpr std::uint8_t kTemporarilyRejected = 1;
inline constexpr std::uint8_t kDenied = 2;
inline constexpr std::uint8_t kUnsupported = 3;
inline constexpr std::uint8_t kFailed = 4;
inline constexpr std::uint8_t kInProgress = 5;
inline constexpr std::uint8_t kCancelled = 6;
inline constexpr std::uint8_t kCommandLongOnly = 7;
inline constexpr std::uint8_t kCommandIntOnly = 8;
inline constexpr std::uint8_t kCommandUnsupportedMavFrame = 9;
inline constexpr std::uint8_t kNotInControl = 10;
}  // namespace mav_result

/// MAV_FRAME (common.xml): x north, y east, z down from the EKF origin.
namespace mav_frame {
inline constexpr std::uint8_t kLocalNed = 1;
}  // namespace mav_frame

/// POSITION_TARGET_TYPEMASK bits (common.xml): a set bit means "ignore".
namespace position_target_typemask {
inline constexpr std::uint16_t kXIgnore = 1;
inline constexpr std::uint16_t kYIgnore = 2;
inline constexpr std::uint16_t kZIgnore = 4;
inline constexpr std::uint16_t kVxIgnore = 8;
inline constexpr std::uint16_t kVyIgnore = 16;
inline constexpr std::uint16_t kVzIgnore = 32;
inline constexpr std::uint16_t kAxIgnore = 64;
inline constexpr std::uint16_t kAyIgnore = 128;
inline constexpr std::uint16_t kAzIgnore = 256;
inline constexpr std::uint16_t kForceSet = 512;  ///< afx/afy/afz are a force, not an acceleration
inline constexpr std::uint16_t kYawIgnore = 1024;
inline constexpr std::uint16_t kYawRateIgnore = 2048;
/// Velocity only: position, acceleration, yaw and yaw rate ignored.
inline constexpr std::uint16_t kVelocityOnly = kXIgnore | kYIgnore | kZIgnore | kAxIgnore |
                                               kAyIgnore | kAzIgnore | kYawIgnore | kYawRateIgnore;
}  // namespace position_target_typemask

/// MAV_LANDED_STATE of EXTENDED_SYS_STATE.landed_state (common.xml).
namespace mav_landed_state {
inline constexpr std::uint8_t kUndefined = 0;
inline constexpr std::uint8_t kOnGround = 1;
inline constexpr std::uint8_t kInAir = 2;
inline constexpr std::uint8_t kTakeoff = 3;
inline constexpr std::uint8_t kLanding = 4;
}  // namespace mav_landed_state

/// MAV_VTOL_STATE of EXTENDED_SYS_STATE.vtol_state (common.xml).
namespace mav_vtol_state {
inline constexpr std::uint8_t kUndefined = 0;
inline constexpr std::uint8_t kMc = 3;
inline constexpr std::uint8_t kFw = 4;
}  // namespace mav_vtol_state

/// ADSB_FLAGS bits of ADSB_VEHICLE.flags (common.xml).
namespace adsb_flags {
inline constexpr std::uint16_t kValidCoords = 1;
inline constexpr std::uint16_t kValidAltitude = 2;
inline constexpr std::uint16_t kValidHeading = 4;
inline constexpr std::uint16_t kValidVelocity = 8;
inline constexpr std::uint16_t kValidCallsign = 16;
inline constexpr std::uint16_t kValidSquawk = 32;
inline constexpr std::uint16_t kSimulated = 64;
inline constexpr std::uint16_t kVerticalVelocityValid = 128;
inline constexpr std::uint16_t kBaroValid = 256;
inline constexpr std::uint16_t kSourceUat = 32768;
}  // namespace adsb_flags

/// ADSB_ALTITUDE_TYPE of ADSB_VEHICLE.altitude_type (common.xml).
namespace adsb_altitude_type {
inline constexpr std::uint8_t kPressureQnh = 0;
inline constexpr std::uint8_t kGeometric = 1;
}  // namespace adsb_altitude_type

/// The protocol version HEARTBEAT.mavlink_version carries (minimal.xml
/// <version>3</version>, the "uint8_t_mavlink_version" type).
inline constexpr std::uint8_t kMavlinkVersion = 3;

// ---- messages --------------------------------------------------------------

/// HEARTBEAT (0, minimal.xml): the system is present and what it is.
struct Heartbeat {
  static constexpr std::uint32_t kId = 0;
  static constexpr std::string_view kName = "HEARTBEAT";
  static constexpr std::uint8_t kCrcExtra = 50;

  std::uint8_t type = 0;           ///< MAV_TYPE
  std::uint8_t autopilot = 0;      ///< MAV_AUTOPILOT
  std::uint8_t base_mode = 0;      ///< MAV_MODE_FLAG bits
  std::uint32_t custom_mode = 0;   ///< autopilot-specific mode
  std::uint8_t system_status = 0;  ///< MAV_STATE
  std::uint8_t mavlink_version = kMavlinkVersion;

  friend bool operator==(const Heartbeat&, const Heartbeat&) = default;
};

/// SYS_STATUS (1, common.xml): sensors, battery, link errors.
struct SysStatus {
  static constexpr std::uint32_t kId = 1;
  static constexpr std::string_view kName = "SYS_STATUS";
  static constexpr std::uint8_t kCrcExtra = 124;

  std::uint32_t onboard_control_sensors_present = 0;  ///< MAV_SYS_STATUS_SENSOR bits
  std::uint32_t onboard_control_sensors_enabled = 0;  ///< MAV_SYS_STATUS_SENSOR bits
  std::uint32_t onboard_control_sensors_health = 0;   ///< MAV_SYS_STATUS_SENSOR bits
  std::uint16_t load = 0;                             ///< d% (0.1 %), main loop time used, 0–1000
  std::uint16_t voltage_battery = 0;                  ///< mV; UINT16_MAX: not sent
  std::int16_t current_battery = 0;                   ///< cA; -1: not sent
  std::int8_t battery_remaining = 0;                  ///< %; -1: not sent
  std::uint16_t drop_rate_comm = 0;                   ///< c% (0.01 %)
  std::uint16_t errors_comm = 0;
  std::uint16_t errors_count1 = 0;
  std::uint16_t errors_count2 = 0;
  std::uint16_t errors_count3 = 0;
  std::uint16_t errors_count4 = 0;
  // Extensions (MAVLink 2 only).
  std::uint32_t onboard_control_sensors_present_extended = 0;  ///< MAV_SYS_STATUS_SENSOR_EXTENDED
  std::uint32_t onboard_control_sensors_enabled_extended = 0;  ///< MAV_SYS_STATUS_SENSOR_EXTENDED
  std::uint32_t onboard_control_sensors_health_extended = 0;   ///< MAV_SYS_STATUS_SENSOR_EXTENDED

  friend bool operator==(const SysStatus&, const SysStatus&) = default;
};

/// LOCAL_POSITION_NED (32, common.xml): the local position estimate, in
/// MAV_FRAME_LOCAL_NED (x north, y east, z down from the EKF origin).
struct LocalPositionNed {
  static constexpr std::uint32_t kId = 32;
  static constexpr std::string_view kName = "LOCAL_POSITION_NED";
  static constexpr std::uint8_t kCrcExtra = 185;

  std::uint32_t time_boot_ms = 0;  ///< ms since boot
  float x = 0;                     ///< m
  float y = 0;                     ///< m
  float z = 0;                     ///< m (down)
  float vx = 0;                    ///< m/s
  float vy = 0;                    ///< m/s
  float vz = 0;                    ///< m/s (down)

  friend bool operator==(const LocalPositionNed&, const LocalPositionNed&) = default;
};

/// GLOBAL_POSITION_INT (33, standard.xml): the fused global position.
struct GlobalPositionInt {
  static constexpr std::uint32_t kId = 33;
  static constexpr std::string_view kName = "GLOBAL_POSITION_INT";
  static constexpr std::uint8_t kCrcExtra = 104;

  std::uint32_t time_boot_ms = 0;  ///< ms since boot
  std::int32_t lat = 0;            ///< degE7
  std::int32_t lon = 0;            ///< degE7
  std::int32_t alt = 0;            ///< mm above MSL
  std::int32_t relative_alt = 0;   ///< mm above home
  std::int16_t vx = 0;             ///< cm/s, north
  std::int16_t vy = 0;             ///< cm/s, east
  std::int16_t vz = 0;             ///< cm/s, down
  std::uint16_t hdg = 0;           ///< cdeg, 0–35999; UINT16_MAX: unknown

  friend bool operator==(const GlobalPositionInt&, const GlobalPositionInt&) = default;
};

/// GPS_GLOBAL_ORIGIN (49, common.xml): the WGS84 point of the local frame's
/// origin (what LOCAL_POSITION_NED is relative to).
struct GpsGlobalOrigin {
  static constexpr std::uint32_t kId = 49;
  static constexpr std::string_view kName = "GPS_GLOBAL_ORIGIN";
  static constexpr std::uint8_t kCrcExtra = 39;

  std::int32_t latitude = 0;   ///< degE7
  std::int32_t longitude = 0;  ///< degE7
  std::int32_t altitude = 0;   ///< mm above MSL, positive up
  // Extension (MAVLink 2 only).
  std::uint64_t time_usec = 0;  ///< us, UNIX epoch or since boot; 0: unknown

  friend bool operator==(const GpsGlobalOrigin&, const GpsGlobalOrigin&) = default;
};

/// COMMAND_LONG (76, common.xml): a command with up to seven float
/// parameters, answered by COMMAND_ACK.
struct CommandLong {
  static constexpr std::uint32_t kId = 76;
  static constexpr std::string_view kName = "COMMAND_LONG";
  static constexpr std::uint8_t kCrcExtra = 152;

  std::uint8_t target_system = 0;
  std::uint8_t target_component = 0;  ///< 0: all components
  std::uint16_t command = 0;          ///< MAV_CMD
  std::uint8_t confirmation = 0;      ///< 0 first transmission, 1–255 retransmissions
  float param1 = 0;
  float param2 = 0;
  float param3 = 0;
  float param4 = 0;
  float param5 = 0;
  float param6 = 0;
  float param7 = 0;

  friend bool operator==(const CommandLong&, const CommandLong&) = default;
};

/// COMMAND_ACK (77, common.xml): the answer to a COMMAND_LONG.
struct CommandAck {
  static constexpr std::uint32_t kId = 77;
  static constexpr std::string_view kName = "COMMAND_ACK";
  static constexpr std::uint8_t kCrcExtra = 143;

  std::uint16_t command = 0;  ///< MAV_CMD
  std::uint8_t result = 0;    ///< MAV_RESULT
  // Extensions (MAVLink 2 only).
  std::uint8_t progress = 0;          ///< % when result is IN_PROGRESS; UINT8_MAX unknown
  std::int32_t result_param2 = 0;     ///< command-specific
  std::uint8_t target_system = 0;     ///< who sent the command
  std::uint8_t target_component = 0;  ///< who sent the command

  friend bool operator==(const CommandAck&, const CommandAck&) = default;
};

/// SET_POSITION_TARGET_LOCAL_NED (84, common.xml): a position, velocity,
/// acceleration or yaw set-point; type_mask says which parts to ignore.
struct SetPositionTargetLocalNed {
  static constexpr std::uint32_t kId = 84;
  static constexpr std::string_view kName = "SET_POSITION_TARGET_LOCAL_NED";
  static constexpr std::uint8_t kCrcExtra = 143;

  std::uint32_t time_boot_ms = 0;  ///< ms since boot
  std::uint8_t target_system = 0;
  std::uint8_t target_component = 0;
  std::uint8_t coordinate_frame =
      0;  ///< MAV_FRAME (LOCAL_NED 1, LOCAL_OFFSET_NED 7, BODY_NED 8, BODY_OFFSET_NED 9)
  std::uint16_t type_mask = 0;  ///< POSITION_TARGET_TYPEMASK bits
  float x = 0;                  ///< m
  float y = 0;                  ///< m
  float z = 0;                  ///< m (down)
  float vx = 0;                 ///< m/s
  float vy = 0;                 ///< m/s
  float vz = 0;                 ///< m/s (down)
  float afx = 0;                ///< m/s² (N with kForceSet)
  float afy = 0;                ///< m/s² (N with kForceSet)
  float afz = 0;                ///< m/s² (N with kForceSet)
  float yaw = 0;                ///< rad
  float yaw_rate = 0;           ///< rad/s

  friend bool operator==(const SetPositionTargetLocalNed&,
                         const SetPositionTargetLocalNed&) = default;
};

/// POSITION_TARGET_LOCAL_NED (85, common.xml): the set-point the vehicle is
/// following, as SET_POSITION_TARGET_LOCAL_NED without the target ids.
struct PositionTargetLocalNed {
  static constexpr std::uint32_t kId = 85;
  static constexpr std::string_view kName = "POSITION_TARGET_LOCAL_NED";
  static constexpr std::uint8_t kCrcExtra = 140;

  std::uint32_t time_boot_ms = 0;     ///< ms since boot
  std::uint8_t coordinate_frame = 0;  ///< MAV_FRAME
  std::uint16_t type_mask = 0;        ///< POSITION_TARGET_TYPEMASK bits
  float x = 0;                        ///< m
  float y = 0;                        ///< m
  float z = 0;                        ///< m (down)
  float vx = 0;                       ///< m/s
  float vy = 0;                       ///< m/s
  float vz = 0;                       ///< m/s (down)
  float afx = 0;                      ///< m/s² (N with kForceSet)
  float afy = 0;                      ///< m/s² (N with kForceSet)
  float afz = 0;                      ///< m/s² (N with kForceSet)
  float yaw = 0;                      ///< rad
  float yaw_rate = 0;                 ///< rad/s

  friend bool operator==(const PositionTargetLocalNed&, const PositionTargetLocalNed&) = default;
};

/// HOME_POSITION (242, common.xml): where the vehicle returns to.
struct HomePosition {
  static constexpr std::uint32_t kId = 242;
  static constexpr std::string_view kName = "HOME_POSITION";
  static constexpr std::uint8_t kCrcExtra = 104;

  std::int32_t latitude = 0;   ///< degE7
  std::int32_t longitude = 0;  ///< degE7
  std::int32_t altitude = 0;   ///< mm above MSL, positive up
  float x = 0;                 ///< m, local NED
  float y = 0;                 ///< m, local NED
  float z = 0;                 ///< m, local NED (down)
  std::array<float, 4> q{};    ///< world-to-surface-normal quaternion (w, x, y, z)
  float approach_x = 0;        ///< m, local NED
  float approach_y = 0;        ///< m, local NED
  float approach_z = 0;        ///< m, local NED
  // Extension (MAVLink 2 only).
  std::uint64_t time_usec = 0;  ///< us, UNIX epoch or since boot; 0: unknown

  friend bool operator==(const HomePosition&, const HomePosition&) = default;
};

/// EXTENDED_SYS_STATE (245, common.xml): landed and VTOL state.
struct ExtendedSysState {
  static constexpr std::uint32_t kId = 245;
  static constexpr std::string_view kName = "EXTENDED_SYS_STATE";
  static constexpr std::uint8_t kCrcExtra = 130;

  std::uint8_t vtol_state = 0;    ///< MAV_VTOL_STATE
  std::uint8_t landed_state = 0;  ///< MAV_LANDED_STATE

  friend bool operator==(const ExtendedSysState&, const ExtendedSysState&) = default;
};

/// ADSB_VEHICLE (246, common.xml): a traffic report from an ADS-B receiver.
struct AdsbVehicle {
  static constexpr std::uint32_t kId = 246;
  static constexpr std::string_view kName = "ADSB_VEHICLE";
  static constexpr std::uint8_t kCrcExtra = 184;

  std::uint32_t ICAO_address =
      0;  ///< 24-bit ICAO address NOLINT(readability-identifier-naming): the XML's name
  std::int32_t lat = 0;            ///< degE7
  std::int32_t lon = 0;            ///< degE7
  std::uint8_t altitude_type = 0;  ///< ADSB_ALTITUDE_TYPE
  std::int32_t altitude = 0;       ///< mm above MSL
  std::uint16_t heading = 0;       ///< cdeg, course over ground
  std::uint16_t hor_velocity = 0;  ///< cm/s
  std::int16_t ver_velocity = 0;   ///< cm/s, positive up
  std::array<char, 9> callsign{};  ///< 8 characters + NUL (not NUL-terminated when 9 used)
  std::uint8_t emitter_type = 0;   ///< ADSB_EMITTER_TYPE
  std::uint8_t tslc = 0;           ///< s since last communication
  std::uint16_t flags = 0;         ///< ADSB_FLAGS bits
  std::uint16_t squawk = 0;        ///< the code's digits as a decimal number (7700)

  friend bool operator==(const AdsbVehicle&, const AdsbVehicle&) = default;
};

}  // namespace wellclear::mavlink
