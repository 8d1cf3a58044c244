#pragma once

// wellclear-traffic's dump1090 stand-in: the transponder-equipped obstacles
// as an SBS-1 stream. Per aircraft: MSG 1 (callsign) every 5 s, MSG 3
// (altitude, position) and MSG 4 (ground speed, track, vertical rate) each
// at 1 to 2 Hz — every next period drawn uniformly from 0.5 to 1 s, as a
// receiver hears squitters irregularly. Pure: the caller owns the clock and
// the socket.

#include <cstdint>
#include <map>
#include <optional>
#include <random>
#include <span>
#include <string>

#include "wellclear/core/messages.hpp"
#include "wellclear/core/time.hpp"
#include "wellclear/core/vec2.hpp"
#include "wellclear/geo/local_frame.hpp"

namespace wellclear::traffic {

struct SbsTarget {
  std::string icao;                  ///< 6 hex digits
  std::string callsign;              ///< empty: MSG 1 not sent
  Vec2 position = Vec2::Zero();      ///< m, local, at the `now` of Due()
  Vec2 velocity = Vec2::Zero();      ///< m/s
  std::optional<double> altitude_m;  ///< m above the origin; unset: the origin's height
  /// What the aircraft is (the obstacle's kind), sent as the CAT021 emitter
  /// category; SBS-1 has no field for it.
  ObjectCategory category = ObjectCategory::kMannedAircraft;
};

class SbsEmitter {
 public:
  static constexpr double kIdentificationPeriodS = 5.0;
  static constexpr double kMinPeriodS = 0.5;  ///< 2 Hz
  static constexpr double kMaxPeriodS = 1.0;  ///< 1 Hz

  SbsEmitter(const geo::Geodetic& origin, std::uint64_t seed);

  /// The lines due at `now` for `targets` (each ending in "\r\n"); a target
  /// seen for the first time gets all three messages at once.
  std::string Due(StampNs now, std::span<const SbsTarget> targets);
  /// The earliest time a message of a known target is due (0: none known).
  [[nodiscard]] StampNs NextDueNs() const;

 private:
  struct Schedule {
    StampNs identification = 0, position = 0, velocity = 0;
  };
  StampNs Jittered(StampNs from);
  geo::LocalFrame frame_;
  std::mt19937_64 random_;
  std::map<std::string, Schedule> schedule_;
};

}  // namespace wellclear::traffic
