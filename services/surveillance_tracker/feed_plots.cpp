#include "feed_plots.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include "wellclear/geo/altitude.hpp"
#include "wellclear/geo/radar_polar.hpp"
#include "wellclear/geo/units.hpp"

namespace wellclear::surveillance {
namespace {

// [048] 040: RHO in NM; the stretch from slant to ground range is capped
// (a target nearly overhead has no meaningful ground range direction).
constexpr double kMaxGroundStretch = 10.0;
// EPU (95 % horizontal position bound) of NACp 1..11, m: < 10, 4, 2, 1,
// 0.5, 0.3, 0.1, 0.05 NM, then < 30, 10, 3 m (the NACp categories of RTCA
// DO-260B and ICAO Doc 9871, which ADS-B operational status, aircraft.json
// `nac_p`, GDL 90 and I021/090 carry). NACp 0: unknown.
constexpr std::array<double, 12> kNacpEpuM = {0.0,   18520.0, 7408.0, 3704.0, 1852.0, 926.0,
                                              555.6, 185.2,   92.6,   30.0,   10.0,   3.0};

StampNs RecordStamp(const std::optional<double>& time_of_day_s, StampNs received_ns) {
  return time_of_day_s ? StampFromTimeOfDay(*time_of_day_s, received_ns) : received_ns;
}

}  // namespace

std::optional<double> NacpSigmaM(std::optional<int> nac_p) {
  if (!nac_p || *nac_p <= 0 || *nac_p >= static_cast<int>(kNacpEpuM.size())) return std::nullopt;
  return kNacpEpuM[static_cast<std::size_t>(*nac_p)] / feeds::kRemoteIdCircular95;
}

FeedPlacement::FeedPlacement(const FeedOptions& options)
    : frame(options.origin),
      layer(options.altitude_layer),
      sigma_m(options.position_sigma_m),
      velocity_sigma_mps(options.velocity_sigma_mps),
      qnh_hpa(options.qnh_hpa),
      geoid_undulation_m(options.geoid_undulation_m.value_or(0.0)) {}

std::optional<double> FeedPlacement::FromPressureAltitude(double pressure_altitude_m) const {
  if (!(pressure_altitude_m >= geo::kMinPressureAltitudeM &&
        pressure_altitude_m <= geo::kMaxPressureAltitudeM)) {
    return std::nullopt;
  }
  const double msl = geo::QnhAltitude(pressure_altitude_m, qnh_hpa);
  return geo::EllipsoidalHeight(msl, geoid_undulation_m) - frame.origin().height_m;
}

double FeedPlacement::FromEllipsoidalHeight(double height_m) const {
  return height_m - frame.origin().height_m;
}

std::optional<double> FeedPlacement::FromMslHeight(double msl_height_m) const {
  if (!(msl_height_m >= geo::kMinPressureAltitudeM && msl_height_m <= geo::kMaxPressureAltitudeM))
    return std::nullopt;
  return geo::EllipsoidalHeight(msl_height_m, geoid_undulation_m) - frame.origin().height_m;
}

std::optional<PlacedAltitude> FeedPlacement::Altitude(const feeds::AircraftReport& r) const {
  if (!r.altitude_ft) return std::nullopt;
  const double feet = *r.altitude_ft;
  if (r.altitude_geometric) {
    return PlacedAltitude{FromEllipsoidalHeight(geo::FeetToMetres(feet)),
                          AltitudeSource::kGeometric};
  }
  if (r.gnss_minus_baro_ft) {
    // DO-260B §2.2.3.2.6.1.16: the GNSS height (HAE) − the barometric altitude.
    return PlacedAltitude{FromEllipsoidalHeight(geo::FeetToMetres(feet + *r.gnss_minus_baro_ft)),
                          AltitudeSource::kGeometric};
  }
  const std::optional<double> baro = FromPressureAltitude(geo::FeetToMetres(feet));
  if (!baro) return std::nullopt;
  return PlacedAltitude{*baro, AltitudeSource::kPressure};
}

bool FeedPlacement::OutsideLayer(const std::optional<double>& altitude_m) const {
  if (!layer) return false;
  if (!altitude_m) return layer->drop_unknown_altitude;
  return std::abs(*altitude_m - layer->altitude_m) > layer->band_m;
}

ReportToPlot::ReportToPlot(const FeedOptions& options) : at_(options) {}

std::optional<tracking::Plot> ReportToPlot::operator()(const feeds::AircraftReport& report,
                                                       const std::string& sensor_id) const {
  const std::optional<PlacedAltitude> placed = at_.Altitude(report);
  std::optional<double> altitude_m;
  if (placed) altitude_m = placed->altitude_m;
  if (at_.OutsideLayer(altitude_m)) return std::nullopt;
  const geo::LocalPoint local =
      at_.frame.ToLocal({report.latitude_deg, report.longitude_deg,
                         at_.frame.origin().height_m + altitude_m.value_or(0.0)});
  tracking::Plot plot;
  plot.sensor_id = sensor_id;
  plot.stamp_ns = report.position_ns;
  plot.source = report.mlat ? TrackSource::kMlat : TrackSource::kAdsb;
  plot.position = local.horizontal();
  const double sigma = NacpSigmaM(report.nac_p).value_or(at_.sigma_m);
  plot.covariance = Mat2::Identity() * (sigma * sigma);
  plot.external_id = report.icao;
  plot.callsign = report.callsign;
  plot.altitude_m = altitude_m;
  if (placed) plot.altitude_source = placed->source;
  plot.category = report.category;
  if (report.vertical_rate_fpm && report.velocity_ns != 0)
    plot.vertical_speed_mps = geo::FeetToMetres(*report.vertical_rate_fpm) / 60.0;
  constexpr StampNs kVelocityWithPositionNs = 2 * kNsPerSecond;
  if (report.ground_speed_kt && report.track_deg && report.velocity_ns != 0 &&
      std::abs(report.velocity_ns - report.position_ns) <= kVelocityWithPositionNs) {
    plot.velocity =
        geo::VelocityFromTrack(geo::KnotsToMps(*report.ground_speed_kt), *report.track_deg);
    plot.velocity_covariance = Mat2::Identity() * (at_.velocity_sigma_mps * at_.velocity_sigma_mps);
  }
  return plot;
}

RemoteIdToPlot::RemoteIdToPlot(const FeedOptions& options) : at_(options) {}

std::optional<tracking::Plot> RemoteIdToPlot::operator()(const feeds::RemoteIdReport& report,
                                                         const std::string& sensor_id) const {
  const feeds::RemoteIdLocation& l = report.location;
  const double origin_height = at_.frame.origin().height_m;
  std::optional<double> altitude_m;
  AltitudeSource source = AltitudeSource::kUnknown;
  if (l.geodetic_altitude_m) {
    altitude_m = at_.FromEllipsoidalHeight(*l.geodetic_altitude_m);
    source = AltitudeSource::kGeometric;
  } else if (l.pressure_altitude_m) {
    altitude_m = at_.FromPressureAltitude(*l.pressure_altitude_m);
    if (altitude_m) source = AltitudeSource::kPressure;
  }
  if (at_.OutsideLayer(altitude_m)) return std::nullopt;
  const geo::LocalPoint local =
      at_.frame.ToLocal({l.latitude_deg.value_or(0.0), l.longitude_deg.value_or(0.0),
                         origin_height + altitude_m.value_or(0.0)});
  tracking::Plot plot;
  plot.sensor_id = sensor_id;
  plot.stamp_ns =
      l.timestamp_s ? StampFromTimeOfHour(*l.timestamp_s, report.received_ns) : report.received_ns;
  plot.source = TrackSource::kRemoteId;
  plot.position = local.horizontal();
  const double sigma = feeds::RemoteIdHorizontalSigmaM(l.horizontal_accuracy).value_or(at_.sigma_m);
  plot.covariance = Mat2::Identity() * (sigma * sigma);
  plot.external_id = report.uas_id.empty() ? report.mac_text : report.uas_id;
  if (!report.uas_id.empty()) plot.previous_external_id = report.mac_text;
  plot.altitude_m = altitude_m;
  plot.altitude_source = source;
  plot.category = ObjectCategory::kUas;  // Remote ID is what an unmanned aircraft broadcasts
  if (l.vertical_speed_mps) plot.vertical_speed_mps = *l.vertical_speed_mps;
  if (l.speed_mps && l.direction_deg) {
    plot.velocity = geo::VelocityFromTrack(*l.speed_mps, *l.direction_deg);
    const double v =
        feeds::RemoteIdSpeedSigmaMps(l.speed_accuracy).value_or(at_.velocity_sigma_mps);
    plot.velocity_covariance = Mat2::Identity() * (v * v);
  }
  if (report.system && report.system->operator_latitude_deg &&
      report.system->operator_longitude_deg) {
    plot.operator_position =
        at_.frame
            .ToLocal({*report.system->operator_latitude_deg, *report.system->operator_longitude_deg,
                      report.system->operator_altitude_m.value_or(origin_height)})
            .horizontal();
  }
  return plot;
}

AsterixToPlot::AsterixToPlot(const AsterixFeedOptions& feed, const FeedOptions& feeds)
    : feed_(feed), at_(feeds), report_to_plot_(feeds) {}

const AsterixSensorOptions* AsterixToPlot::Sensor(std::uint8_t sac, std::uint8_t sic) const {
  for (const AsterixSensorOptions& s : feed_.sensors) {
    if (s.sac == sac && s.sic == sic) return &s;
  }
  return nullptr;
}

AsterixOutcome AsterixToPlot::Radar(const feeds::AsterixPlot& r) const {
  AsterixOutcome out;
  out.sensor = Sensor(r.sac, r.sic);
  if (out.sensor == nullptr) {
    out.dropped = "unknown_source";
    return out;
  }
  const AsterixSensorOptions& sensor = *out.sensor;
  if (!sensor.site) {
    out.dropped = "no_site";
    return out;
  }
  if (!r.rho_nm || !r.theta_deg) {
    out.dropped = "no_position";
    return out;
  }
  // The target's height: a valid flight level's (barometric altitude taken
  // as height, as for every feed), else the layer's, else the origin's.
  const double origin_height = at_.frame.origin().height_m;
  std::optional<double> altitude_m;  // above the origin
  if (r.flight_level && !r.flight_level->garbled && !r.flight_level->not_validated)
    altitude_m = at_.FromPressureAltitude(geo::FeetToMetres(r.flight_level->flight_level * 100.0));
  if (at_.OutsideLayer(altitude_m)) {
    out.dropped = "outside_layer";
    return out;
  }
  const double height =
      origin_height + altitude_m.value_or(at_.layer ? at_.layer->altitude_m : 0.0);
  const double slant_m = *r.rho_nm * geo::kMetresPerNauticalMile;
  bool clamped = false;
  const geo::Geodetic point =
      geo::PolarToGeodetic(*sensor.site, {slant_m, *r.theta_deg}, height, &clamped);
  if (clamped) {
    out.dropped = "range_below_height";
    return out;
  }
  const Vec2 position = at_.frame.ToLocal(point).horizontal();
  const Vec2 site = at_.frame.ToLocal(*sensor.site).horizontal();

  // Along and across the line of sight, in the local frame.
  const Vec2 from_site = position - site;
  const double ground = from_site.norm();
  const double azimuth = geo::DegreesToRadians(*r.theta_deg);
  const Vec2 along =
      ground > 1.0 ? Vec2(from_site / ground) : Vec2(std::sin(azimuth), std::cos(azimuth));
  const Vec2 across(along.y(), -along.x());
  const double stretch = std::min(slant_m / std::max(ground, 1.0), kMaxGroundStretch);
  const double sigma_along = sensor.range_sigma_m * std::max(stretch, 1.0);
  const double sigma_across = geo::DegreesToRadians(sensor.azimuth_sigma_deg) * ground;

  tracking::Plot plot;
  plot.sensor_id = sensor.name;
  plot.stamp_ns = RecordStamp(r.time_of_day_s, r.received_ns);
  plot.source = TrackSource::kRadar;
  plot.position = position;
  plot.covariance = sigma_along * sigma_along * along * along.transpose() +
                    sigma_across * sigma_across * across * across.transpose();
  if (r.address) plot.external_id = feeds::IcaoHex(*r.address);
  plot.callsign = r.callsign;
  plot.altitude_m = altitude_m;
  if (altitude_m) plot.altitude_source = AltitudeSource::kPressure;
  // An aircraft address (a Mode S reply): a transponder, manned traffic.
  if (r.address) plot.category = ObjectCategory::kMannedAircraft;
  out.plot = std::move(plot);
  return out;
}

AsterixOutcome AsterixToPlot::Adsb(const feeds::AsterixAdsbReport& r) const {
  AsterixOutcome out;
  out.sensor = Sensor(r.sac, r.sic);
  if (out.sensor == nullptr) {
    out.dropped = "unknown_source";
    return out;
  }
  const std::optional<double>& time = r.position_time_s ? r.position_time_s : r.position_received_s;
  std::optional<feeds::AircraftReport> report =
      feeds::AsterixAdsbToReport(r, RecordStamp(time, r.received_ns));
  if (!report) {
    out.dropped = "no_position";
    return out;
  }
  // I021/090's NACp: σ from it as for every ADS-B report (NacpSigmaM);
  // without one, the source's σ, else the feeds'.
  if (r.quality && r.quality->octets >= 2) report->nac_p = r.quality->nac_p;
  std::optional<tracking::Plot> plot = report_to_plot_(*report, out.sensor->name);
  if (!plot) {
    out.dropped = "outside_layer";
    return out;
  }
  if (!NacpSigmaM(report->nac_p) && out.sensor->position_sigma_m) {
    const double sigma = *out.sensor->position_sigma_m;
    plot->covariance = Mat2::Identity() * (sigma * sigma);
  }
  out.plot = std::move(plot);
  return out;
}

std::optional<tracking::SystemTrack> AsterixToPlot::System(const feeds::AsterixSystemTrack& r,
                                                           std::string& dropped) const {
  const AsterixSensorOptions* sensor = Sensor(r.sac, r.sic);
  if (sensor == nullptr) {
    dropped = "unknown_source";
    return std::nullopt;
  }
  if (!r.track_number) {
    dropped = "no_track_number";
    return std::nullopt;
  }
  tracking::SystemTrack t;
  t.key =
      std::to_string(r.sac) + "-" + std::to_string(r.sic) + "-" + std::to_string(*r.track_number);
  t.sensor_id = sensor->name;
  t.stamp_ns = RecordStamp(r.time_of_track_s, r.received_ns);
  const double origin_height = at_.frame.origin().height_m;
  if (const std::optional<feeds::AsterixTrackAltitude> alt = feeds::AsterixSystemTrackAltitude(r)) {
    const double m = geo::FeetToMetres(alt->altitude_ft);
    if (alt->source == AltitudeSource::kGeometric) {
      t.altitude_m = at_.FromEllipsoidalHeight(m);
    } else if (alt->qnh_corrected) {  // I062/135 with QNH: already above mean sea level
      t.altitude_m = at_.FromMslHeight(m);
    } else {
      t.altitude_m = at_.FromPressureAltitude(m);
    }
    if (t.altitude_m) t.altitude_source = alt->source;
  }
  t.category = feeds::AsterixSystemTrackCategory(r);
  const double height = origin_height + t.altitude_m.value_or(0.0);
  if (r.latitude_deg && r.longitude_deg) {
    t.position = at_.frame.ToLocal({*r.latitude_deg, *r.longitude_deg, height}).horizontal();
  } else if (r.x_m && r.y_m) {
    if (!sensor->site) {
      dropped = "no_site";
      return std::nullopt;
    }
    const geo::Geodetic point = geo::LocalFrame(*sensor->site).ToGeodetic({*r.x_m, *r.y_m, 0.0});
    t.position = at_.frame.ToLocal(point).horizontal();
  } else {
    dropped = "no_position";
    return std::nullopt;
  }
  if (r.vx_mps && r.vy_mps) t.velocity = Vec2(*r.vx_mps, *r.vy_mps);
  const double sigma = sensor->position_sigma_m.value_or(at_.sigma_m);
  Vec2 sigma_xy(sigma, sigma);
  Vec2 sigma_v(at_.velocity_sigma_mps, at_.velocity_sigma_mps);
  if (r.accuracy) {
    const feeds::AsterixTrackAccuracy& a = *r.accuracy;
    constexpr double kMetresPerDegree = 111'195.0;  // on the Gaussian sphere, near enough for a σ
    if (a.sigma_x_m && a.sigma_y_m) {
      sigma_xy = {*a.sigma_x_m, *a.sigma_y_m};
    } else if (a.sigma_latitude_deg && a.sigma_longitude_deg) {
      const double cos_lat = std::cos(geo::DegreesToRadians(at_.frame.origin().latitude_deg));
      sigma_xy = {*a.sigma_longitude_deg * kMetresPerDegree * cos_lat,
                  *a.sigma_latitude_deg * kMetresPerDegree};
    }
    if (a.sigma_vx_mps && a.sigma_vy_mps) sigma_v = {*a.sigma_vx_mps, *a.sigma_vy_mps};
  }
  // A σ of 0 (an item at its LSB's floor) would make the fusion trust it
  // absolutely: at least 0.5 m and 0.25 m/s, the items' resolutions.
  sigma_xy = sigma_xy.cwiseMax(0.5);
  sigma_v = sigma_v.cwiseMax(0.25);
  if (!(r.vx_mps && r.vy_mps)) sigma_v = Vec2(100.0, 100.0);  // no velocity: unknown
  t.position_covariance = sigma_xy.cwiseProduct(sigma_xy).asDiagonal();
  t.velocity_covariance = sigma_v.cwiseProduct(sigma_v).asDiagonal();
  if (r.address) t.external_id = feeds::IcaoHex(*r.address);
  t.callsign = r.callsign;
  t.ended = r.status && r.status->last_message;
  return t;
}

}  // namespace wellclear::surveillance
