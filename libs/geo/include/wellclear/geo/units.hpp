#pragma once

// Units that surveillance feeds use (SBS-1, readsb JSON: feet, knots,
// feet per minute, degrees) into SI — in one place (DESIGN.md §2: SI inside).

#include <cmath>
#include <numbers>

#include "wellclear/core/vec2.hpp"

namespace wellclear::geo {

inline constexpr double kMetresPerFoot = 0.3048;          // exact (1959)
inline constexpr double kMetresPerNauticalMile = 1852.0;  // exact
inline constexpr double kMpsPerKnot = kMetresPerNauticalMile / 3600.0;
inline constexpr double kMpsPerFootPerMinute = kMetresPerFoot / 60.0;

constexpr double FeetToMetres(double feet) { return feet * kMetresPerFoot; }
constexpr double KnotsToMps(double knots) { return knots * kMpsPerKnot; }
constexpr double FeetPerMinuteToMps(double fpm) { return fpm * kMpsPerFootPerMinute; }
constexpr double DegreesToRadians(double degrees) { return degrees * std::numbers::pi / 180.0; }
constexpr double RadiansToDegrees(double radians) { return radians * 180.0 / std::numbers::pi; }

/// Horizontal velocity (east, north) from a ground speed and a true track
/// angle (degrees clockwise from north), as ADS-B reports them.
inline Vec2 VelocityFromTrack(double ground_speed_mps, double track_deg) {
  const double a = DegreesToRadians(track_deg);
  return {ground_speed_mps * std::sin(a), ground_speed_mps * std::cos(a)};
}

}  // namespace wellclear::geo
