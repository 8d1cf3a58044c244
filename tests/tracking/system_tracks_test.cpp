// System tracks (ASTERIX CAT062) fused with ours: covariance intersection
// on known numbers, association by identity and by gating, the tracks
// published on their own and their end (system_tracks.hpp).
#include "wellclear/tracking/system_tracks.hpp"

#include <gtest/gtest.h>

namespace wellclear::tracking {
namespace {

constexpr StampNs kT0 = 1'700'000'000 * kNsPerSecond;

CvState Estimate(const Vec4& x, const Vec4& variances) {
  CvState s;
  s.x = x;
  s.P = variances.asDiagonal();
  return s;
}

// Each estimate good in one axis: ω = 1/2 by symmetry, and the result is
// better than either in both, P = (½ (1 + 1/100))⁻¹ = 1.9802.
TEST(CovarianceIntersection, TwoComplementaryEstimatesGiveTheKnownResult) {
  const CvState a = Estimate({0, 0, 1, 0}, {1, 100, 1, 100});
  const CvState b = Estimate({10, 10, 0, 1}, {100, 1, 100, 1});
  const CvState f = CovarianceIntersection(a, b);
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(f.P(i, i), 1.0 / (0.5 * 1.01), 1e-6) << i;
  // x = P (½ a⁻¹ x_a + ½ b⁻¹ x_b): east 1.9802 × ½ (0/1 + 10/100) = 0.099.
  EXPECT_NEAR(f.x(0), 1.0 / 1.01 * (0.0 + 0.1), 1e-6);
  EXPECT_NEAR(f.x(1), 1.0 / 1.01 * (0.0 + 10.0), 1e-6);
}

// One estimate far better: CI keeps it (ω at an end), never a result
// worse than the better input.
TEST(CovarianceIntersection, AFarBetterEstimateIsKept) {
  const CvState a = Estimate({0, 0, 0, 0}, {100, 100, 10, 10});
  const CvState b = Estimate({3, 4, 1, 1}, {1, 1, 0.1, 0.1});
  const CvState f = CovarianceIntersection(a, b);
  EXPECT_LE(f.P.trace(), b.P.trace() + 1e-9);
  EXPECT_NEAR(f.x(0), 3.0, 1e-6);
  EXPECT_NEAR(f.x(1), 4.0, 1e-6);
}

Track Ours(const std::string& id, const Vec2& p, const std::string& external_id = "") {
  Track t;
  t.track_id = id;
  t.stamp_ns = kT0;
  t.position = p;
  t.velocity = Vec2(10.0, 0.0);
  t.position_covariance = Mat2::Identity() * 4.0;
  t.state_covariance = Vec4(4, 4, 1, 1).asDiagonal();
  t.external_id = external_id;
  t.status = TrackStatus::kConfirmed;
  t.source = TrackSource::kRadar;
  return t;
}

SystemTrack Theirs(const std::string& key, const Vec2& p, const std::string& external_id = "") {
  SystemTrack s;
  s.key = key;
  s.sensor_id = "sdps";
  s.stamp_ns = kT0;
  s.position = p;
  s.velocity = Vec2(10.0, 0.0);
  s.position_covariance = Mat2::Identity() * 4.0;
  s.velocity_covariance = Mat2::Identity();
  s.external_id = external_id;
  s.callsign = "SYS1";
  return s;
}

TEST(SystemTrackFusion, TheSameAddressFusesEvenFarApart) {
  SystemTrackFusion fusion;
  fusion.Update(Theirs("0-9-1", Vec2(40.0, 0.0), "4CA2D6"));
  const std::vector<Track> ours = {Ours("T1", Vec2(0.0, 0.0), "4CA2D6"),
                                   Ours("T2", Vec2(41.0, 0.0))};
  const std::vector<Track> out = fusion.Fuse(ours, kT0);
  ASSERT_EQ(out.size(), 2U) << "fused into T1, nothing of its own";
  EXPECT_EQ(out[0].source, TrackSource::kFused);
  EXPECT_NEAR(out[0].position.x(), 20.0, 1e-6) << "equal covariances: the mean";
  EXPECT_EQ(out[0].callsign, "SYS1");
  EXPECT_EQ(out[1].source, TrackSource::kRadar) << "the nearer T2 is untouched";
  EXPECT_EQ(fusion.counters().fused_by_identity, 1);
}

TEST(SystemTrackFusion, WithoutAnAddressTheNearestInTheGateFusesAndTakesTheSystemsIdentity) {
  SystemTrackFusion fusion;
  fusion.Update(Theirs("0-9-2", Vec2(3.0, 0.0), "3C6DD4"));
  // d² = 3² / (4 + 4) = 1.125 for T1; T2 is out of the gate.
  const std::vector<Track> ours = {Ours("T1", Vec2(0.0, 0.0)), Ours("T2", Vec2(-30.0, 0.0))};
  const std::vector<Track> out = fusion.Fuse(ours, kT0);
  ASSERT_EQ(out.size(), 2U);
  EXPECT_EQ(out[0].source, TrackSource::kFused);
  EXPECT_EQ(out[0].external_id, "3C6DD4");
  EXPECT_NEAR(out[0].position.x(), 1.5, 1e-6);
  EXPECT_LE(out[0].position_covariance.trace(), 8.0 + 1e-9);
  EXPECT_EQ(fusion.counters().fused_by_gate, 1);
}

TEST(SystemTrackFusion, AnUnmatchedSystemTrackIsPublishedUntilItEnds) {
  SystemTrackFusion fusion;
  fusion.Update(Theirs("0-9-3", Vec2(500.0, 0.0)));
  const std::vector<Track> ours = {Ours("T1", Vec2(0.0, 0.0))};
  // Predicted to the cycle's time: 10 m/s for 0.5 s.
  std::vector<Track> out = fusion.Fuse(ours, kT0 + kNsPerSecond / 2);
  ASSERT_EQ(out.size(), 2U);
  EXPECT_EQ(out[1].track_id, "S0-9-3");
  EXPECT_EQ(out[1].source, TrackSource::kSystem);
  EXPECT_EQ(out[1].status, TrackStatus::kConfirmed);
  EXPECT_NEAR(out[1].position.x(), 505.0, 1e-9);
  EXPECT_GT(out[1].position_covariance(0, 0), 4.0) << "the prediction adds uncertainty";

  SystemTrack last = Theirs("0-9-3", Vec2(510.0, 0.0));
  last.stamp_ns = kT0 + kNsPerSecond;
  last.ended = true;
  fusion.Update(last);
  out = fusion.Fuse(ours, kT0 + kNsPerSecond);
  ASSERT_EQ(out.size(), 2U);
  EXPECT_EQ(out[1].track_id, "S0-9-3");
  EXPECT_EQ(out[1].status, TrackStatus::kDeleted) << "reported once";
  EXPECT_EQ(fusion.Fuse(ours, kT0 + 2 * kNsPerSecond).size(), 1U);
  EXPECT_EQ(fusion.counters().ended, 1);
}

TEST(SystemTrackFusion, SilentTracksAgeOutAndOldOrBrokenUpdatesAreRefused) {
  SystemTrackFusion fusion({.max_age_s = 5.0});
  SystemTrack s = Theirs("0-9-4", Vec2(500.0, 0.0));
  fusion.Update(s);
  SystemTrack older = s;
  older.stamp_ns -= kNsPerSecond;
  fusion.Update(older);
  SystemTrack broken = s;
  broken.position.x() = std::numeric_limits<double>::quiet_NaN();
  fusion.Update(broken);
  EXPECT_EQ(fusion.counters().rejected, 2);
  EXPECT_EQ(fusion.Fuse({}, kT0 + 4 * kNsPerSecond).size(), 1U);
  const std::vector<Track> out = fusion.Fuse({}, kT0 + 6 * kNsPerSecond);
  ASSERT_EQ(out.size(), 1U);
  EXPECT_EQ(out[0].status, TrackStatus::kDeleted);
  EXPECT_EQ(fusion.counters().expired, 1);
  EXPECT_EQ(fusion.size(), 0U);
}

// The system track's altitude with its datum and its category: carried by a
// track published on its own; taken by ours when it has none (an unknown
// category, no altitude), never over what ours has.
TEST(SystemTrackFusion, AltitudeSourceAndCategorySurviveAloneAndFused) {
  SystemTrackFusion fusion;
  SystemTrack geometric = Theirs("0-9-5", Vec2(500.0, 0.0));
  geometric.altitude_m = 120.0;
  geometric.altitude_source = AltitudeSource::kGeometric;
  geometric.category = ObjectCategory::kUas;
  fusion.Update(geometric);
  std::vector<Track> out = fusion.Fuse({}, kT0);
  ASSERT_EQ(out.size(), 1U);
  EXPECT_EQ(out[0].source, TrackSource::kSystem);
  ASSERT_TRUE(out[0].altitude_m);
  EXPECT_DOUBLE_EQ(*out[0].altitude_m, 120.0);
  EXPECT_EQ(out[0].altitude_source, AltitudeSource::kGeometric);
  EXPECT_EQ(out[0].category, ObjectCategory::kUas);

  // Fused into a track of ours without altitude or category: it takes both.
  SystemTrackFusion fused;
  SystemTrack pressure = Theirs("0-9-6", Vec2(2.0, 0.0), "3C6DD4");
  pressure.altitude_m = 300.0;
  pressure.altitude_source = AltitudeSource::kPressure;
  pressure.category = ObjectCategory::kMannedAircraft;
  fused.Update(pressure);
  out = fused.Fuse(std::vector<Track>{Ours("T1", Vec2(0.0, 0.0), "3C6DD4")}, kT0);
  ASSERT_EQ(out.size(), 1U);
  EXPECT_EQ(out[0].source, TrackSource::kFused);
  ASSERT_TRUE(out[0].altitude_m);
  EXPECT_DOUBLE_EQ(*out[0].altitude_m, 300.0);
  EXPECT_EQ(out[0].altitude_source, AltitudeSource::kPressure);
  EXPECT_EQ(out[0].category, ObjectCategory::kMannedAircraft);

  // Ours already has both: they stay ours.
  Track known = Ours("T1", Vec2(0.0, 0.0), "3C6DD4");
  known.altitude_m = 110.0;
  known.altitude_source = AltitudeSource::kGeometric;
  known.category = ObjectCategory::kRotorcraft;
  out = fused.Fuse(std::vector<Track>{known}, kT0);
  ASSERT_EQ(out.size(), 1U);
  EXPECT_DOUBLE_EQ(*out[0].altitude_m, 110.0);
  EXPECT_EQ(out[0].altitude_source, AltitudeSource::kGeometric);
  EXPECT_EQ(out[0].category, ObjectCategory::kRotorcraft);

  // A system track without altitude leaves ours without one, of unknown datum.
  SystemTrackFusion none;
  SystemTrack no_altitude = Theirs("0-9-7", Vec2(1.0, 0.0), "3C6DD4");
  none.Update(no_altitude);
  out = none.Fuse(std::vector<Track>{Ours("T1", Vec2(0.0, 0.0), "3C6DD4")}, kT0);
  ASSERT_EQ(out.size(), 1U);
  EXPECT_FALSE(out[0].altitude_m);
  EXPECT_EQ(out[0].altitude_source, AltitudeSource::kUnknown);
  EXPECT_EQ(out[0].category, ObjectCategory::kUnknown);
}

}  // namespace
}  // namespace wellclear::tracking
