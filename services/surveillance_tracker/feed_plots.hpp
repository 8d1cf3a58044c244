#pragma once

// Feed records → the tracker's plots, in the local frame around the origin
// (docs/feeds.md). Pure: no clock, no socket; the feed threads of
// feed_sources.cpp call these.
//   - ADS-B and Mode S reports (AircraftReport of SBS-1, aircraft.json,
//     Beast, AVR, GDL 90): ReportToPlot.
//   - ASTERIX CAT048 radar target reports: the measured slant range and
//     azimuth from the configured radar site, on WGS-84 through
//     wellclear/geo/radar_polar.hpp (spherical-earth slant-to-ground
//     correction), at the height of the flight level when the record has a
//     valid one, else at the altitude layer's height (the origin's without a
//     layer). Covariance: σ_range × ρ/s (the slant-to-ground stretch, at
//     most ×10) along the line of sight and σ_azimuth × s across it. A record
//     with an aircraft address becomes an identified plot.
//   - ASTERIX CAT021 ADS-B reports: as ReportToPlot (σ from NACp when the
//     record has it), else the source's position_sigma_m.
//   - Remote ID: RemoteIdToPlot.
// ASTERIX records are stamped with their time of day on the day nearest to
// the receive time, or the receive time when they have none.

#include <optional>
#include <string>
#include <vector>

#include "feed_options.hpp"

#include "wellclear/feeds/asterix.hpp"
#include "wellclear/feeds/remote_id.hpp"
#include "wellclear/feeds/sbs.hpp"
#include "wellclear/geo/local_frame.hpp"
#include "wellclear/tracking/system_tracks.hpp"
#include "wellclear/tracking/types.hpp"

namespace wellclear::surveillance {

/// An altitude in m above the origin's height, and the datum it came in.
struct PlacedAltitude {
  double altitude_m = 0.0;
  AltitudeSource source = AltitudeSource::kUnknown;
};

/// Where every feed's plots go: the local frame around the origin, the
/// altitude layer, the σ of a position and a velocity without their own,
/// and the altitude datums (qnh_hpa, geoid_undulation_m).
struct FeedPlacement {
  explicit FeedPlacement(const FeedOptions& options);
  /// Whether an altitude (m above the origin; empty = unknown) is outside
  /// the layer, when there is one.
  [[nodiscard]] bool OutsideLayer(const std::optional<double>& altitude_m) const;
  /// A barometric (pressure) altitude, m: through QNH (ICAO standard
  /// atmosphere) above mean sea level, + N above the ellipsoid, − the
  /// origin's height. Empty outside the standard atmosphere's range.
  [[nodiscard]] std::optional<double> FromPressureAltitude(double pressure_altitude_m) const;
  /// A geometric height above the WGS-84 ellipsoid, m: − the origin's height.
  [[nodiscard]] double FromEllipsoidalHeight(double height_m) const;
  /// A height above mean sea level (a QNH-corrected barometric altitude), m:
  /// + N above the ellipsoid, − the origin's height. Empty outside the range
  /// FromPressureAltitude takes (kMinPressureAltitudeM..kMaxPressureAltitudeM).
  [[nodiscard]] std::optional<double> FromMslHeight(double msl_height_m) const;
  /// An aircraft report's altitude: geometric when the report says so, or
  /// barometric + the aircraft's GNSS − baro difference when it reports one,
  /// else barometric.
  [[nodiscard]] std::optional<PlacedAltitude> Altitude(const feeds::AircraftReport& report) const;

  geo::LocalFrame frame;
  std::optional<AltitudeLayer> layer;
  double sigma_m;
  double velocity_sigma_mps;
  double qnh_hpa;
  double geoid_undulation_m;
};

/// σ per axis of a position with NACp `nac_p` (1–11): its 95 % bound (EPU)
/// / 2.448, the circular 95 % factor; empty for NACp 0 (unknown), out of
/// range or absent. Every ADS-B path's σ (ReportToPlot, CAT021).
std::optional<double> NacpSigmaM(std::optional<int> nac_p);

/// A report → an identified plot in the local frame, or nothing when its
/// altitude is outside the layer. Altitudes: FeedPlacement::Altitude, m
/// above the origin's height, with their datum; the category the report says.
/// Source MLAT for a multilateration position, else ADSB; σ from the
/// report's NACp (NacpSigmaM), else feed_position_sigma_m.
/// A ground speed and track received within 2 s of the position become the
/// plot's velocity (east = v sin χ, north = v cos χ).
class ReportToPlot {
 public:
  explicit ReportToPlot(const FeedOptions& options);
  [[nodiscard]] std::optional<tracking::Plot> operator()(const feeds::AircraftReport& report,
                                                         const std::string& sensor_id) const;

 private:
  FeedPlacement at_;
};

/// A Remote ID drone's Location → a plot of source REMOTE_ID:
/// external_id the UAS ID (the MAC until a Basic ID arrived), σ per axis
/// from the horizontal accuracy (its 95 % bound / 2.448; the feeds' σ when
/// unknown), the velocity from speed and direction with σ from the speed
/// accuracy, the altitude from the geodetic altitude (else the pressure
/// altitude) above the origin, and the operator's position from the newest
/// System message. The radius is the tracker's remote_id_radius_m.
class RemoteIdToPlot {
 public:
  explicit RemoteIdToPlot(const FeedOptions& options);
  /// Empty when the report is outside the altitude layer.
  [[nodiscard]] std::optional<tracking::Plot> operator()(const feeds::RemoteIdReport& report,
                                                         const std::string& sensor_id) const;

 private:
  FeedPlacement at_;
};

/// A plot, or why a record gave none (a counter name: "unknown_source",
/// "no_site", "no_position", "outside_layer", "range_below_height").
struct AsterixOutcome {
  std::optional<tracking::Plot> plot;
  std::string dropped;
  const AsterixSensorOptions* sensor = nullptr;  ///< the record's source; null when unknown
};

class AsterixToPlot {
 public:
  AsterixToPlot(const AsterixFeedOptions& feed, const FeedOptions& feeds);

  /// The configured source of SAC/SIC, or null.
  [[nodiscard]] const AsterixSensorOptions* Sensor(std::uint8_t sac, std::uint8_t sic) const;

  [[nodiscard]] AsterixOutcome Radar(const feeds::AsterixPlot& record) const;
  [[nodiscard]] AsterixOutcome Adsb(const feeds::AsterixAdsbReport& record) const;
  /// A CAT062 system track in the local frame: the WGS-84 position
  /// (I062/105), else the Cartesian one (I062/100) from the source's `site`
  /// taken as the system's reference point; σ from I062/500 (APC, else APW;
  /// ATV), else the source's or the feeds' σ; keyed SAC-SIC-track number;
  /// the altitude of feeds::AsterixSystemTrackAltitude above the origin with
  /// its datum (I062/130 geometric: FromEllipsoidalHeight; I062/136, and
  /// I062/135 without QNH: FromPressureAltitude; I062/135 with QNH:
  /// FromMslHeight), the category of feeds::AsterixSystemTrackCategory;
  /// `dropped` set instead when it cannot be placed.
  [[nodiscard]] std::optional<tracking::SystemTrack> System(const feeds::AsterixSystemTrack& record,
                                                            std::string& dropped) const;

 private:
  const AsterixFeedOptions& feed_;
  FeedPlacement at_;
  ReportToPlot report_to_plot_;
};

}  // namespace wellclear::surveillance
