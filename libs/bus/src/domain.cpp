#include "wellclear/bus/domain.hpp"

namespace wellclear::bus {

Plot ToBusPlot(const sim::RadarPlot& plot) {
  Plot out;
  out.sensor_id = plot.sensor_id;
  out.stamp_ns = plot.stamp_ns;
  out.position = plot.position;
  out.covariance = plot.covariance;
  out.external_id = plot.external_id;
  out.has_altitude = plot.altitude_m.has_value();
  out.altitude_m = plot.altitude_m.value_or(0.0);
  out.category = plot.category;
  return out;
}

tracking::Plot FromBusPlot(const Plot& plot) {
  tracking::Plot out;
  out.sensor_id = plot.sensor_id;
  out.stamp_ns = plot.stamp_ns;
  out.source = plot.external_id.empty() ? TrackSource::kRadar : TrackSource::kAdsb;
  out.position = plot.position;
  out.covariance = plot.covariance;
  out.external_id = plot.external_id;
  if (plot.has_altitude) {
    out.altitude_m = plot.altitude_m;
    out.altitude_source = AltitudeSource::kGeometric;  // a simulated sensor's: the truth
  }
  out.category = plot.category;
  return out;
}

Track ToBusTrack(const tracking::Track& track) {
  Track out;
  out.track_id = track.track_id;
  out.stamp_ns = track.stamp_ns;
  out.source = track.source;
  out.external_id = track.external_id;
  out.callsign = track.callsign;
  out.position = track.position;
  out.velocity = track.velocity;
  out.position_covariance = track.position_covariance;
  out.radius_m = track.radius_m;
  out.altitude_m = track.altitude_m.value_or(0.0);
  out.has_altitude = track.altitude_m.has_value();
  out.vertical_speed_mps = track.altitude_m ? track.vertical_speed_mps : 0.0;
  out.altitude_source = track.altitude_m ? track.altitude_source : AltitudeSource::kUnknown;
  out.category = track.category;
  out.status = track.status;
  out.quality = track.quality;
  out.source_stamp_ns = track.source_stamp_ns;
  out.operator_known = track.operator_position.has_value();
  out.operator_position = track.operator_position.value_or(Vec2::Zero());
  return out;
}

}  // namespace wellclear::bus
