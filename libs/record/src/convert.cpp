#include "wellclear/record/convert.hpp"

#include <array>
#include <cstddef>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>

namespace wellclear::record {
namespace {

void Set(pb::Vec2& out, const Vec2& v) {
  out.set_x(v.x());
  out.set_y(v.y());
}

Vec2 Get(const pb::Vec2& v) { return {v.x(), v.y()}; }

void Set(pb::Mat2& out, const Mat2& m) {
  out.set_xx(m(0, 0));
  out.set_xy(m(0, 1));
  out.set_yx(m(1, 0));
  out.set_yy(m(1, 1));
}

Mat2 Get(const pb::Mat2& m) {
  Mat2 out;
  out << m.xx(), m.xy(), m.yx(), m.yy();
  return out;
}

/// The domain enumerator of a Protobuf enum value; both have the IDL's
/// values, so only the range needs checking.
template <typename E, std::size_t N>
Result<E> Enum(int value, const std::array<std::string_view, N>& names, const char* field) {
  if (value < 0 || static_cast<std::size_t>(value) >= names.size()) {
    return Error{std::string(field) + ": unknown enumerator " + std::to_string(value)};
  }
  return static_cast<E>(value);
}

template <typename P, typename E>
P ToEnum(E value) {
  return static_cast<P>(static_cast<std::underlying_type_t<E>>(value));
}

}  // namespace

pb::VehicleState ToProto(const VehicleState& m) {
  pb::VehicleState p;
  p.set_vehicle_id(m.vehicle_id);
  p.set_stamp_ns(m.stamp_ns);
  Set(*p.mutable_position(), m.position);
  Set(*p.mutable_velocity(), m.velocity);
  Set(*p.mutable_command(), m.command);
  p.set_max_speed_mps(m.max_speed_mps);
  p.set_gain_l(m.gain_l);
  p.set_safety_radius_m(m.safety_radius_m);
  p.set_avoidance_radius_m(m.avoidance_radius_m);
  p.set_mode(ToEnum<pb::VehicleMode>(m.mode));
  p.set_waypoint_index(m.waypoint_index);
  p.set_nearest_obstacle_id(m.nearest_obstacle_id);
  p.set_nearest_clearance_m(m.nearest_clearance_m);
  p.set_source_stamp_ns(m.source_stamp_ns);
  return p;
}

Result<VehicleState> FromProto(const pb::VehicleState& p) {
  const Result<VehicleMode> mode =
      Enum<VehicleMode>(p.mode(), kVehicleModeNames, "vehicle_state.mode");
  if (!mode) return mode.error();
  VehicleState m;
  m.vehicle_id = p.vehicle_id();
  m.stamp_ns = p.stamp_ns();
  m.position = Get(p.position());
  m.velocity = Get(p.velocity());
  m.command = Get(p.command());
  m.max_speed_mps = p.max_speed_mps();
  m.gain_l = p.gain_l();
  m.safety_radius_m = p.safety_radius_m();
  m.avoidance_radius_m = p.avoidance_radius_m();
  m.mode = mode.value();
  m.waypoint_index = p.waypoint_index();
  m.nearest_obstacle_id = p.nearest_obstacle_id();
  m.nearest_clearance_m = p.nearest_clearance_m();
  m.source_stamp_ns = p.source_stamp_ns();
  return m;
}

pb::Mission ToProto(const Mission& m) {
  pb::Mission p;
  p.set_vehicle_id(m.vehicle_id);
  p.set_stamp_ns(m.stamp_ns);
  for (const Vec2& w : m.waypoints) Set(*p.add_waypoints(), w);
  p.set_speed_limit_mps(m.speed_limit_mps);
  p.set_revision(m.revision);
  return p;
}

Result<Mission> FromProto(const pb::Mission& p) {
  Mission m;
  m.vehicle_id = p.vehicle_id();
  m.stamp_ns = p.stamp_ns();
  m.waypoints.reserve(static_cast<std::size_t>(p.waypoints_size()));
  for (const pb::Vec2& w : p.waypoints()) m.waypoints.push_back(Get(w));
  m.speed_limit_mps = p.speed_limit_mps();
  m.revision = p.revision();
  return m;
}

pb::Plot ToProto(const Plot& m) {
  pb::Plot p;
  p.set_sensor_id(m.sensor_id);
  p.set_stamp_ns(m.stamp_ns);
  Set(*p.mutable_position(), m.position);
  Set(*p.mutable_covariance(), m.covariance);
  p.set_external_id(m.external_id);
  p.set_has_altitude(m.has_altitude);
  p.set_altitude_m(m.altitude_m);
  return p;
}

Result<Plot> FromProto(const pb::Plot& p) {
  Plot m;
  m.sensor_id = p.sensor_id();
  m.stamp_ns = p.stamp_ns();
  m.position = Get(p.position());
  m.covariance = Get(p.covariance());
  m.external_id = p.external_id();
  m.has_altitude = p.has_altitude();
  m.altitude_m = p.altitude_m();
  return m;
}

pb::Track ToProto(const Track& m) {
  pb::Track p;
  p.set_track_id(m.track_id);
  p.set_stamp_ns(m.stamp_ns);
  p.set_source(ToEnum<pb::TrackSource>(m.source));
  p.set_external_id(m.external_id);
  p.set_callsign(m.callsign);
  Set(*p.mutable_position(), m.position);
  Set(*p.mutable_velocity(), m.velocity);
  Set(*p.mutable_position_covariance(), m.position_covariance);
  p.set_radius_m(m.radius_m);
  p.set_altitude_m(m.altitude_m);
  p.set_status(ToEnum<pb::TrackStatus>(m.status));
  p.set_quality(m.quality);
  p.set_source_stamp_ns(m.source_stamp_ns);
  return p;
}

Result<Track> FromProto(const pb::Track& p) {
  const Result<TrackSource> source =
      Enum<TrackSource>(p.source(), kTrackSourceNames, "track.source");
  if (!source) return source.error();
  const Result<TrackStatus> status =
      Enum<TrackStatus>(p.status(), kTrackStatusNames, "track.status");
  if (!status) return status.error();
  Track m;
  m.track_id = p.track_id();
  m.stamp_ns = p.stamp_ns();
  m.source = source.value();
  m.external_id = p.external_id();
  m.callsign = p.callsign();
  m.position = Get(p.position());
  m.velocity = Get(p.velocity());
  m.position_covariance = Get(p.position_covariance());
  m.radius_m = p.radius_m();
  m.altitude_m = p.altitude_m();
  m.status = status.value();
  m.quality = p.quality();
  m.source_stamp_ns = p.source_stamp_ns();
  return m;
}

pb::ConflictAlert ToProto(const ConflictAlert& m) {
  pb::ConflictAlert p;
  p.set_first_id(m.first_id);
  p.set_second_id(m.second_id);
  p.set_level(ToEnum<pb::AlertLevel>(m.level));
  p.set_distance_m(m.distance_m);
  p.set_filtered_distance_m(m.filtered_distance_m);
  p.set_time_to_cpa_s(m.time_to_cpa_s);
  p.set_distance_at_cpa_m(m.distance_at_cpa_m);
  p.set_since_ns(m.since_ns);
  p.set_stamp_ns(m.stamp_ns);
  return p;
}

Result<ConflictAlert> FromProto(const pb::ConflictAlert& p) {
  const Result<AlertLevel> level = Enum<AlertLevel>(p.level(), kAlertLevelNames, "conflict.level");
  if (!level) return level.error();
  ConflictAlert m;
  m.first_id = p.first_id();
  m.second_id = p.second_id();
  m.level = level.value();
  m.distance_m = p.distance_m();
  m.filtered_distance_m = p.filtered_distance_m();
  m.time_to_cpa_s = p.time_to_cpa_s();
  m.distance_at_cpa_m = p.distance_at_cpa_m();
  m.since_ns = p.since_ns();
  m.stamp_ns = p.stamp_ns();
  return m;
}

pb::TruthState ToProto(const TruthState& m) {
  pb::TruthState p;
  p.set_object_id(m.object_id);
  p.set_stamp_ns(m.stamp_ns);
  Set(*p.mutable_position(), m.position);
  Set(*p.mutable_velocity(), m.velocity);
  p.set_radius_m(m.radius_m);
  return p;
}

Result<TruthState> FromProto(const pb::TruthState& p) {
  TruthState m;
  m.object_id = p.object_id();
  m.stamp_ns = p.stamp_ns();
  m.position = Get(p.position());
  m.velocity = Get(p.velocity());
  m.radius_m = p.radius_m();
  return m;
}

pb::ServiceStatus ToProto(const ServiceStatus& m) {
  pb::ServiceStatus p;
  p.set_service_id(m.service_id);
  p.set_kind(m.kind);
  p.set_state(ToEnum<pb::ServiceState>(m.state));
  p.set_detail(m.detail);
  p.set_start_stamp_ns(m.start_stamp_ns);
  p.set_stamp_ns(m.stamp_ns);
  for (const StatusCounter& c : m.counters) {
    pb::Counter* counter = p.add_counters();
    counter->set_name(c.name);
    counter->set_value(c.value);
  }
  return p;
}

Result<ServiceStatus> FromProto(const pb::ServiceStatus& p) {
  const Result<ServiceState> state =
      Enum<ServiceState>(p.state(), kServiceStateNames, "status.state");
  if (!state) return state.error();
  ServiceStatus m;
  m.service_id = p.service_id();
  m.kind = p.kind();
  m.state = state.value();
  m.detail = p.detail();
  m.start_stamp_ns = p.start_stamp_ns();
  m.stamp_ns = p.stamp_ns();
  m.counters.reserve(static_cast<std::size_t>(p.counters_size()));
  for (const pb::Counter& c : p.counters()) m.counters.push_back({c.name(), c.value()});
  return m;
}

pb::Entry ToProto(const RecordedEntry& entry) {
  pb::Entry p;
  p.set_topic(entry.topic);
  p.set_receive_time_ns(entry.receive_time_ns);
  std::visit(
      [&p](const auto& m) {
        using T = std::decay_t<decltype(m)>;
        if constexpr (std::is_same_v<T, VehicleState>) *p.mutable_vehicle_state() = ToProto(m);
        if constexpr (std::is_same_v<T, Mission>) *p.mutable_mission() = ToProto(m);
        if constexpr (std::is_same_v<T, Plot>) *p.mutable_plot() = ToProto(m);
        if constexpr (std::is_same_v<T, Track>) *p.mutable_track() = ToProto(m);
        if constexpr (std::is_same_v<T, ConflictAlert>) *p.mutable_conflict() = ToProto(m);
        if constexpr (std::is_same_v<T, TruthState>) *p.mutable_truth() = ToProto(m);
        if constexpr (std::is_same_v<T, ServiceStatus>) *p.mutable_status() = ToProto(m);
      },
      entry.sample);
  return p;
}

namespace {

/// The entry with `sample`, or the sample's conversion error.
template <typename T>
Result<RecordedEntry> WithSample(const pb::Entry& p, Result<T> sample) {
  if (!sample) return sample.error();
  return RecordedEntry{p.topic(), p.receive_time_ns(), std::move(sample).value()};
}

}  // namespace

Result<RecordedEntry> FromProto(const pb::Entry& p) {
  switch (p.sample_case()) {
    case pb::Entry::kVehicleState:
      return WithSample(p, FromProto(p.vehicle_state()));
    case pb::Entry::kMission:
      return WithSample(p, FromProto(p.mission()));
    case pb::Entry::kPlot:
      return WithSample(p, FromProto(p.plot()));
    case pb::Entry::kTrack:
      return WithSample(p, FromProto(p.track()));
    case pb::Entry::kConflict:
      return WithSample(p, FromProto(p.conflict()));
    case pb::Entry::kTruth:
      return WithSample(p, FromProto(p.truth()));
    case pb::Entry::kStatus:
      return WithSample(p, FromProto(p.status()));
    case pb::Entry::SAMPLE_NOT_SET:
      break;
  }
  return Error{"entry on '" + p.topic() + "' holds no sample"};
}

pb::Header ToProto(const RecordingHeader& header) {
  pb::Header p;
  p.set_format_version(header.format_version);
  if (header.origin) {
    pb::GeodeticOrigin* origin = p.mutable_origin();
    origin->set_latitude_deg(header.origin->latitude_deg);
    origin->set_longitude_deg(header.origin->longitude_deg);
    origin->set_height_m(header.origin->height_m);
  }
  p.set_description(header.description);
  p.set_start_time_ns(header.start_time_ns);
  return p;
}

RecordingHeader FromProto(const pb::Header& p) {
  RecordingHeader header;
  header.format_version = p.format_version();
  if (p.has_origin()) {
    header.origin = GeodeticOrigin{p.origin().latitude_deg(), p.origin().longitude_deg(),
                                   p.origin().height_m()};
  }
  header.description = p.description();
  header.start_time_ns = p.start_time_ns();
  return header;
}

}  // namespace wellclear::record
