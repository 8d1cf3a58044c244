#pragma once

// Sample values of every message, shared by the unit test, the peer test,
// the fuzzer's seed generator and the benchmark. Full(): every field non-zero
// (no truncation on the wire). TrailingZeros(): the last fields in wire order
// zero, so that MAVLink 2 truncates the payload.

#include <tuple>

#include "wellclear/mavlink/codec.hpp"

namespace wellclear::mavlink::testing {

inline std::tuple<Heartbeat, SysStatus, LocalPositionNed, GlobalPositionInt, GpsGlobalOrigin,
                  CommandLong, CommandAck, SetPositionTargetLocalNed, PositionTargetLocalNed,
                  HomePosition, ExtendedSysState, AdsbVehicle>
Full() {
  return {
      Heartbeat{.type = mav_type::kQuadrotor,
                .autopilot = mav_autopilot::kPx4,
                .base_mode = mav_mode_flag::kSafetyArmed | mav_mode_flag::kCustomModeEnabled,
                .custom_mode = 0x06040000,
                .system_status = mav_state::kActive,
                .mavlink_version = kMavlinkVersion},
      SysStatus{.onboard_control_sensors_present = 0x1234ABCD,
                .onboard_control_sensors_enabled = 0x0000FFFF,
                .onboard_control_sensors_health = 0xFFFF0000,
                .load = 523,
                .voltage_battery = 16'200,
                .current_battery = -1,
                .battery_remaining = 87,
                .drop_rate_comm = 12,
                .errors_comm = 3,
                .errors_count1 = 1,
                .errors_count2 = 2,
                .errors_count3 = 65'535,
                .errors_count4 = 4,
                .onboard_control_sensors_present_extended = 1,
                .onboard_control_sensors_enabled_extended = 1,
                .onboard_control_sensors_health_extended = 0x80000001},
      LocalPositionNed{.time_boot_ms = 123'456,
                       .x = 12.5F,
                       .y = -3.25F,
                       .z = -30.0625F,
                       .vx = 1.1F,
                       .vy = -0.3F,
                       .vz = 1e-7F},
      GlobalPositionInt{.time_boot_ms = 4'000'000'000U,
                        .lat = 473'977'418,
                        .lon = -1'224'572'000,
                        .alt = 488'123,
                        .relative_alt = 30'000,
                        .vx = -250,
                        .vy = 125,
                        .vz = -32'768,
                        .hdg = 35'999},
      GpsGlobalOrigin{.latitude = -337'000'000,
                      .longitude = 1'512'000'000,
                      .altitude = -12,
                      .time_usec = 0x0102030405060708ULL},  // the wire's last byte non-zero
      CommandLong{.target_system = 1,
                  .target_component = 1,
                  .command = mav_cmd::kSetMessageInterval,
                  .confirmation = 255,
                  .param1 = 32,
                  .param2 = 100'000,
                  .param3 = -1,
                  .param4 = 0.5F,
                  .param5 = 3.4028235e38F,
                  .param6 = -1.17549435e-38F,
                  .param7 = 7},
      CommandAck{.command = mav_cmd::kComponentArmDisarm,
                 .result = mav_result::kInProgress,
                 .progress = 50,
                 .result_param2 = -123'456,
                 .target_system = 255,
                 .target_component = 190},
      SetPositionTargetLocalNed{.time_boot_ms = 99,
                                .target_system = 1,
                                .target_component = 1,
                                .coordinate_frame = mav_frame::kLocalNed,
                                .type_mask = position_target_typemask::kVelocityOnly,
                                .x = 1,
                                .y = 2,
                                .z = -3,
                                .vx = 4.5F,
                                .vy = -5.5F,
                                .vz = 0.25F,
                                .afx = 0.125F,
                                .afy = -0.0625F,
                                .afz = 9.80665F,
                                .yaw = 3.14159274F,
                                .yaw_rate = -0.7F},
      PositionTargetLocalNed{.time_boot_ms = 100,
                             .coordinate_frame = mav_frame::kLocalNed,
                             .type_mask = position_target_typemask::kVelocityOnly,
                             .x = -1,
                             .y = -2,
                             .z = 3,
                             .vx = -4.5F,
                             .vy = 5.5F,
                             .vz = -0.25F,
                             .afx = 1,
                             .afy = 2,
                             .afz = 3,
                             .yaw = -1.5F,
                             .yaw_rate = 0.1F},
      HomePosition{.latitude = 473'977'418,
                   .longitude = 85'455'940,
                   .altitude = 488'000,
                   .x = 0.5F,
                   .y = -0.5F,
                   .z = 0.1F,
                   .q = {1, 0.001F, -0.002F, 0.7071068F},
                   .approach_x = 10,
                   .approach_y = 20,
                   .approach_z = -30,
                   .time_usec = 0xFFFFFFFFFFFFFFFFULL},
      ExtendedSysState{.vtol_state = mav_vtol_state::kMc, .landed_state = mav_landed_state::kInAir},
      AdsbVehicle{.ICAO_address = 0xABCDEF,
                  .lat = 515'000'000,
                  .lon = -1'000'000,
                  .altitude_type = adsb_altitude_type::kGeometric,
                  .altitude = 10'668'000,
                  .heading = 27'000,
                  .hor_velocity = 23'000,
                  .ver_velocity = -512,
                  .callsign = {'B', 'A', 'W', '1', '2', '3', ' ', ' ', '\0'},
                  .emitter_type = 3,
                  .tslc = 1,
                  .flags = adsb_flags::kValidCoords | adsb_flags::kValidAltitude |
                           adsb_flags::kValidCallsign,
                  .squawk = 7700}};
}

inline auto TrailingZeros() {
  auto messages = Full();
  auto& [heartbeat, sys_status, local, global, origin, command, ack, set_target, target, home,
         extended, adsb] = messages;
  heartbeat.mavlink_version = 0;  // wire-last byte
  heartbeat.system_status = 0;
  sys_status.onboard_control_sensors_present_extended = 0;  // extensions zero
  sys_status.onboard_control_sensors_enabled_extended = 0;
  sys_status.onboard_control_sensors_health_extended = 0;
  local.vz = 0;
  local.vy = 0;
  global.hdg = 0;
  origin.time_usec = 0;  // the extension: the 12-byte MAVLink 1 payload remains
  command.confirmation = 0;
  command.target_component = 0;
  ack.progress = 0;  // all four extensions zero: 3 bytes remain
  ack.result_param2 = 0;
  ack.target_system = 0;
  ack.target_component = 0;
  set_target.coordinate_frame = 0;
  target.coordinate_frame = 0;
  target.type_mask = 0;
  home.time_usec = 0;
  home.approach_z = 0;
  extended.landed_state = 0;
  extended.vtol_state = 0;  // all zero: the one byte MAVLink 2 always keeps
  adsb.tslc = 0;
  adsb.emitter_type = 0;
  adsb.callsign = {'N', '1', '\0'};
  return messages;
}

}  // namespace wellclear::mavlink::testing
