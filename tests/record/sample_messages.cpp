#include "sample_messages.hpp"

namespace wellclear::record::testing {
namespace {

Mat2 Matrix(double xx, double xy, double yx, double yy) {
  Mat2 m;
  m << xx, xy, yx, yy;
  return m;
}

}  // namespace

VehicleState SampleVehicleState() {
  VehicleState m;
  m.vehicle_id = "uav-7";
  m.stamp_ns = 1'797'286'380'883'180'665;
  m.position = {-30.25, 1.0 / 3.0};
  m.velocity = {5.5, -0.125};
  m.command = {6.0, -1e-9};
  m.max_speed_mps = 6.5;
  m.gain_l = 5.25;
  m.safety_radius_m = 5.125;
  m.avoidance_radius_m = 7.75;
  m.mode = VehicleMode::kAvoiding;
  m.waypoint_index = 3;
  m.nearest_obstacle_id = "track-12";
  m.nearest_clearance_m = 2.0 / 7.0;
  return m;
}

Mission SampleMission() {
  Mission m;
  m.vehicle_id = "uav-7";
  m.stamp_ns = 1'797'286'380'000'000'001;
  m.waypoints = {{30.0, 0.0}, {30.0, 40.5}, {-1e6, 1e-6}};
  m.speed_limit_mps = 4.0;
  m.revision = 17;
  return m;
}

Plot SamplePlot() {
  Plot m;
  m.sensor_id = "radar-north";
  m.stamp_ns = 1'797'286'380'123'456'789;
  m.position = {1234.5, -987.25};
  m.covariance = Matrix(4.0, 0.5, 0.25, 9.0);
  m.external_id = "4ca7b3";
  m.has_altitude = true;
  m.altitude_m = 152.4;
  return m;
}

Track SampleTrack() {
  Track m;
  m.track_id = "T42";
  m.stamp_ns = 1'797'286'381'000'000'000;
  m.source = TrackSource::kAdsb;
  m.external_id = "4ca7b3";
  m.callsign = "EIN123";
  m.position = {250.0, -75.5};
  m.velocity = {-12.0, 3.25};
  m.position_covariance = Matrix(2.0, -0.5, -0.75, 3.0);
  m.radius_m = 30.0;
  m.altitude_m = 300.5;
  m.status = TrackStatus::kCoasting;
  m.quality = 0.875;
  return m;
}

ConflictAlert SampleConflictAlert() {
  ConflictAlert m;
  m.first_id = "T42";
  m.second_id = "uav-7";
  m.level = AlertLevel::kConflict;
  m.distance_m = 12.5;
  m.filtered_distance_m = 11.0;
  m.time_to_cpa_s = 3.5;
  m.distance_at_cpa_m = 4.25;
  m.since_ns = 1'797'286'379'000'000'000;
  m.stamp_ns = 1'797'286'381'500'000'000;
  return m;
}

TruthState SampleTruthState() {
  TruthState m;
  m.object_id = "goose-1";
  m.stamp_ns = 1'797'286'381'250'000'000;
  m.position = {0.0625, 30.0};
  m.velocity = {0.0, -5.0};
  m.radius_m = 10.0;
  return m;
}

ServiceStatus SampleServiceStatus() {
  ServiceStatus m;
  m.service_id = "tracker-1";
  m.kind = "tracker";
  m.state = ServiceState::kDegraded;
  m.detail = "plots out of time order";
  m.start_stamp_ns = 1'797'286'300'000'000'000;
  m.stamp_ns = 1'797'286'382'000'000'000;
  m.counters = {{"plot.received", 1234}, {"plot.rejected", -1}};
  return m;
}

std::vector<RecordedEntry> SampleEntries() {
  const StampNs t0 = 1'797'286'390'000'000'000;
  return {
      {"wellclear/vehicle_state", t0, SampleVehicleState()},
      {"wellclear/mission", t0 + 1, SampleMission()},
      {"wellclear/plot", t0 + 2, SamplePlot()},
      {"wellclear/track", t0 + 3, SampleTrack()},
      {"wellclear/conflict", t0 + 4, SampleConflictAlert()},
      {"wellclear/truth", t0 + 5, SampleTruthState()},
      {"wellclear/status", t0 + 6, SampleServiceStatus()},
  };
}

}  // namespace wellclear::record::testing
