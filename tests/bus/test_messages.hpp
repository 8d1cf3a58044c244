#pragma once

// One message of each topic type with every field set to a value different
// from its default, so that a conversion that drops or swaps a field fails.

#include <gtest/gtest.h>
#include <tuple>

#include "wellclear/core/messages.hpp"

namespace wellclear::bus::testing {

inline VehicleState FullVehicleState() {
  VehicleState m;
  m.vehicle_id = "uav-7";
  m.stamp_ns = 1'700'000'000'123'456'789;
  m.position = {120.5, -42.25};
  m.velocity = {3.5, -1.25};
  m.command = {4.0, -2.0};
  m.max_speed_mps = 6.0;
  m.gain_l = 5.0;
  m.safety_radius_m = 5.0;
  m.avoidance_radius_m = 7.5;
  m.mode = VehicleMode::kAvoiding;
  m.waypoint_index = 3;
  m.nearest_obstacle_id = "track-12";
  m.nearest_clearance_m = 14.75;
  m.source_stamp_ns = 1'700'000'000'100'000'007;
  m.altitude_m = 30.5;
  m.vertical_speed_mps = -0.75;
  m.safety_half_height_m = 10.0;
  m.avoidance_half_height_m = 20.0;
  return m;
}

inline Mission FullMission() {
  Mission m;
  m.vehicle_id = "uav-7";
  m.stamp_ns = 1'700'000'000'000'000'001;
  m.waypoints = {{0.0, 0.0}, {100.0, 50.0}, {-250.5, 1000.25}};
  m.speed_limit_mps = 4.5;
  m.revision = 9;
  return m;
}

inline Plot FullPlot() {
  Plot m;
  m.sensor_id = "radar-north";
  m.stamp_ns = 1'700'000'000'000'000'002;
  m.position = {-300.0, 812.5};
  m.covariance << 4.0, 0.5, 0.25, 9.0;
  m.external_id = "3c6444";
  m.has_altitude = true;
  m.altitude_m = 120.0;
  m.category = ObjectCategory::kRotorcraft;
  return m;
}

inline Track FullTrack() {
  Track m;
  m.track_id = "track-12";
  m.stamp_ns = 1'700'000'000'000'000'003;
  m.source = TrackSource::kAdsb;
  m.external_id = "3c6444";
  m.callsign = "DLH4AB";
  m.position = {1500.0, -2200.0};
  m.velocity = {-60.0, 45.0};
  m.position_covariance << 25.0, 1.5, 1.25, 36.0;
  m.radius_m = 40.0;
  m.altitude_m = 300.0;
  m.status = TrackStatus::kCoasting;
  m.quality = 0.875;
  m.source_stamp_ns = 1'700'000'000'000'000'002;
  m.operator_known = true;
  m.operator_position = {-120.5, 44.25};
  m.has_altitude = true;
  m.vertical_speed_mps = 2.5;
  m.altitude_source = AltitudeSource::kPressure;
  m.category = ObjectCategory::kMannedAircraft;
  return m;
}

inline ConflictAlert FullConflictAlert() {
  ConflictAlert m;
  m.first_id = "track-12";
  m.second_id = "uav-7";
  m.level = AlertLevel::kWarning;
  m.distance_m = 52.5;
  m.filtered_distance_m = 48.25;
  m.time_to_cpa_s = 3.5;
  m.distance_at_cpa_m = 11.0;
  m.since_ns = 1'700'000'000'000'000'004;
  m.stamp_ns = 1'700'000'000'000'000'005;
  m.vertical_distance_m = 65.0;
  m.time_to_loss_of_well_clear_s = 12.5;
  m.profile = WellClearProfile::kDo365b;
  return m;
}

inline TruthState FullTruthState() {
  TruthState m;
  m.object_id = "bird-3";
  m.stamp_ns = 1'700'000'000'000'000'006;
  m.position = {10.0, 20.0};
  m.velocity = {-5.0, 2.5};
  m.radius_m = 2.0;
  return m;
}

inline ServiceStatus FullServiceStatus() {
  ServiceStatus m;
  m.service_id = "agent-uav-7";
  m.kind = "agent";
  m.state = ServiceState::kDegraded;
  m.detail = "no tracks for 5 s";
  m.start_stamp_ns = 1'700'000'000'000'000'007;
  m.stamp_ns = 1'700'000'000'000'000'008;
  m.counters = {{"track.received", 42}, {"track.rejected", 3}, {"empty", 0}};
  return m;
}

/// Full<T>(): the message above of type T, for typed tests (each FullX is
/// the one function above that returns an X).
template <typename T>
T Full() {
  constexpr auto kMakers = std::make_tuple(&FullVehicleState, &FullMission, &FullPlot, &FullTrack,
                                           &FullConflictAlert, &FullTruthState, &FullServiceStatus);
  return std::get<T (*)()>(kMakers)();
}

/// The seven topic message types, for TYPED_TEST_SUITE.
using AllTopicTypes =
    ::testing::Types<VehicleState, Mission, Plot, Track, ConflictAlert, TruthState, ServiceStatus>;

}  // namespace wellclear::bus::testing
