#pragma once

// A radar's measurement — slant range and azimuth from its antenna — and
// the point it names on WGS-84, both ways (ASTERIX CAT048 I048/040 into the
// tracker, the simulator's radar out to CAT048).
//
// The correction from slant to ground range: the radar and the target are
// on one sphere, of the earth's Gaussian radius of curvature at the site's
// latitude, R = a·√(1 − e²) / (1 − e² sin² φ) (WGS-84), at heights h_r and
// h_t above it. With r₁ = R + h_r, r₂ = R + h_t and the slant range ρ, the
// earth-centre angle γ between them is the law of cosines' one,
//   cos γ = (r₁² + r₂² − ρ²) / (2 r₁ r₂),
// and the ground range along the sphere is s = R γ. The target then lies s
// metres from the site along the geodesic at the azimuth (GeographicLib's
// Geodesic::Direct on WGS-84). Refraction is not modelled: a radar's range
// is measured along the (bent) ray, and the bending changes the range by
// well under a metre within 20 km. A range shorter than |h_t − h_r| cannot
// be: the target is taken straight above the site (γ = 0), and flagged.

#include "wellclear/geo/local_frame.hpp"

namespace wellclear::geo {

/// The earth's Gaussian radius of curvature at `latitude_deg`, WGS-84, m.
double GaussianRadiusM(double latitude_deg);

/// Ground range (m, along the sphere) of a slant range `slant_m` between
/// heights `site_height_m` and `target_height_m`; `clamped` (if given) is
/// set when the slant range is shorter than the height difference.
double GroundRangeM(double latitude_deg, double slant_m, double site_height_m,
                    double target_height_m, bool* clamped = nullptr);
/// The inverse: the slant range of a ground range.
double SlantRangeM(double latitude_deg, double ground_m, double site_height_m,
                   double target_height_m);

struct PolarMeasurement {
  double slant_range_m = 0.0;
  double azimuth_deg = 0.0;  ///< clockwise from true north at the site, [0, 360)
};

/// The point of a measurement from `site`, at `target_height_m` above the
/// ellipsoid; `clamped` as GroundRangeM.
Geodetic PolarToGeodetic(const Geodetic& site, const PolarMeasurement& m, double target_height_m,
                         bool* clamped = nullptr);
/// The measurement of `target` from `site`.
PolarMeasurement GeodeticToPolar(const Geodetic& site, const Geodetic& target);

}  // namespace wellclear::geo
