// The configuration files of wellclear-traffic and wellclear-tracker (the
// shipped ones load; errors name file, line and field) and the tracker's
// conversions between bus and tracking types.
#include <cmath>
#include <gtest/gtest.h>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "feed_plots.hpp"
#include "sbs_emitter.hpp"
#include "surveillance_tracker_app.hpp"
#include "tracker_config.hpp"
#include "traffic_config.hpp"

#include "wellclear/feeds/remote_id.hpp"
#include "wellclear/feeds/sbs.hpp"
#include "wellclear/geo/altitude.hpp"
#include "wellclear/geo/units.hpp"

namespace wellclear {
namespace {

const std::string kSource = WELLCLEAR_SOURCE_DIR;

TEST(TrafficConfig, ShippedFileLoadsWithItsScenarioRelativeToIt) {
  auto loaded = traffic::LoadTrafficConfig(kSource + "/deploy/configs/traffic.textproto", {});
  ASSERT_TRUE(loaded.ok()) << loaded.error().message;
  const traffic::TrafficOptions& o = loaded.value();
  EXPECT_EQ(o.service_id, "traffic");
  EXPECT_EQ(o.scenario.name, "paper_converging");
  ASSERT_EQ(o.scenario.obstacles.size(), 1U);
  ASSERT_EQ(o.radars.size(), 1U);
  EXPECT_EQ(o.radars[0].params.sensor_id, "radar1");
  EXPECT_DOUBLE_EQ(o.radars[0].params.position_sigma_m, 2.0);
  EXPECT_DOUBLE_EQ(o.radars[0].params.detection_probability, 0.9);
  EXPECT_DOUBLE_EQ(o.radars[0].params.update_period_s, 0.1);
  EXPECT_TRUE(o.radars[0].sees_vehicles);
  EXPECT_DOUBLE_EQ(o.truth_rate_hz, 10.0);
  EXPECT_DOUBLE_EQ(o.motion_step_s, 0.02);
}

TEST(TrafficConfig, OverridesReplaceScenarioAndSeed) {
  traffic::TrafficOverrides over;
  over.scenario = kSource + "/deploy/scenarios/paper_head_on.textproto";
  over.seed = 99;
  auto loaded = traffic::LoadTrafficConfig(kSource + "/deploy/configs/traffic.textproto", over);
  ASSERT_TRUE(loaded.ok()) << loaded.error().message;
  EXPECT_EQ(loaded.value().seed, 99U);
  EXPECT_EQ(loaded.value().scenario.name, "paper_head_on");
}

TEST(TrackerConfig, ShippedFileLoadsAndDefaultsAreTheLibrarys) {
  auto loaded = surveillance::LoadTrackerConfig(kSource + "/deploy/configs/tracker.textproto");
  ASSERT_TRUE(loaded.ok()) << loaded.error().message;
  EXPECT_EQ(loaded.value().service_id, "tracker");
  EXPECT_DOUBLE_EQ(loaded.value().publish_rate_hz, 10.0);
  auto empty = surveillance::ParseTrackerConfig("", "empty");
  ASSERT_TRUE(empty.ok()) << empty.error().message;
  const tracking::TrackerConfig defaults;
  EXPECT_EQ(empty.value().tracker.confirm_hits, defaults.confirm_hits);
  EXPECT_DOUBLE_EQ(empty.value().tracker.process_noise_q, defaults.process_noise_q);
  EXPECT_FALSE(empty.value().publish_tentative);
}

TEST(TrackerConfig, ErrorsNameFileLineAndField) {
  auto bad = surveillance::ParseTrackerConfig(
      "publish_rate_hz: 0\nconfirm_window: 4\nconfirm_hits: 5\nradar_radius_m: -1\n", "t.txt");
  ASSERT_FALSE(bad.ok());
  const std::string& m = bad.error().message;
  EXPECT_NE(m.find("t.txt:1: publish_rate_hz: "), std::string::npos) << m;
  EXPECT_NE(m.find("t.txt:3: confirm_hits: "), std::string::npos) << m;
  EXPECT_NE(m.find("t.txt:4: radar_radius_m: "), std::string::npos) << m;
}

// Infinity is not a positive value (issue 17: every check of
// wellclear/core/checks.hpp rejects it); the identified coast time and the
// cooperative sigmas used to accept it.
TEST(TrackerConfig, InfinityIsNotAPositiveValue) {
  auto bad = surveillance::ParseTrackerConfig(
      "identified_coast_after_s: inf\ncooperative_position_sigma_m: inf\n"
      "cooperative_velocity_sigma_mps: inf\n",
      "t.txt");
  ASSERT_FALSE(bad.ok());
  const std::string& m = bad.error().message;
  EXPECT_NE(
      m.find("t.txt:1: identified_coast_after_s: identified_coast_after_s = inf: must be > 0"),
      std::string::npos)
      << m;
  EXPECT_NE(m.find("t.txt:2: cooperative_position_sigma_m: cooperative.position_sigma_m = inf"),
            std::string::npos)
      << m;
  EXPECT_NE(m.find("t.txt:3: cooperative_velocity_sigma_mps: "), std::string::npos) << m;
}

TEST(TrackerConfig, LatencyFirstByDefaultThePeriodicCycleOneLineAway) {
  auto defaults = surveillance::ParseTrackerConfig("", "t.txt");
  ASSERT_TRUE(defaults.ok()) << defaults.error().message;
  EXPECT_TRUE(defaults.value().publish_on_plot);
  // Feeds wake the loop too: without DDS plots it still means something.
  auto feeds_only = surveillance::ParseTrackerConfig("dds_plots: false\n", "t.txt");
  ASSERT_TRUE(feeds_only.ok()) << feeds_only.error().message;
  EXPECT_TRUE(feeds_only.value().publish_on_plot);
  auto periodic = surveillance::ParseTrackerConfig("publish_on_plot: false\n", "t.txt");
  ASSERT_TRUE(periodic.ok()) << periodic.error().message;
  EXPECT_FALSE(periodic.value().publish_on_plot);
}

TEST(TrackerConfig, PlotSensorsNameTheSensorsWhosePlotsAreTaken) {
  auto two = surveillance::ParseTrackerConfig(
      "plot_sensors: \"radar1\"\nplot_sensors: \"radar2\"\n", "t.txt");
  ASSERT_TRUE(two.ok()) << two.error().message;
  EXPECT_EQ(two.value().plot_sensors, (std::vector<std::string>{"radar1", "radar2"}));
  auto empty =
      surveillance::ParseTrackerConfig("plot_sensors: \"radar1\"\nplot_sensors: \"\"\n", "t.txt");
  ASSERT_FALSE(empty.ok());
  EXPECT_NE(empty.error().message.find("t.txt:2: plot_sensors[1]: "), std::string::npos)
      << empty.error().message;
}

TEST(TrackerConfig, ShippedSbsFileReadsTheReceiverOnPort30003) {
  auto loaded = surveillance::LoadTrackerConfig(kSource + "/deploy/configs/tracker_sbs.textproto");
  ASSERT_TRUE(loaded.ok()) << loaded.error().message;
  const surveillance::FeedOptions& f = loaded.value().feeds;
  ASSERT_EQ(f.sbs.size(), 1U);
  EXPECT_EQ(f.sbs[0].host, "127.0.0.1");
  EXPECT_EQ(f.sbs[0].port, 30003);
  EXPECT_EQ(f.sbs[0].name, "receiver");
  EXPECT_DOUBLE_EQ(f.sbs[0].reconnect_max_s, 10.0);
  EXPECT_DOUBLE_EQ(f.origin.latitude_deg, 48.3538);
  ASSERT_TRUE(f.altitude_layer.has_value());
  EXPECT_DOUBLE_EQ(f.altitude_layer->band_m, 300.0);
  EXPECT_TRUE(loaded.value().dds_plots);
}

TEST(TrackerConfig, ShippedBeastFileDecodesModeSAgainstTheReceiver) {
  auto loaded =
      surveillance::LoadTrackerConfig(kSource + "/deploy/configs/tracker_beast.textproto");
  ASSERT_TRUE(loaded.ok()) << loaded.error().message;
  const surveillance::FeedOptions& f = loaded.value().feeds;
  ASSERT_EQ(f.beast.size(), 1u);
  EXPECT_EQ(f.beast[0].port, 30005);
  EXPECT_EQ(f.beast[0].name, "receiver");
  ASSERT_TRUE(f.receiver);
  EXPECT_DOUBLE_EQ(f.receiver->latitude_deg, 48.3538);
  EXPECT_FALSE(f.empty());
  // A raw feed's errors name its own block.
  auto bad = surveillance::ParseTrackerConfig(
      "origin { latitude_deg: 48 longitude_deg: 11 }\nraw { port: 0 }\nreceiver { latitude_deg: 91 "
      "}\n",
      "t.textproto");
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.error().message.find("t.textproto:2: raw[0].host: host: missing"),
            std::string::npos)
      << bad.error().message;
  EXPECT_NE(bad.error().message.find("raw[0].port: port = 0"), std::string::npos);
  EXPECT_NE(bad.error().message.find("receiver.latitude_deg: latitude_deg = 91"),
            std::string::npos);
  // What the decoder takes: surface positions off and MLAT on by default,
  // each set per feed; an SBS-1 feed has neither.
  EXPECT_FALSE(f.beast[0].allow_surface);
  EXPECT_TRUE(f.beast[0].accept_mlat);
  auto set = surveillance::ParseTrackerConfig(
      "origin { latitude_deg: 48 longitude_deg: 11 }\n"
      "beast { host: \"h\" port: 30005 allow_surface: true accept_mlat: false }\n"
      "raw { host: \"h\" port: 30002 allow_surface: true }\n",
      "t.textproto");
  ASSERT_TRUE(set.ok()) << set.error().message;
  EXPECT_TRUE(set.value().feeds.beast[0].allow_surface);
  EXPECT_FALSE(set.value().feeds.beast[0].accept_mlat);
  EXPECT_EQ(set.value().feeds.beast[0].name, "beast-h:30005");
  EXPECT_TRUE(set.value().feeds.raw[0].allow_surface);
  EXPECT_TRUE(set.value().feeds.raw[0].accept_mlat);
  auto sbs = surveillance::ParseTrackerConfig(
      "origin { latitude_deg: 48 longitude_deg: 11 }\nsbs { host: \"h\" port: 30003 "
      "allow_surface: true }\n",
      "t.textproto");
  ASSERT_FALSE(sbs.ok());
  EXPECT_NE(sbs.error().message.find("allow_surface"), std::string::npos) << sbs.error().message;
}

TEST(TrackerConfig, ShippedGdl90FileListensOnPort4000) {
  auto loaded =
      surveillance::LoadTrackerConfig(kSource + "/deploy/configs/tracker_gdl90.textproto");
  ASSERT_TRUE(loaded.ok()) << loaded.error().message;
  const surveillance::FeedOptions& f = loaded.value().feeds;
  ASSERT_EQ(f.gdl90.size(), 1u);
  EXPECT_EQ(f.gdl90[0].host, "127.0.0.1");
  EXPECT_EQ(f.gdl90[0].port, 4000);
  EXPECT_EQ(f.gdl90[0].name, "stratux");
}

TEST(TrackerConfig, FeedErrorsNameFileLineAndField) {
  const std::string text =
      "sbs { host: \"\" port: 70000 }\n"                      // line 1
      "sbs { host: \"a\" port: 1 reconnect_initial_s: 0 }\n"  // line 2
      "json { url: \"ftp://x\" period_s: -1 }\n"              // line 3
      "capture { file: \"missing.capture\" speed: 0 }\n"      // line 4
      "sbs { host: \"a\" port: 1 }\n"                         // line 5: same name as line 2
      "altitude_layer { band_m: 0 }\n";                       // line 6
  auto loaded = surveillance::ParseTrackerConfig(text, "/tmp/t.textproto");
  ASSERT_FALSE(loaded.ok());
  const std::string& m = loaded.error().message;
  for (const char* expected :
       {"/tmp/t.textproto:1: sbs[0].host: host: missing",
        "/tmp/t.textproto:1: sbs[0].port: port = 70000: must be 1 to 65535",
        "/tmp/t.textproto:2: sbs[1].reconnect_initial_s: reconnect_initial_s = 0: must be > 0",
        "/tmp/t.textproto:3: json[0].url: url 'ftp://x': must start with http:// or https://",
        "/tmp/t.textproto:3: json[0].period_s: period_s = -1: must be > 0",
        "/tmp/t.textproto:4: capture[0].file: file '/tmp/missing.capture': no such file",
        "/tmp/t.textproto:4: capture[0].speed: speed = 0: must be > 0",
        "sbs[2].name: name 'sbs-a:1': two feeds with one name",
        "/tmp/t.textproto:6: altitude_layer.band_m: band_m = 0: must be > 0", "origin: missing"}) {
    EXPECT_NE(m.find(expected), std::string::npos) << "missing: " << expected << "\nin:\n" << m;
  }
}

TEST(TrackerConfig, OriginMustBeOnTheEarth) {
  auto loaded = surveillance::ParseTrackerConfig(
      "origin { latitude_deg: 91 longitude_deg: -181 }\nsbs { host: \"h\" port: 30003 }\n", "t");
  ASSERT_FALSE(loaded.ok());
  EXPECT_NE(
      loaded.error().message.find("origin.latitude_deg: latitude_deg = 91: must be -90 to 90"),
      std::string::npos)
      << loaded.error().message;
  EXPECT_NE(loaded.error().message.find("origin.longitude_deg"), std::string::npos);
}

// Aircraft 3C6DD4's report of a position at `t`.
feeds::AircraftReport ReportAt(double latitude_deg, double longitude_deg, StampNs t) {
  feeds::AircraftReport r;
  r.icao = "3C6DD4";
  r.latitude_deg = latitude_deg;
  r.longitude_deg = longitude_deg;
  r.position_ns = t;
  return r;
}

TEST(ReportToPlot, AnAdsbReportIsAnIdentifiedPlotInTheLocalFrameInsideTheLayer) {
  surveillance::FeedOptions options;
  options.origin = {48.3538, 11.7861, 453.0};
  options.position_sigma_m = 10.0;
  options.altitude_layer = surveillance::AltitudeLayer{120.0, 300.0};
  const surveillance::ReportToPlot convert(options);
  const geo::LocalFrame frame(options.origin);
  const geo::Geodetic at = frame.ToGeodetic({250.0, -400.0, 100.0});

  feeds::AircraftReport r = ReportAt(at.latitude_deg, at.longitude_deg, 123);
  r.callsign = "DLH7AB";
  r.altitude_ft = (453.0 + 100.0) / geo::kMetresPerFoot;
  const auto plot = convert(r, "receiver");
  ASSERT_TRUE(plot.has_value());
  EXPECT_EQ(plot->sensor_id, "receiver");
  EXPECT_EQ(plot->stamp_ns, 123);
  EXPECT_EQ(plot->source, TrackSource::kAdsb);
  EXPECT_EQ(plot->external_id, "3C6DD4");
  EXPECT_EQ(plot->callsign, "DLH7AB");
  EXPECT_NEAR(plot->position.x(), 250.0, 1e-4);
  EXPECT_NEAR(plot->position.y(), -400.0, 1e-4);
  ASSERT_TRUE(plot->altitude_m.has_value());
  EXPECT_NEAR(*plot->altitude_m, 100.0, 1e-9);
  EXPECT_DOUBLE_EQ(plot->covariance(0, 0), 100.0);

  r.altitude_ft = (453.0 + 120.0 + 301.0) / geo::kMetresPerFoot;  // above the layer
  EXPECT_FALSE(convert(r, "receiver").has_value());
  r.altitude_ft.reset();  // no altitude: kept
  EXPECT_TRUE(convert(r, "receiver").has_value());
  EXPECT_FALSE(convert(r, "receiver")->altitude_m.has_value());

  // drop_unknown_altitude: the same report dropped; one with an altitude in
  // the layer still kept.
  options.altitude_layer->drop_unknown_altitude = true;
  const surveillance::ReportToPlot dropping(options);
  EXPECT_FALSE(dropping(r, "receiver").has_value());
  r.altitude_ft = (453.0 + 100.0) / geo::kMetresPerFoot;
  EXPECT_TRUE(dropping(r, "receiver").has_value());
}

// A multilateration position is a plot of source MLAT; an ADS-B position's
// σ comes from its NACp (its 95 % bound / 2.448, as CAT021's), else the
// feeds' σ.
TEST(ReportToPlot, MlatIsItsOwnSourceAndNacpGivesTheSigma) {
  surveillance::FeedOptions options;
  options.origin = {48.3538, 11.7861, 453.0};
  options.position_sigma_m = 10.0;
  const surveillance::ReportToPlot convert(options);
  feeds::AircraftReport r = ReportAt(48.36, 11.79, 5);
  r.nac_p = 10;  // EPU < 10 m
  auto plot = convert(r, "receiver");
  ASSERT_TRUE(plot);
  EXPECT_EQ(plot->source, TrackSource::kAdsb);
  EXPECT_NEAR(std::sqrt(plot->covariance(0, 0)), 10.0 / 2.4477, 1e-3);
  EXPECT_DOUBLE_EQ(plot->covariance(0, 1), 0.0);
  r.nac_p = 8;  // EPU < 0.05 NM = 92.6 m
  EXPECT_NEAR(std::sqrt(convert(r, "receiver")->covariance(1, 1)), 92.6 / 2.4477, 1e-2);
  for (const int unknown : {0, 12, -1}) {
    r.nac_p = unknown;
    EXPECT_DOUBLE_EQ(convert(r, "receiver")->covariance(0, 0), 100.0) << unknown;
  }
  EXPECT_FALSE(surveillance::NacpSigmaM(std::nullopt).has_value());
  EXPECT_DOUBLE_EQ(*surveillance::NacpSigmaM(11), 3.0 / feeds::kRemoteIdCircular95);
  r.nac_p.reset();
  r.mlat = true;
  plot = convert(r, "receiver");
  EXPECT_EQ(plot->source, TrackSource::kMlat);
  EXPECT_DOUBLE_EQ(plot->covariance(0, 0), 100.0);
  EXPECT_EQ(plot->external_id, "3C6DD4");
}

TEST(ReportToPlot, EachDatumIsPutAboveTheOriginItsOwnWay) {
  // Origin 453 m above the ellipsoid; QNH 1023.25 hPa; N = 47 m (EGM96
  // near Munich).
  surveillance::FeedOptions options;
  options.origin = {48.3538, 11.7861, 453.0};
  options.qnh_hpa = 1023.25;
  options.geoid_undulation_m = 47.0;
  const surveillance::ReportToPlot convert(options);
  feeds::AircraftReport r = ReportAt(48.3538, 11.7861, 1);
  // Barometric 0 ft at QNH 1023.25: 82.91 m above mean sea level (ICAO
  // standard atmosphere, geo/altitude.hpp), + N above the ellipsoid.
  r.altitude_ft = 0.0;
  const auto baro = convert(r, "rx");
  ASSERT_TRUE(baro && baro->altitude_m);
  EXPECT_NEAR(*baro->altitude_m, geo::QnhAltitude(0.0, 1023.25) + 47.0 - 453.0, 1e-9);
  EXPECT_NEAR(*baro->altitude_m, 82.91 + 47.0 - 453.0, 0.01);
  EXPECT_EQ(baro->altitude_source, AltitudeSource::kPressure);
  EXPECT_EQ(baro->category, ObjectCategory::kMannedAircraft);
  // A geometric height (ADS-B TC 20–22): above the ellipsoid, no QNH, no N.
  r.altitude_ft = 2000.0;
  r.altitude_geometric = true;
  const auto geometric = convert(r, "rx");
  EXPECT_NEAR(*geometric->altitude_m, 2000.0 * 0.3048 - 453.0, 1e-9);
  EXPECT_EQ(geometric->altitude_source, AltitudeSource::kGeometric);
  // Barometric with the aircraft's GNSS − baro difference: geometric.
  r.altitude_geometric = false;
  r.gnss_minus_baro_ft = 175.0;
  const auto corrected = convert(r, "rx");
  EXPECT_NEAR(*corrected->altitude_m, 2175.0 * 0.3048 - 453.0, 1e-9);
  EXPECT_EQ(corrected->altitude_source, AltitudeSource::kGeometric);
  // The emitter category a feed reported, and a vertical rate.
  r.category = feeds::CategoryOfEmitter('A', 7);
  r.vertical_rate_fpm = -600.0;
  r.velocity_ns = 1;
  const auto heli = convert(r, "rx");
  EXPECT_EQ(heli->category, ObjectCategory::kRotorcraft);
  EXPECT_NEAR(*heli->vertical_speed_mps, -600.0 * 0.3048 / 60.0, 1e-12);
  EXPECT_EQ(feeds::CategoryOfEmitter('B', 6), ObjectCategory::kUas);
  EXPECT_EQ(feeds::CategoryOfEmitter('B', 2), ObjectCategory::kBalloon);
  EXPECT_EQ(feeds::CategoryOfEmitter('A', 3), ObjectCategory::kMannedAircraft);
  EXPECT_EQ(feeds::CategoryOfEmitter('C', 3), ObjectCategory::kUnknown);
}

TEST(TrackerConfig, QnhAndGeoidUndulationAreChecked) {
  const std::string base = R"(origin { latitude_deg: 48 longitude_deg: 11 height_m: 400 }
    sbs { host: "127.0.0.1" port: 30003 } )";
  EXPECT_TRUE(surveillance::ParseTrackerConfig(base + "qnh_hpa: 1002 geoid_undulation_m: 47", "t"));
  const auto qnh = surveillance::ParseTrackerConfig(base + "qnh_hpa: 29.92", "t");
  ASSERT_FALSE(qnh);
  EXPECT_NE(qnh.error().message.find("qnh_hpa"), std::string::npos);
  const auto n = surveillance::ParseTrackerConfig(base + "geoid_undulation_m: 470", "t");
  ASSERT_FALSE(n);
  EXPECT_NE(n.error().message.find("geoid_undulation_m"), std::string::npos);
}

TEST(SbsEmitter, SendsCallsignEveryFiveSecondsAndPositionsAtOneToTwoHertz) {
  traffic::SbsEmitter emitter({48.0, 11.0, 500.0}, 7);
  const std::vector<traffic::SbsTarget> targets = {
      {"ABC123", "TEST1", Vec2(100.0, 200.0), Vec2(0.0, 40.0), 60.0}};
  std::map<int, std::vector<StampNs>> sent;  // by MSG type
  const StampNs t0 = 1'800'000'000'000'000'000;
  for (StampNs t = t0; t < t0 + SecondsToNs(60.0); t += 10'000'000) {
    const std::string lines = emitter.Due(t, targets);
    feeds::LineSplitter split;
    split.Feed(lines, [&](std::string_view line) {
      auto parsed = feeds::ParseSbsLine(line);
      ASSERT_TRUE(std::holds_alternative<feeds::SbsMessage>(parsed)) << line;
      const auto& m = std::get<feeds::SbsMessage>(parsed);
      sent[m.transmission_type].push_back(t);
      if (m.transmission_type == 3) {
        const geo::LocalPoint p = geo::LocalFrame({48.0, 11.0, 500.0})
                                      .ToLocal({*m.latitude_deg, *m.longitude_deg, 560.0});
        EXPECT_NEAR(p.east_m, 100.0, 0.1);
        EXPECT_NEAR(p.north_m, 200.0, 0.1);
        EXPECT_NEAR(*m.altitude_ft * geo::kMetresPerFoot, 560.0, 0.2);
      }
      if (m.transmission_type == 4) {
        EXPECT_NEAR(*m.track_deg, 0.0, 0.05);
        EXPECT_NEAR(*m.ground_speed_kt * geo::kMpsPerKnot, 40.0, 0.03);
      }
    });
  }
  EXPECT_EQ(sent[1].size(), 12U);  // 0, 5, ..., 55 s
  for (int type : {3, 4}) {
    const auto& at = sent[type];
    ASSERT_GE(at.size(), 60U) << type;
    ASSERT_LE(at.size(), 121U) << type;
    std::set<StampNs> gaps;
    for (std::size_t i = 1; i < at.size(); ++i) {
      const StampNs gap = at[i] - at[i - 1];
      EXPECT_GE(gap, 500'000'000 - 10'000'000);
      EXPECT_LE(gap, 1'000'000'000 + 10'000'000);
      gaps.insert(gap);
    }
    EXPECT_GT(gaps.size(), 10U) << "no jitter";
  }
}

TEST(TrackerConversions, PlotSourceFollowsIdentityAndTrackFieldsCarryOver) {
  Plot p;
  p.sensor_id = "r";
  p.stamp_ns = 5;
  p.position = Vec2(1, 2);
  p.covariance = Mat2::Identity() * 4.0;
  EXPECT_EQ(surveillance::FromBusPlot(p).source, TrackSource::kRadar);
  EXPECT_FALSE(surveillance::FromBusPlot(p).altitude_m.has_value());
  EXPECT_FALSE(surveillance::FromBusPlot(p).radius_m.has_value());
  p.external_id = "abc123";
  p.has_altitude = true;
  p.altitude_m = 300.0;
  const tracking::Plot q = surveillance::FromBusPlot(p);
  EXPECT_EQ(q.source, TrackSource::kAdsb);
  EXPECT_EQ(q.external_id, "abc123");
  EXPECT_DOUBLE_EQ(q.altitude_m.value_or(0.0), 300.0);
  EXPECT_EQ(q.covariance, p.covariance);

  tracking::Track t;
  t.track_id = "T7";
  t.stamp_ns = 9;
  t.source = TrackSource::kFused;
  t.external_id = "uav1";
  t.position = Vec2(3, 4);
  t.velocity = Vec2(-1, 0);
  t.position_covariance = Mat2::Identity();
  t.radius_m = 1.0;
  t.status = TrackStatus::kCoasting;
  t.quality = 0.8;
  t.source_stamp_ns = 8;
  const Track b = surveillance::ToBusTrack(t);
  EXPECT_EQ(b.track_id, "T7");
  EXPECT_EQ(b.source, TrackSource::kFused);
  EXPECT_EQ(b.status, TrackStatus::kCoasting);
  EXPECT_EQ(b.external_id, "uav1");
  EXPECT_EQ(b.position, t.position);
  EXPECT_EQ(b.velocity, t.velocity);
  EXPECT_DOUBLE_EQ(b.quality, 0.8);
  EXPECT_EQ(b.source_stamp_ns, 8);
}

}  // namespace
}  // namespace wellclear
