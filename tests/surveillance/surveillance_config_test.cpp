// The configuration files of wellclear-traffic and wellclear-tracker (the
// shipped ones load; errors name file, line and field) and the tracker's
// conversions between bus and tracking types.
#include <gtest/gtest.h>
#include <string>

#include "surveillance_tracker_app.hpp"
#include "tracker_config.hpp"
#include "traffic_config.hpp"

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
  const Track b = surveillance::ToBusTrack(t);
  EXPECT_EQ(b.track_id, "T7");
  EXPECT_EQ(b.source, TrackSource::kFused);
  EXPECT_EQ(b.status, TrackStatus::kCoasting);
  EXPECT_EQ(b.external_id, "uav1");
  EXPECT_EQ(b.position, t.position);
  EXPECT_EQ(b.velocity, t.velocity);
  EXPECT_DOUBLE_EQ(b.quality, 0.8);
}

}  // namespace
}  // namespace wellclear
