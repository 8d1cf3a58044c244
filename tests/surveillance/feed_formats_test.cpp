// The tracker's ASTERIX and Remote ID feeds without sockets (issue 21): the
// config blocks, the record → plot conversions of feed_plots.hpp, and the
// traffic's emitters read back through the library decoders into them.
#include <cmath>
#include <gtest/gtest.h>
#include <span>
#include <string>
#include <vector>

#include "feed_plots.hpp"
#include "surveillance_emitters.hpp"
#include "tracker_config.hpp"

#include "wellclear/feeds/asterix.hpp"
#include "wellclear/feeds/asterix_encode.hpp"
#include "wellclear/feeds/remote_id.hpp"
#include "wellclear/geo/altitude.hpp"
#include "wellclear/geo/local_frame.hpp"
#include "wellclear/geo/radar_polar.hpp"
#include "wellclear/geo/units.hpp"

namespace wellclear {
namespace {

const geo::Geodetic kOrigin{48.3538, 11.7861, 453.0};
constexpr StampNs kNoon = 1797595200LL * kNsPerSecond;  // 2026-12-18 12:00:00 UTC

TEST(AsterixConfig, ShippedFileTakesARadarAndAGroundStation) {
  auto loaded = surveillance::LoadTrackerConfig(std::string(WELLCLEAR_SOURCE_DIR) +
                                                "/deploy/configs/tracker_asterix.textproto");
  ASSERT_TRUE(loaded.ok()) << loaded.error().message;
  const surveillance::FeedOptions& f = loaded.value().feeds;
  ASSERT_EQ(f.asterix.size(), 1U);
  EXPECT_EQ(f.asterix[0].udp.port, 8600);
  ASSERT_EQ(f.asterix[0].sensors.size(), 2U);
  EXPECT_EQ(f.asterix[0].sensors[0].name, "radar1");
  ASSERT_TRUE(f.asterix[0].sensors[0].site.has_value());
  EXPECT_FALSE(f.asterix[0].sensors[1].site.has_value());
  EXPECT_FALSE(loaded.value().dds_plots);
}

TEST(AsterixConfig, ErrorsNameTheSensor) {
  const std::string text =
      "origin { latitude_deg: 48 longitude_deg: 11 }\n"
      "asterix { listen { port: 70000 }\n"
      "  sensors { sac: 256 sic: 1 site { latitude_deg: 95 } range_sigma_m: 0 }\n"
      "  sensors { sac: 256 sic: 1 }\n"
      "}\n"
      "asterix { listen { port: 8601 } }\n"
      "remote_id { listen { port: 0 } }\n"
      "remote_id_radius_m: -1\n"
      "reorder_window_s: -0.1\n";
  auto loaded = surveillance::ParseTrackerConfig(text, "t.textproto");
  ASSERT_FALSE(loaded.ok());
  const std::string& m = loaded.error().message;
  for (const char* expected :
       {"asterix[0].listen.port: port = 70000: must be 1 to 65535",
        "asterix[0].sensors[0].sac: sac = 256: must be 0 to 255",
        "asterix[0].sensors[0].site.latitude_deg", "asterix[0].sensors[0].range_sigma_m",
        "asterix[0].sensors[1]: SAC 256 SIC 1: given twice",
        "asterix[0].sensors[1].name: name 'asterix-256-1': two sensors with one name",
        "asterix[1].sensors: sensors: none", "remote_id[0].listen.port: port = 0",
        "remote_id_radius_m", "reorder_window_s"}) {
    EXPECT_NE(m.find(expected), std::string::npos) << expected << "\n" << m;
  }
}

surveillance::FeedOptions Feeds() {
  surveillance::FeedOptions f;
  f.origin = kOrigin;
  f.position_sigma_m = 10.0;
  surveillance::AsterixFeedOptions a;
  surveillance::AsterixSensorOptions radar;
  radar.sac = 7;
  radar.sic = 1;
  radar.name = "radar7";
  radar.site = geo::LocalFrame(kOrigin).ToGeodetic({0.0, -1000.0, 0.0});
  radar.range_sigma_m = 3.0;
  radar.azimuth_sigma_deg = 0.1;
  a.sensors.push_back(radar);
  surveillance::AsterixSensorOptions station;
  station.sac = 7;
  station.sic = 2;
  station.name = "adsb7";
  a.sensors.push_back(station);
  f.asterix.push_back(a);
  return f;
}

// A record made by hand from the geometry: 2 km east of a radar 1 km south
// of the origin, seen at the origin's height.
TEST(AsterixToPlot, ARadarRecordIsPlacedFromItsSiteWithItsPolarCovariance) {
  const surveillance::FeedOptions f = Feeds();
  const surveillance::AsterixToPlot convert(f.asterix[0], f);
  const geo::LocalFrame frame(kOrigin);
  const geo::Geodetic target = frame.ToGeodetic({2000.0, -1000.0, 0.0});
  const geo::PolarMeasurement m = geo::GeodeticToPolar(*f.asterix[0].sensors[0].site, target);
  EXPECT_NEAR(m.azimuth_deg, 90.0, 0.05);

  feeds::AsterixPlot r;
  r.sac = 7;
  r.sic = 1;
  r.rho_nm = m.slant_range_m / geo::kMetresPerNauticalMile;
  r.theta_deg = m.azimuth_deg;
  r.time_of_day_s = 43200.25;
  r.received_ns = kNoon + kNsPerSecond;
  r.address = 0x3C6DD4;
  r.callsign = "DLH7AB";
  const surveillance::AsterixOutcome out = convert.Radar(r);
  ASSERT_TRUE(out.plot) << out.dropped;
  EXPECT_EQ(out.plot->sensor_id, "radar7");
  EXPECT_EQ(out.plot->source, TrackSource::kRadar);
  EXPECT_EQ(out.plot->stamp_ns, kNoon + 250'000'000);
  EXPECT_EQ(out.plot->external_id, "3C6DD4");
  EXPECT_EQ(out.plot->callsign, "DLH7AB");
  EXPECT_NEAR(out.plot->position.x(), 2000.0, 0.01);
  EXPECT_NEAR(out.plot->position.y(), -1000.0, 0.01);
  // East of the radar: range along x (3 m), azimuth across along y
  // (0.1° × 2 km = 3.49 m).
  EXPECT_NEAR(std::sqrt(out.plot->covariance(0, 0)), 3.0, 0.01);
  EXPECT_NEAR(std::sqrt(out.plot->covariance(1, 1)), 2000.0 * 0.1 * M_PI / 180.0, 0.01);
  EXPECT_NEAR(out.plot->covariance(0, 1), 0.0, 0.05);

  r.sic = 9;
  EXPECT_EQ(convert.Radar(r).dropped, "unknown_source");
  r.sic = 2;  // the ground station: no site
  EXPECT_EQ(convert.Radar(r).dropped, "no_site");
  r.sic = 1;
  r.rho_nm.reset();
  EXPECT_EQ(convert.Radar(r).dropped, "no_position");
}

// A flight level puts the target high: the ground range is shorter than
// the slant one by the height difference.
TEST(AsterixToPlot, TheFlightLevelGivesTheGroundRange) {
  const surveillance::FeedOptions f = Feeds();
  const surveillance::AsterixToPlot convert(f.asterix[0], f);
  feeds::AsterixPlot r;
  r.sac = 7;
  r.sic = 1;
  r.rho_nm = 5000.0 / geo::kMetresPerNauticalMile;
  r.theta_deg = 0.0;
  r.flight_level = feeds::AsterixFlightLevel{(453.0 + 3000.0) / geo::kMetresPerFoot / 100.0};
  const surveillance::AsterixOutcome out = convert.Radar(r);
  ASSERT_TRUE(out.plot) << out.dropped;
  // Radar at y = −1000; ground ≈ √(5000² − 3000²) = 4000, less the earth's
  // curvature's few metres.
  EXPECT_NEAR(out.plot->position.y(), -1000.0 + 4000.0, 5.0);
  ASSERT_TRUE(out.plot->altitude_m);
  EXPECT_NEAR(*out.plot->altitude_m, 3000.0, 0.01);
  r.rho_nm = 2000.0 / geo::kMetresPerNauticalMile;  // shorter than the 3 km height difference
  EXPECT_EQ(convert.Radar(r).dropped, "range_below_height");
}

// The traffic's radar emitter and the tracker's conversion meet: the plots
// come back within the items' rounding (range 1/256 NM = 7.2 m: ±3.6 m).
TEST(AsterixEmitter, ScansComeBackAsThePlotsTheyWere) {
  const surveillance::FeedOptions f = Feeds();
  const surveillance::AsterixToPlot convert(f.asterix[0], f);
  sim::RadarParams radar;
  radar.site_position = {0.0, -1000.0};
  radar.update_period_s = 4.0;
  sim::RadarScan scan;
  scan.stamp_ns = kNoon + 123'000'000;
  for (const Vec2& p : {Vec2(0.0, 0.0), Vec2(-700.0, 250.0), Vec2(1500.0, -1900.0)}) {
    sim::RadarPlot plot;
    plot.stamp_ns = scan.stamp_ns;
    plot.position = p;
    scan.plots.push_back(plot);
  }
  scan.plots[1].external_id = "ABC123";
  scan.plots[1].callsign = "TEST1";
  scan.plots[1].altitude_m = 60.0;
  const traffic::AsterixEmitter emitter(kOrigin);
  auto datagram = emitter.Scan(7, 1, radar, scan);
  ASSERT_TRUE(datagram.ok()) << datagram.error().message;

  std::vector<tracking::Plot> plots;
  std::vector<feeds::AsterixServiceMessage> service;
  feeds::AsterixHandlers handlers;
  handlers.plot = [&](const feeds::AsterixPlot& r) {
    auto out = convert.Radar(r);
    ASSERT_TRUE(out.plot) << out.dropped;
    plots.push_back(*out.plot);
  };
  handlers.service = [&](const feeds::AsterixServiceMessage& m) { service.push_back(m); };
  handlers.reject = [](const feeds::AsterixError& e, std::int64_t) { ADD_FAILURE() << e.message; };
  feeds::AsterixDecoder decoder(handlers);
  decoder.Feed(datagram.value(), scan.stamp_ns + 50'000'000);
  ASSERT_EQ(service.size(), 1U);
  EXPECT_EQ(service[0].type, static_cast<std::uint8_t>(feeds::AsterixServiceType::kNorthMarker));
  ASSERT_TRUE(service[0].rotation_period_s);
  EXPECT_DOUBLE_EQ(*service[0].rotation_period_s, 4.0);
  ASSERT_EQ(plots.size(), 3U);
  for (std::size_t i = 0; i < plots.size(); ++i) {
    EXPECT_LT((plots[i].position - scan.plots[i].position).norm(), 3.7) << i;
    EXPECT_LE(std::abs(plots[i].stamp_ns - scan.stamp_ns), 4'000'000) << "1/128 s steps";
  }
  EXPECT_EQ(plots[1].external_id, "ABC123");
  EXPECT_EQ(plots[1].callsign, "TEST1");
  ASSERT_TRUE(plots[1].altitude_m);
  EXPECT_NEAR(*plots[1].altitude_m, 60.0, 3.9) << "I048/090: 1/4 FL = 7.6 m steps";
  EXPECT_TRUE(plots[0].external_id.empty());
}

TEST(AsterixEmitter, AdsbReportsAreIdentifiedPlotsWithTheirNacpSigma) {
  const surveillance::FeedOptions f = Feeds();
  const surveillance::AsterixToPlot convert(f.asterix[0], f);
  const traffic::AsterixEmitter emitter(kOrigin);
  const std::vector<traffic::SbsTarget> targets = {
      {"4ca1fa", "EIN12", Vec2(300.0, -200.0), Vec2(40.0, 0.0), 150.0}};
  auto datagram = emitter.Adsb(7, 2, kNoon, targets);
  ASSERT_TRUE(datagram.ok()) << datagram.error().message;
  std::vector<tracking::Plot> plots;
  feeds::AsterixHandlers handlers;
  handlers.adsb = [&](const feeds::AsterixAdsbReport& r) {
    auto out = convert.Adsb(r);
    ASSERT_TRUE(out.plot) << out.dropped;
    plots.push_back(*out.plot);
  };
  handlers.reject = [](const feeds::AsterixError& e, std::int64_t) { ADD_FAILURE() << e.message; };
  feeds::AsterixDecoder decoder(handlers);
  decoder.Feed(datagram.value(), kNoon + 30'000'000);
  ASSERT_EQ(plots.size(), 1U);
  const tracking::Plot& p = plots[0];
  EXPECT_EQ(p.sensor_id, "adsb7");
  EXPECT_EQ(p.source, TrackSource::kAdsb);
  EXPECT_EQ(p.external_id, "4CA1FA");
  EXPECT_EQ(p.callsign, "EIN12");
  EXPECT_LT((p.position - Vec2(300.0, -200.0)).norm(), 0.05) << "I021/131: 2e-5 m steps";
  EXPECT_NEAR(p.stamp_ns, kNoon, 4'000'000);
  ASSERT_TRUE(p.velocity);
  EXPECT_NEAR(p.velocity->x(), 40.0, 0.1);
  EXPECT_NEAR(p.velocity->y(), 0.0, 0.1);
  // NACp 10: EPU < 10 m, σ = 10 / 2.448.
  EXPECT_NEAR(std::sqrt(p.covariance(0, 0)), 10.0 / 2.4477, 0.001);
}

// A CAT062 system track through the encoder, the decoder and AsterixToPlot:
// the WGS-84 position in the local frame, σ from I062/500, the key, the
// identity, the end of the track; the Cartesian position from the site.
// A block's CAT062 records decoded and converted at noon + 1 s; a rejected
// record or one the converter drops is a test failure.
std::vector<tracking::SystemTrack> SystemTracks(const surveillance::AsterixToPlot& convert,
                                                std::span<const std::uint8_t> block) {
  std::vector<tracking::SystemTrack> out;
  feeds::AsterixHandlers handlers;
  handlers.system_track = [&](const feeds::AsterixSystemTrack& t) {
    std::string dropped;
    auto converted = convert.System(t, dropped);
    if (!converted) {
      ADD_FAILURE() << dropped;
      return;
    }
    out.push_back(*converted);
  };
  handlers.reject = [](const feeds::AsterixError& e, std::int64_t) { ADD_FAILURE() << e.message; };
  feeds::AsterixDecoder decoder(handlers);
  decoder.Feed(block, kNoon + kNsPerSecond);
  return out;
}

TEST(AsterixToPlot, ASystemTrackIsPlacedWithItsAccuracyAndItsEnd) {
  surveillance::FeedOptions f = Feeds();
  f.velocity_sigma_mps = 2.0;
  const surveillance::AsterixToPlot convert(f.asterix[0], f);
  const geo::LocalFrame frame(kOrigin);
  const geo::Geodetic at = frame.ToGeodetic({-1500.0, 2500.0, 300.0});
  feeds::AsterixSystemTrack r;
  r.sac = 7;
  r.sic = 1;
  r.track_number = 4711;
  r.time_of_track_s = 43200.5;
  r.latitude_deg = at.latitude_deg;
  r.longitude_deg = at.longitude_deg;
  r.vx_mps = 50.0;
  r.vy_mps = -20.0;
  r.flight_level = (453.0 + 300.0) / geo::kMetresPerFoot / 100.0;
  r.address = 0x4CA2D6;
  r.callsign = "EIN42";
  feeds::AsterixTrackAccuracy accuracy;
  accuracy.sigma_x_m = 15.0;
  accuracy.sigma_y_m = 25.0;
  accuracy.sigma_vx_mps = 1.5;
  accuracy.sigma_vy_mps = 1.5;
  r.accuracy = accuracy;
  const feeds::AsterixSystemTrack tracks[] = {r};
  auto block = feeds::EncodeAsterixBlock(tracks);
  ASSERT_TRUE(block.ok()) << block.error().message;
  const std::vector<tracking::SystemTrack> out = SystemTracks(convert, block.value());
  ASSERT_EQ(out.size(), 1U);
  const tracking::SystemTrack& t = out[0];
  EXPECT_EQ(t.key, "7-1-4711");
  EXPECT_EQ(t.sensor_id, "radar7");
  EXPECT_EQ(t.stamp_ns, kNoon + 500'000'000);
  EXPECT_LT((t.position - Vec2(-1500.0, 2500.0)).norm(), 0.5) << "I062/105: 180/2^25 ° ≈ 0.6 m";
  EXPECT_EQ(t.velocity, Vec2(50.0, -20.0));
  EXPECT_DOUBLE_EQ(t.position_covariance(0, 0), 15.0 * 15.0);
  EXPECT_DOUBLE_EQ(t.position_covariance(1, 1), 25.0 * 25.0);
  EXPECT_DOUBLE_EQ(t.velocity_covariance(0, 0), 1.5 * 1.5);
  EXPECT_EQ(t.external_id, "4CA2D6");
  EXPECT_EQ(t.callsign, "EIN42");
  ASSERT_TRUE(t.altitude_m);
  EXPECT_NEAR(*t.altitude_m, 300.0, 4.0);
  EXPECT_FALSE(t.ended);

  // Cartesian only: from the source's site, 1 km south of the origin.
  feeds::AsterixSystemTrack cartesian = r;
  cartesian.latitude_deg.reset();
  cartesian.longitude_deg.reset();
  cartesian.x_m = 200.0;
  cartesian.y_m = 400.0;
  std::string dropped;
  auto c = convert.System(cartesian, dropped);
  ASSERT_TRUE(c) << dropped;
  EXPECT_LT((c->position - Vec2(200.0, -600.0)).norm(), 0.05);
  cartesian.sic = 2;  // the ground station: no site, no reference point
  EXPECT_FALSE(convert.System(cartesian, dropped));
  EXPECT_EQ(dropped, "no_site");
  feeds::AsterixTrackStatus status;
  status.last_message = true;
  r.status = status;
  auto last = convert.System(r, dropped);
  ASSERT_TRUE(last);
  EXPECT_TRUE(last->ended);
}

// CAT062 altitude and category through the encoder, the decoder and
// AsterixToPlot (feeds::AsterixSystemTrackAltitude/Category): I062/136
// alone is a pressure altitude through QNH and N; I062/130 with MRH and a
// GNSS SRC is geometric even with I062/136 beside it; I062/135 with its QNH
// bit is above mean sea level already; I062/130 of a default height is no
// altitude; EMC 13 (B6, UAV) is a UAS even with an aircraft address.
TEST(AsterixToPlot, ASystemTracksAltitudeKeepsItsDatumAndEmcGivesTheCategory) {
  surveillance::FeedOptions f = Feeds();
  f.qnh_hpa = 1033.25;  // ~166 m above the standard atmosphere's reading
  f.geoid_undulation_m = 47.0;
  const surveillance::AsterixToPlot convert(f.asterix[0], f);
  const geo::Geodetic at = geo::LocalFrame(kOrigin).ToGeodetic({-1500.0, 2500.0, 300.0});
  const double ellipsoidal_m = kOrigin.height_m + 300.0;
  const double msl_m = ellipsoidal_m - 47.0;
  feeds::AsterixSystemTrack base;
  base.sac = 7;
  base.sic = 1;
  base.time_of_track_s = 43200.5;
  base.latitude_deg = at.latitude_deg;
  base.longitude_deg = at.longitude_deg;
  base.vx_mps = 10.0;
  base.vy_mps = 0.0;
  std::vector<feeds::AsterixSystemTrack> records;
  feeds::AsterixSystemTrack pressure = base;  // 1: I062/136 only
  pressure.track_number = 1;
  pressure.flight_level = msl_m / geo::kMetresPerFoot / 100.0;
  records.push_back(pressure);
  feeds::AsterixSystemTrack geometric = base;  // 2: MRH, I062/130 SRC 1 GNSS, and I062/136
  geometric.track_number = 2;
  geometric.geometric_altitude_ft = ellipsoidal_m / geo::kMetresPerFoot;
  geometric.flight_level = 100.0;
  feeds::AsterixTrackStatus gnss;
  gnss.geometric_height_reliable = true;
  gnss.altitude_source = 1;
  geometric.status = gnss;
  records.push_back(geometric);
  feeds::AsterixSystemTrack qnh = base;  // 3: I062/135 with QNH
  qnh.track_number = 3;
  qnh.barometric_altitude_fl = msl_m / geo::kMetresPerFoot / 100.0;
  qnh.barometric_altitude_qnh = true;
  records.push_back(qnh);
  feeds::AsterixSystemTrack guessed = base;  // 4: I062/130 of a default height only
  guessed.track_number = 4;
  guessed.geometric_altitude_ft = ellipsoidal_m / geo::kMetresPerFoot;
  feeds::AsterixTrackStatus default_height;
  default_height.geometric_height_reliable = true;
  default_height.altitude_source = 6;
  guessed.status = default_height;
  records.push_back(guessed);
  feeds::AsterixSystemTrack uas = base;  // 5: EMC 13 and an address
  uas.track_number = 5;
  uas.address = 0x3C6DD4;
  uas.emitter_category = 13;
  records.push_back(uas);
  feeds::AsterixSystemTrack manned = base;  // 6: an address, no EMC
  manned.track_number = 6;
  manned.address = 0x4CA2D6;
  records.push_back(manned);

  auto block = feeds::EncodeAsterixBlock(std::span<const feeds::AsterixSystemTrack>(records));
  ASSERT_TRUE(block.ok()) << block.error().message;
  const std::vector<tracking::SystemTrack> out = SystemTracks(convert, block.value());
  ASSERT_EQ(out.size(), records.size());

  // 1: the pressure altitude msl_m read through QNH 1033.25 hPa, + N − h₀;
  // 1/4 FL = 7.6 m.
  ASSERT_TRUE(out[0].altitude_m);
  EXPECT_EQ(out[0].altitude_source, AltitudeSource::kPressure);
  const double through_qnh =
      geo::EllipsoidalHeight(geo::QnhAltitude(msl_m, 1033.25), 47.0) - kOrigin.height_m;
  EXPECT_NEAR(*out[0].altitude_m, through_qnh, 4.0);
  EXPECT_GT(*out[0].altitude_m, 300.0 + 100.0) << "QNH applied to a pressure altitude";
  EXPECT_EQ(out[0].category, ObjectCategory::kUnknown) << "no EMC, no address";
  // 2: geometric, 6.25 ft = 1.9 m; FL 100 (3 km) not taken.
  ASSERT_TRUE(out[1].altitude_m);
  EXPECT_EQ(out[1].altitude_source, AltitudeSource::kGeometric);
  EXPECT_NEAR(*out[1].altitude_m, 300.0, 1.0);
  // 3: above mean sea level already: + N − h₀, no QNH again.
  ASSERT_TRUE(out[2].altitude_m);
  EXPECT_EQ(out[2].altitude_source, AltitudeSource::kPressure);
  EXPECT_NEAR(*out[2].altitude_m, 300.0, 4.0);
  // 4: a default height is no measurement: unknown.
  EXPECT_FALSE(out[3].altitude_m);
  EXPECT_EQ(out[3].altitude_source, AltitudeSource::kUnknown);
  // 5, 6: EMC over the address; an address alone is a transponder.
  EXPECT_EQ(out[4].category, ObjectCategory::kUas);
  EXPECT_EQ(out[4].external_id, "3C6DD4");
  EXPECT_EQ(out[5].category, ObjectCategory::kMannedAircraft);

  // Into the fusion and out as a published track of its own: datum and
  // category kept.
  tracking::SystemTrackFusion fusion;
  for (const tracking::SystemTrack& t : out) fusion.Update(t);
  const std::vector<tracking::Track> published = fusion.Fuse({}, kNoon + kNsPerSecond);
  ASSERT_EQ(published.size(), out.size());
  for (const tracking::Track& t : published) {
    if (t.track_id == "S7-1-2") {
      EXPECT_EQ(t.altitude_source, AltitudeSource::kGeometric);
      ASSERT_TRUE(t.altitude_m);
      EXPECT_NEAR(*t.altitude_m, 300.0, 1.0);
    }
    if (t.track_id == "S7-1-5") {
      EXPECT_EQ(t.category, ObjectCategory::kUas);
    }
  }
}

TEST(RemoteIdEmitter, ADronesPackIsATrackablePlotWithItsOperator) {
  surveillance::FeedOptions f;
  f.origin = kOrigin;
  f.position_sigma_m = 10.0;
  const surveillance::RemoteIdToPlot convert(f);
  traffic::RemoteIdEmitter emitter(kOrigin, 1.0, 3);
  std::vector<tracking::Plot> plots;
  feeds::RemoteIdDecoder decoder(
      [&](const feeds::RemoteIdReport& r) {
        auto plot = convert(r, "rid");
        ASSERT_TRUE(plot);
        plots.push_back(*plot);
      },
      [](const feeds::RemoteIdError& e, std::int64_t) { ADD_FAILURE() << e.message; });
  // A drone flying east at 8 m/s, 1 Hz for 60 s: the reports' errors are
  // the emitter's σ = 1 m per axis, stated as "< 3 m" (95 %).
  double sum_squares = 0.0;
  for (int k = 0; k < 60; ++k) {
    const StampNs now = kNoon + k * kNsPerSecond;
    const Vec2 truth(-200.0 + 8.0 * k, 50.0);
    const std::vector<traffic::RemoteIdTarget> drones = {{"drone1", truth, Vec2(8.0, 0.0), 40.0}};
    for (const auto& d : emitter.Due(now, drones)) decoder.Feed(d, now + 20'000'000);
    ASSERT_EQ(plots.size(), static_cast<std::size_t>(k + 1));
    const tracking::Plot& p = plots.back();
    EXPECT_NEAR(p.stamp_ns, now, 50'000'000) << "tenths of a second past the hour";
    sum_squares += (p.position - truth).squaredNorm();
    EXPECT_LT((p.position - truth).norm(), 5.0);
  }
  const double rms_per_axis = std::sqrt(sum_squares / 120.0);
  EXPECT_GT(rms_per_axis, 0.6);
  EXPECT_LT(rms_per_axis, 1.4);
  const tracking::Plot& p = plots.back();
  EXPECT_EQ(p.source, TrackSource::kRemoteId);
  EXPECT_EQ(p.external_id, "WCdrone1");
  EXPECT_NEAR(std::sqrt(p.covariance(0, 0)), 3.0 / 2.4477, 1e-3) << "category < 3 m";
  ASSERT_TRUE(p.altitude_m);
  EXPECT_NEAR(*p.altitude_m, 40.0, 0.5);
  ASSERT_TRUE(p.velocity);
  EXPECT_NEAR(p.velocity->x(), 8.0, 0.25);
  EXPECT_NEAR(p.velocity->y(), 0.0, 0.25);
  // The operator stands where the drone was first heard.
  ASSERT_TRUE(p.operator_position);
  EXPECT_LT((*p.operator_position - Vec2(-200.0, 50.0)).norm(), 5.0);
}

}  // namespace
}  // namespace wellclear
