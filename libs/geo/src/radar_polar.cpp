#include "wellclear/geo/radar_polar.hpp"

#include <GeographicLib/Constants.hpp>
#include <GeographicLib/Geodesic.hpp>
#include <algorithm>
#include <cmath>

#include "wellclear/geo/units.hpp"

namespace wellclear::geo {

double GaussianRadiusM(double latitude_deg) {
  const double a = GeographicLib::Constants::WGS84_a();
  const double f = GeographicLib::Constants::WGS84_f();
  const double e2 = f * (2.0 - f);
  const double s = std::sin(DegreesToRadians(latitude_deg));
  return a * std::sqrt(1.0 - e2) / (1.0 - e2 * s * s);
}

double GroundRangeM(double latitude_deg, double slant_m, double site_height_m,
                    double target_height_m, bool* clamped) {
  const double r = GaussianRadiusM(latitude_deg);
  const double r1 = r + site_height_m;
  const double r2 = r + target_height_m;
  const double cos_gamma = (r1 * r1 + r2 * r2 - slant_m * slant_m) / (2.0 * r1 * r2);
  if (clamped != nullptr) *clamped = cos_gamma > 1.0;
  return r * std::acos(std::clamp(cos_gamma, -1.0, 1.0));
}

double SlantRangeM(double latitude_deg, double ground_m, double site_height_m,
                   double target_height_m) {
  const double r = GaussianRadiusM(latitude_deg);
  const double r1 = r + site_height_m;
  const double r2 = r + target_height_m;
  // r1² + r2² − 2 r1 r2 cos γ, written with 1 − cos γ = 2 sin²(γ/2) so that
  // short ranges keep their digits.
  const double half = std::sin(ground_m / r / 2.0);
  const double dh = r2 - r1;
  return std::sqrt(dh * dh + 4.0 * r1 * r2 * half * half);
}

Geodetic PolarToGeodetic(const Geodetic& site, const PolarMeasurement& m, double target_height_m,
                         bool* clamped) {
  const double ground =
      GroundRangeM(site.latitude_deg, m.slant_range_m, site.height_m, target_height_m, clamped);
  Geodetic out;
  GeographicLib::Geodesic::WGS84().Direct(site.latitude_deg, site.longitude_deg, m.azimuth_deg,
                                          ground, out.latitude_deg, out.longitude_deg);
  out.height_m = target_height_m;
  return out;
}

PolarMeasurement GeodeticToPolar(const Geodetic& site, const Geodetic& target) {
  double ground = 0.0, azimuth = 0.0, azimuth2 = 0.0;
  GeographicLib::Geodesic::WGS84().Inverse(site.latitude_deg, site.longitude_deg,
                                           target.latitude_deg, target.longitude_deg, ground,
                                           azimuth, azimuth2);
  PolarMeasurement m;
  m.slant_range_m = SlantRangeM(site.latitude_deg, ground, site.height_m, target.height_m);
  m.azimuth_deg = azimuth < 0.0 ? azimuth + 360.0 : azimuth;
  if (m.azimuth_deg >= 360.0) m.azimuth_deg -= 360.0;
  return m;
}

}  // namespace wellclear::geo
