#pragma once

// What the tracker's feeds are (tracker.proto's sbs, beast, raw, gdl90,
// asterix, remote_id, json and capture blocks, validated): endpoints, the
// local frame the reports are placed in, the altitude layer, the σ values.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "wellclear/geo/local_frame.hpp"

namespace wellclear::surveillance {

struct SbsFeedOptions {
  std::string name;
  std::string host;
  std::uint16_t port = 30003;
  double reconnect_initial_s = 0.5;
  double reconnect_max_s = 10.0;
};

/// A Mode S feed (Beast, raw): a TCP feed and what its decoder takes.
struct ModeSFeedOptions : SbsFeedOptions {
  bool allow_surface = false;  ///< decode surface positions (TC 5–8)
  bool accept_mlat = true;     ///< take multilateration frames (tracks of source MLAT)
};

/// A feed of datagrams: GDL 90, Remote ID.
struct UdpFeedOptions {
  std::string name;
  std::string host = "127.0.0.1";
  std::uint16_t port = 4000;
};

/// One ASTERIX data source (SAC/SIC) of an ASTERIX feed.
struct AsterixSensorOptions {
  std::uint8_t sac = 0, sic = 0;
  std::string name;                        ///< the plots' sensor_id
  std::optional<geo::Geodetic> site;       ///< the radar's antenna; required for CAT048
  double range_sigma_m = 30.0;             ///< σ of the slant range
  double azimuth_sigma_deg = 0.08;         ///< σ of the azimuth
  std::optional<double> position_sigma_m;  ///< CAT021/CAT062 without accuracy; unset: the feeds'
};

struct AsterixFeedOptions {
  UdpFeedOptions udp;
  std::vector<AsterixSensorOptions> sensors;
};

struct JsonFeedOptions {
  std::string name;
  std::string url;   ///< http://HOST[:PORT]/PATH, or empty with `file`
  std::string file;  ///< resolved path of a file the decoder writes
  double period_s = 1.0;
};

struct CaptureFeedOptions {
  std::string name;
  std::string file;  ///< resolved path
  double speed = 1.0;
  bool loop = false;
};

/// Keeps reports within `band_m` of `altitude_m` (m above the origin), and
/// those of unknown altitude unless `drop_unknown_altitude`.
struct AltitudeLayer {
  double altitude_m = 0.0;
  double band_m = 0.0;
  bool drop_unknown_altitude = false;
};

struct FeedOptions {
  geo::Geodetic origin;
  std::vector<SbsFeedOptions> sbs;
  std::vector<ModeSFeedOptions> beast;      ///< Beast binary over TCP (30005)
  std::vector<ModeSFeedOptions> raw;        ///< AVR raw text over TCP (30002)
  std::vector<UdpFeedOptions> gdl90;        ///< GDL 90 over UDP (4000)
  std::vector<AsterixFeedOptions> asterix;  ///< ASTERIX over UDP (8600)
  std::vector<UdpFeedOptions> remote_id;    ///< Remote ID over UDP, wellclear's framing (4090)
  /// The receiver's position for Mode S local decoding; default the origin.
  std::optional<geo::Geodetic> receiver;
  std::vector<JsonFeedOptions> json;
  std::vector<CaptureFeedOptions> capture;
  std::optional<AltitudeLayer> altitude_layer;
  double position_sigma_m = 10.0;   ///< σ per axis of a feed position
  double velocity_sigma_mps = 2.0;  ///< σ per axis of a feed's ground velocity
  double qnh_hpa = 1013.25;         ///< barometric altitudes → mean sea level
  /// N at the origin: mean sea level = ellipsoid − N; unset = 0 (warned).
  std::optional<double> geoid_undulation_m;
  [[nodiscard]] bool empty() const {
    return sbs.empty() && json.empty() && capture.empty() && beast.empty() && raw.empty() &&
           gdl90.empty() && asterix.empty() && remote_id.empty();
  }
};

}  // namespace wellclear::surveillance
