// libs/geo against GeographicLib's own documented examples and exact unit
// definitions.
#include <cmath>
#include <gtest/gtest.h>

#include "wellclear/geo/local_frame.hpp"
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
