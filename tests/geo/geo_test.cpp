// libs/geo against GeographicLib's own documented examples and exact unit
// definitions.
#include <GeographicLib/Geocentric.hpp>
#include <GeographicLib/Geodesic.hpp>
#include <cmath>
#include <gtest/gtest.h>

#include "wellclear/geo/local_frame.hpp"
#include "wellclear/geo/radar_polar.hpp"
#include "wellclear/geo/units.hpp"

namespace wellclear::geo {
namespace {

// The CartConvert(1) manual's local-cartesian example:
//   echo 33.3 44.4 6000 | CartConvert -l 33 44 20   →   37288.97 33374.29 5783.64
// printed to two decimals. The library gives up = 5783.6466: the manual's
// last digit is truncated, not rounded, so the tolerance is 1 cm.
TEST(LocalFrame, MatchesGeographicLibsDocumentedExample) {
  const LocalFrame frame({33.0, 44.0, 20.0});
  const LocalPoint p = frame.ToLocal({33.3, 44.4, 6000.0});
  EXPECT_NEAR(p.east_m, 37288.97, 0.01);
  EXPECT_NEAR(p.north_m, 33374.29, 0.01);
  EXPECT_NEAR(p.up_m, 5783.64, 0.01);
}

TEST(LocalFrame, OriginIsZeroAndRoundTripsToMillimetres) {
  const LocalFrame frame({53.35, -6.26, 50.0});  // Dublin
  const LocalPoint o = frame.ToLocal({53.35, -6.26, 50.0});
  EXPECT_NEAR(std::hypot(o.east_m, o.north_m), 0.0, 1e-6);
  EXPECT_NEAR(o.up_m, 0.0, 1e-6);
  for (double de : {-0.3, 0.0, 0.2}) {
    for (double dn : {-0.2, 0.05, 0.25}) {
      const Geodetic g{53.35 + dn, -6.26 + de, 1200.0};
      const Geodetic back = frame.ToGeodetic(frame.ToLocal(g));
      EXPECT_NEAR(back.latitude_deg, g.latitude_deg, 1e-9);
      EXPECT_NEAR(back.longitude_deg, g.longitude_deg, 1e-9);
      EXPECT_NEAR(back.height_m, g.height_m, 1e-3);
    }
  }
  // North is +y, east is +x: 0.01° of latitude is about 1.11 km north.
  const LocalPoint north = frame.ToLocal({53.36, -6.26, 50.0});
  EXPECT_NEAR(north.north_m, 1113.0, 2.0);
  EXPECT_NEAR(north.east_m, 0.0, 1e-6);
  EXPECT_GT(frame.ToLocal({53.35, -6.25, 50.0}).east_m, 600.0);
}

TEST(LocalFrame, RejectsAnOriginOffTheEarth) {
  EXPECT_THROW(LocalFrame({91.0, 0.0, 0.0}), std::invalid_argument);
  EXPECT_THROW(LocalFrame({std::nan(""), 0.0, 0.0}), std::invalid_argument);
}

TEST(Units, AreTheExactDefinitions) {
  EXPECT_DOUBLE_EQ(FeetToMetres(1000.0), 304.8);
  EXPECT_DOUBLE_EQ(KnotsToMps(3600.0), 1852.0);
  EXPECT_DOUBLE_EQ(FeetPerMinuteToMps(60.0), 0.3048);
  EXPECT_DOUBLE_EQ(RadiansToDegrees(DegreesToRadians(123.0)), 123.0);
}

TEST(Units, TrackAngleIsClockwiseFromNorth) {
  EXPECT_NEAR((VelocityFromTrack(10.0, 0.0) - Vec2(0.0, 10.0)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((VelocityFromTrack(10.0, 90.0) - Vec2(10.0, 0.0)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((VelocityFromTrack(10.0, 225.0) - Vec2(-7.0710678, -7.0710678)).norm(), 0.0, 1e-6);
}

}  // namespace
}  // namespace wellclear::geo

// The radar's polar measurements (radar_polar.hpp).
namespace wellclear::geo {
namespace {

const Geodetic kSite{47.0, 8.0, 500.0};

TEST(RadarPolar, RoundTripsFromOneKilometreToTwoHundred) {
  for (double ground : {50.0, 1000.0, 20000.0, 200000.0}) {
    for (double azimuth : {0.0, 45.0, 179.9, 270.0, 359.99}) {
      for (double height : {500.0, 620.0, 3500.0, 11000.0}) {
        Geodetic target;
        GeographicLib::Geodesic::WGS84().Direct(kSite.latitude_deg, kSite.longitude_deg, azimuth,
                                                ground, target.latitude_deg, target.longitude_deg);
        target.height_m = height;
        const PolarMeasurement m = GeodeticToPolar(kSite, target);
        EXPECT_NEAR(m.azimuth_deg, azimuth, 1e-9) << ground;
        bool clamped = true;
        const Geodetic back = PolarToGeodetic(kSite, m, height, &clamped);
        EXPECT_FALSE(clamped);
        double distance = 0.0;
        GeographicLib::Geodesic::WGS84().Inverse(target.latitude_deg, target.longitude_deg,
                                                 back.latitude_deg, back.longitude_deg, distance);
        // 1 mm: nearly overhead (50 m out, 10.5 km up) the acos loses digits.
        EXPECT_LT(distance, 1e-3) << ground << " m at " << azimuth << "°, " << height << " m";
      }
    }
  }
}

// The slant range is the straight line between the two points: checked
// against their distance in earth-centred coordinates on the ellipsoid
// itself (GeographicLib's Geocentric), which the sphere of the Gaussian
// radius approximates.
TEST(RadarPolar, SlantRangeIsTheStraightLineBetweenThePoints) {
  const double r = GaussianRadiusM(kSite.latitude_deg);
  EXPECT_GT(r, 6.36e6);
  EXPECT_LT(r, 6.39e6);
  const GeographicLib::Geocentric& earth = GeographicLib::Geocentric::WGS84();
  double sx = 0, sy = 0, sz = 0;
  earth.Forward(kSite.latitude_deg, kSite.longitude_deg, kSite.height_m, sx, sy, sz);
  for (double ground : {100.0, 1000.0, 10000.0, 50000.0, 150000.0}) {
    for (double azimuth : {0.0, 90.0, 225.0}) {
      for (double height : {500.0, 600.0, 3500.0, 11000.0}) {
        double lat = 0, lon = 0;
        GeographicLib::Geodesic::WGS84().Direct(kSite.latitude_deg, kSite.longitude_deg, azimuth,
                                                ground, lat, lon);
        double tx = 0, ty = 0, tz = 0;
        earth.Forward(lat, lon, height, tx, ty, tz);
        const double chord =
            std::sqrt((tx - sx) * (tx - sx) + (ty - sy) * (ty - sy) + (tz - sz) * (tz - sz));
        const double slant = GeodeticToPolar(kSite, {lat, lon, height}).slant_range_m;
        // The sphere's error grows with the range: a few mm per km.
        EXPECT_NEAR(slant, chord, 1e-3 + 5e-6 * ground)
            << ground << " m at " << azimuth << "°, " << height << " m";
      }
    }
  }
  // Short and level: the flat triangle, within the earth's drop s²/2R.
  EXPECT_NEAR(SlantRangeM(47.0, 1000.0, 500.0, 500.0), 1000.0, 1000.0 * 1000.0 / (2 * r));
}

TEST(RadarPolar, ARangeShorterThanTheHeightDifferenceIsFlaggedAndPlacedOverhead) {
  bool clamped = false;
  EXPECT_EQ(GroundRangeM(47.0, 100.0, 500.0, 1500.0, &clamped), 0.0);
  EXPECT_TRUE(clamped);
  const Geodetic p = PolarToGeodetic(kSite, {100.0, 30.0}, 1500.0, &clamped);
  EXPECT_TRUE(clamped);
  EXPECT_NEAR(p.latitude_deg, kSite.latitude_deg, 1e-12);
  EXPECT_NEAR(p.longitude_deg, kSite.longitude_deg, 1e-12);
}

TEST(RadarPolar, AzimuthIsClockwiseFromNorth) {
  const Geodetic east = PolarToGeodetic({0.0, 10.0, 0.0}, {1000.0, 90.0}, 0.0);
  EXPECT_NEAR(east.latitude_deg, 0.0, 1e-9);
  EXPECT_GT(east.longitude_deg, 10.0);
  const Geodetic south = PolarToGeodetic({0.0, 10.0, 0.0}, {1000.0, 180.0}, 0.0);
  EXPECT_LT(south.latitude_deg, 0.0);
  EXPECT_NEAR(south.longitude_deg, 10.0, 1e-9);
}

}  // namespace
}  // namespace wellclear::geo
