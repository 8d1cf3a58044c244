// ADSB_VEHICLE relayed by an autopilot as the tracker's plots: altitude by
// its altitude_type onto the origin's datum, category from emitter_type.
#include "mavlink_backend.hpp"

#include <cmath>
#include <gtest/gtest.h>

#include "wellclear/geo/altitude.hpp"

namespace wellclear::agent {
namespace {

namespace mav = wellclear::mavlink;

// 48.3538 N 11.7861 E, 500 m above the ellipsoid.
const geo::LocalFrame& Frame() {
  static const geo::LocalFrame frame({48.3538, 11.7861, 500.0});
  return frame;
}

mav::AdsbVehicle Aircraft(std::uint8_t altitude_type, double altitude_m) {
  mav::AdsbVehicle a;
  a.ICAO_address = 0x4CA2D6;
  a.lat = static_cast<std::int32_t>(std::lround(48.36 * 1e7));
  a.lon = static_cast<std::int32_t>(std::lround(11.79 * 1e7));
  a.altitude_type = altitude_type;
  a.altitude = static_cast<std::int32_t>(std::lround(altitude_m * 1e3));
  a.emitter_type = 1;  // LIGHT
  a.flags = mav::adsb_flags::kValidCoords | mav::adsb_flags::kValidAltitude;
  return a;
}

TEST(AdsbToPlot, EachAltitudeTypeIsPutAboveTheOriginItsOwnWay) {
  const AdsbDatums datums{1020.0, 47.0};
  // Barometric: pressure altitude through QNH to mean sea level, then N to
  // the ellipsoid, less the origin's 500 m.
  const std::optional<Plot> baro = AdsbToPlot(Aircraft(mav::adsb_altitude_type::kPressureQnh, 800),
                                              Frame(), datums, "uav1/adsb", 15.0, 0);
  ASSERT_TRUE(baro);
  ASSERT_TRUE(baro->has_altitude);
  const double msl = geo::QnhAltitude(800.0, 1020.0);
  EXPECT_GT(msl, 800.0);  // a high QNH: above its pressure altitude
  EXPECT_NEAR(baro->altitude_m, msl + 47.0 - 500.0, 1e-6);
  EXPECT_EQ(baro->external_id, "4CA2D6");

  // Geometric: the GNSS height above the ellipsoid, less the origin's.
  const std::optional<Plot> gnss = AdsbToPlot(Aircraft(mav::adsb_altitude_type::kGeometric, 800),
                                              Frame(), datums, "uav1/adsb", 15.0, 0);
  ASSERT_TRUE(gnss);
  EXPECT_NEAR(gnss->altitude_m, 300.0, 1e-6);

  // An unknown type, a barometric value beyond the atmosphere's range, or
  // the altitude flagged invalid: a plot without altitude.
  for (mav::AdsbVehicle a : {Aircraft(7, 800), Aircraft(mav::adsb_altitude_type::kPressureQnh, 4e4),
                             Aircraft(mav::adsb_altitude_type::kGeometric, 800)}) {
    if (a.altitude_type == mav::adsb_altitude_type::kGeometric)
      a.flags = mav::adsb_flags::kValidCoords;
    const std::optional<Plot> p = AdsbToPlot(a, Frame(), datums, "uav1/adsb", 15.0, 0);
    ASSERT_TRUE(p);
    EXPECT_FALSE(p->has_altitude);
  }
}

TEST(AdsbToPlot, TheEmitterTypeIsTheCategory) {
  EXPECT_EQ(CategoryOfAdsbEmitter(0), ObjectCategory::kMannedAircraft);  // no information
  EXPECT_EQ(CategoryOfAdsbEmitter(1), ObjectCategory::kMannedAircraft);  // light
  EXPECT_EQ(CategoryOfAdsbEmitter(5), ObjectCategory::kMannedAircraft);  // heavy
  EXPECT_EQ(CategoryOfAdsbEmitter(7), ObjectCategory::kRotorcraft);
  EXPECT_EQ(CategoryOfAdsbEmitter(9), ObjectCategory::kMannedAircraft);  // glider
  EXPECT_EQ(CategoryOfAdsbEmitter(10), ObjectCategory::kBalloon);        // lighter than air
  EXPECT_EQ(CategoryOfAdsbEmitter(11), ObjectCategory::kUnknown);        // parachutist
  EXPECT_EQ(CategoryOfAdsbEmitter(14), ObjectCategory::kUas);
  EXPECT_EQ(CategoryOfAdsbEmitter(19), ObjectCategory::kUnknown);  // point obstacle
  EXPECT_EQ(CategoryOfAdsbEmitter(200), ObjectCategory::kUnknown);

  mav::AdsbVehicle uav = Aircraft(mav::adsb_altitude_type::kGeometric, 600);
  uav.emitter_type = 14;
  const std::optional<Plot> p = AdsbToPlot(uav, Frame(), {}, "uav1/adsb", 15.0, 0);
  ASSERT_TRUE(p);
  EXPECT_EQ(p->category, ObjectCategory::kUas);
}

}  // namespace
}  // namespace wellclear::agent
