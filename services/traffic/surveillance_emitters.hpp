#pragma once

// wellclear-traffic's stand-ins for real surveillance sources that speak
// over UDP (docs/feeds.md): a radar's ASTERIX CAT048 target reports with
// CAT034 north markers, an ADS-B ground station's CAT021 reports, and drones'
// Remote ID broadcasts. Pure like SbsEmitter: the caller owns the clock,
// the schedule and the socket; these only make datagrams.

#include <cstdint>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "sbs_emitter.hpp"

#include "wellclear/core/result.hpp"
#include "wellclear/core/time.hpp"
#include "wellclear/core/vec2.hpp"
#include "wellclear/feeds/remote_id.hpp"
#include "wellclear/geo/local_frame.hpp"
#include "wellclear/sim/radar.hpp"
#include "wellclear/sim/random.hpp"

namespace wellclear::traffic {

/// UTC seconds since midnight of a stamp (ASTERIX times of day).
double TimeOfDayS(StampNs stamp_ns);

/// ASTERIX of one radar and one ADS-B ground station. A plot's slant range
/// and azimuth are measured from the radar's site (its local position at the
/// origin's height) to the plot at its altitude (the origin's height when it
/// has none), through wellclear/geo/radar_polar.hpp — the tracker's
/// conversion read backwards. Plots with a transponder identity become Mode
/// S roll-call reports (I048/220 address, /240 callsign, /090 flight level
/// from the altitude); the others primary (PSR) reports.
class AsterixEmitter {
 public:
  explicit AsterixEmitter(const geo::Geodetic& origin);

  /// One scan of the radar `radar` (SAC/SIC): one datagram of a CAT034
  /// block (the north marker, stamped with the scan, and the rotation
  /// period) and, when the scan has plots, a CAT048 block of them.
  [[nodiscard]] Result<std::vector<std::uint8_t>> Scan(std::uint8_t sac, std::uint8_t sic,
                                                       const sim::RadarParams& radar,
                                                       const sim::RadarScan& scan) const;
  /// CAT021 reports of `targets` at `now` from the ground station SAC/SIC:
  /// position (I021/130 and the high-resolution /131), geometric height and
  /// flight level from the altitude, ground vector, address, callsign,
  /// NACp 10 (< 10 m) and the emitter category (I021/020: 10 rotorcraft, 12
  /// balloon, 13 UAS, else 0, no information). Empty when there are no
  /// targets.
  [[nodiscard]] Result<std::vector<std::uint8_t>> Adsb(std::uint8_t sac, std::uint8_t sic,
                                                       StampNs now,
                                                       std::span<const SbsTarget> targets) const;

 private:
  geo::LocalFrame frame_;
};

/// A drone as its Remote ID broadcaster knows it.
struct RemoteIdTarget {
  std::string object_id;         ///< the scenario's id: its MAC and serial number derive from it
  Vec2 position = Vec2::Zero();  ///< m, local, at `now`
  Vec2 velocity = Vec2::Zero();  ///< m/s
  std::optional<double> altitude_m;  ///< m above the origin; unset: the origin's height
};

/// Remote ID broadcasts, one message pack per drone per call: Basic ID
/// (serial number "WC" + the object id, UA type multirotor), Location/Vector
/// (airborne; its GNSS position with N(0, σ²) noise per axis, the stated
/// horizontal accuracy the tightest F3411 category above 2.448 σ; geodetic
/// altitude; time after the hour), System (operator at the drone's first
/// reported position, the take-off point) and Operator ID. The MAC is a
/// locally administered address (first octet 0x02) made from the object id.
class RemoteIdEmitter {
 public:
  RemoteIdEmitter(const geo::Geodetic& origin, double position_sigma_m, std::uint64_t seed);

  /// The datagrams (wellclear's framing, RSSI −60 dBm) for `targets` at `now`.
  std::vector<std::vector<std::uint8_t>> Due(StampNs now, std::span<const RemoteIdTarget> targets);

  /// The MAC of a drone: 02 and five bytes of a hash of its id.
  static feeds::RemoteIdMac MacOf(const std::string& object_id);

 private:
  geo::LocalFrame frame_;
  double sigma_m_;
  sim::Random random_;
  std::map<std::string, geo::Geodetic> takeoff_;  ///< the operator's position per drone
};

}  // namespace wellclear::traffic
