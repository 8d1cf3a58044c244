// Cooperative vehicles: a track is taken for a vehicle only when position
// AND velocity agree, and the identity it then carries is sticky.
#include "wellclear/tracking/cooperative.hpp"

#include <cmath>
#include <gtest/gtest.h>
#include <random>
#include <vector>

#include "wellclear/tracking/tracker.hpp"

namespace wellclear::tracking {
namespace {

constexpr StampNs kT0 = 1'700'000'000 * kNsPerSecond;

Track TrackAt(const Vec2& position, const Vec2& velocity, std::string external_id = "") {
  Track t;
  t.track_id = "T";
  t.stamp_ns = kT0;
  t.position = position;
  t.velocity = velocity;
  t.state_covariance = Vec4(1.0, 1.0, 0.25, 0.25).asDiagonal();
  t.position_covariance = t.state_covariance.topLeftCorner<2, 2>();
  t.status = TrackStatus::kConfirmed;
  t.external_id = std::move(external_id);
  return t;
}

VehicleReport Vehicle(std::string id, const Vec2& position, const Vec2& velocity,
                      StampNs stamp = kT0) {
  return {std::move(id), stamp, position, velocity};
}

// Given a radar track of a vehicle, when the vehicle reports itself, then the
// tracker marks that track FUSED with the vehicle's id.
TEST(Cooperative, TrackerMarksTheVehiclesOwnTrackFused) {
  Tracker tracker;
  for (int k = 0; k < 20; ++k) {
    const StampNs t = kT0 + k * kNsPerSecond / 10;
    Plot p;
    p.stamp_ns = t;
    p.position = Vec2(1.0 * k, 50.0);  // 10 m/s east
    p.covariance = Mat2::Identity();
    ASSERT_TRUE(tracker.Update(std::vector<Plot>{p}, t).empty());
  }
  ASSERT_EQ(tracker.Tracks().size(), 1U);
  const StampNs t = kT0 + 19 * kNsPerSecond / 10 + kNsPerSecond / 20;  // 50 ms later
  const std::vector<VehicleReport> reports = {
      Vehicle("uav1", Vec2(19.5, 50.3), Vec2(10.0, 0.1), t)};
  EXPECT_EQ(tracker.FuseCooperative(reports), 1);
  const Track& track = tracker.Tracks()[0];
  EXPECT_EQ(track.source, TrackSource::kFused);
  EXPECT_EQ(track.external_id, "uav1");
  EXPECT_EQ(tracker.counters().vehicles_fused, 1);
  EXPECT_EQ(tracker.FuseCooperative(reports), 0);  // already its own
}

// Same place, opposite velocity: a different object passing by.
TEST(Cooperative, VehicleWithAVeryDifferentVelocityIsNotMatched) {
  const std::vector<Track> tracks = {TrackAt(Vec2(0.0, 0.0), Vec2(10.0, 0.0))};
  EXPECT_TRUE(MatchVehiclesToTracks(
                  tracks, std::vector{Vehicle("uav1", Vec2(0.5, 0.0), Vec2(-10.0, 0.0))}, {})
                  .empty());
  EXPECT_EQ(MatchVehiclesToTracks(tracks,
                                  std::vector{Vehicle("uav1", Vec2(0.5, 0.0), Vec2(9.5, 0.3))}, {})
                .size(),
            1U);
}

// Two vehicles crossing at one point with different velocities each get the
// track whose velocity is theirs.
TEST(Cooperative, VelocityDecidesBetweenTwoTracksAtTheSamePlace) {
  const std::vector<Track> tracks = {TrackAt(Vec2(0.0, 0.0), Vec2(0.0, 8.0)),
                                     TrackAt(Vec2(0.3, 0.0), Vec2(8.0, 0.0))};
  const std::vector<VehicleReport> vehicles = {Vehicle("east", Vec2(0.0, 0.0), Vec2(8.0, 0.0)),
                                               Vehicle("north", Vec2(0.3, 0.0), Vec2(0.0, 8.0))};
  const std::vector<VehicleMatch> matches = MatchVehiclesToTracks(tracks, vehicles, {});
  ASSERT_EQ(matches.size(), 2U);
  EXPECT_EQ(matches[0].vehicle, 0);
  EXPECT_EQ(matches[0].track, 1);
  EXPECT_EQ(matches[1].vehicle, 1);
  EXPECT_EQ(matches[1].track, 0);
}

// Identity is sticky: a track fused with uav1 cannot become uav2's, and uav1
// cannot take another track while its own lives; an ADS-B track is never a
// vehicle's; tentative tracks are not matched.
TEST(Cooperative, IdentitiesAreStickyAndForeignIdentitiesExcluded) {
  std::vector<Track> tracks = {TrackAt(Vec2(0.0, 0.0), Vec2(5.0, 0.0), "uav1"),
                               TrackAt(Vec2(100.0, 0.0), Vec2(5.0, 0.0), "a1b2c3"),
                               TrackAt(Vec2(200.0, 0.0), Vec2(5.0, 0.0))};
  tracks[0].source = TrackSource::kFused;
  tracks[2].status = TrackStatus::kTentative;
  EXPECT_TRUE(
      MatchVehiclesToTracks(tracks, std::vector{Vehicle("uav2", Vec2::Zero(), Vec2(5, 0))}, {})
          .empty());
  EXPECT_TRUE(
      MatchVehiclesToTracks(tracks, std::vector{Vehicle("uav1", Vec2(100.0, 0.0), Vec2(5, 0))}, {})
          .empty());
  EXPECT_TRUE(
      MatchVehiclesToTracks(tracks, std::vector{Vehicle("uav3", Vec2(200.0, 0.0), Vec2(5, 0))}, {})
          .empty());
  const std::vector<VehicleMatch> own =
      MatchVehiclesToTracks(tracks, std::vector{Vehicle("uav1", Vec2(0.2, 0.0), Vec2(5, 0))}, {});
  ASSERT_EQ(own.size(), 1U);
  EXPECT_EQ(own[0].track, 0);
}

// A report 0.5 s older than the track is predicted forward before the test:
// the vehicle that was 5 m behind then is where the track is now.
TEST(Cooperative, ReportsAndTracksAreComparedAtOneTime) {
  const std::vector<Track> tracks = {TrackAt(Vec2(5.0, 0.0), Vec2(10.0, 0.0))};
  const std::vector<VehicleReport> old_report = {
      Vehicle("uav1", Vec2(0.0, 0.0), Vec2(10.0, 0.0), kT0 - kNsPerSecond / 2)};
  const std::vector<VehicleMatch> matches = MatchVehiclesToTracks(tracks, old_report, {});
  ASSERT_EQ(matches.size(), 1U);
  EXPECT_LT(matches[0].distance2, 0.1);
}

// One vehicle (l = 3 1/s, 15 m/s) seen by a 10 Hz radar (σ = 2 m) and
// reporting its own state at 10 Hz; each cycle the tracker is updated with
// the radar plot and fused with the report, as wellclear-tracker does.
struct ManoeuvreRun {
  int duplicates = 0;  // cycles with a second live, unidentified track on the vehicle
  bool fused_throughout =
      true;  // one FUSED track carried the vehicle's id every cycle after fusing
};

ManoeuvreRun FlyHardTurns(unsigned seed) {
  Tracker tracker;
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, 2.0);
  const double l = 3.0, dt = 0.1;
  Vec2 p(0.0, 0.0), v(15.0, 0.0);
  ManoeuvreRun run;
  bool fused = false;
  for (int k = 0; k < 300; ++k) {
    const StampNs t = kT0 + k * kNsPerSecond / 10;
    // Every 3 s the command turns by 90°: an acceleration of l·Δv ≈ 64 m/s².
    const double heading = M_PI / 2.0 * static_cast<double>(k / 30);
    const Vec2 command = 15.0 * Vec2(std::cos(heading), std::sin(heading));
    const double decay = std::exp(-l * dt);
    p += command * dt + (v - command) * (1.0 - decay) / l;
    v = command + (v - command) * decay;
    Plot plot;
    plot.stamp_ns = t;
    plot.position = p + Vec2(noise(rng), noise(rng));
    plot.covariance = 4.0 * Mat2::Identity();
    EXPECT_TRUE(tracker.Update(std::vector<Plot>{plot}, t).empty());
    tracker.FuseCooperative(std::vector{Vehicle("uav1", p, v, t)});
    int own = 0, others = 0;
    for (const Track& track : tracker.Tracks()) {
      if (track.status == TrackStatus::kDeleted || track.status == TrackStatus::kTentative)
        continue;
      if (track.external_id == "uav1") {
        ++own;
      } else if ((track.position - p).norm() < 20.0) {
        ++others;
      }
    }
    fused = fused || own == 1;
    if (fused && own != 1) run.fused_throughout = false;
    if (others > 0) ++run.duplicates;
  }
  EXPECT_TRUE(fused);
  return run;
}

// Given a vehicle that turns hard every 3 s, when the radar sees it and it
// reports itself, then its radar returns stay on its one FUSED track: no
// second track of the same vehicle, which agents and the monitor would take
// for an obstacle right on top of it.
TEST(Cooperative, AManoeuvringVehicleKeepsOneTrack) {
  for (unsigned seed = 1; seed <= 5; ++seed) {
    const ManoeuvreRun run = FlyHardTurns(seed);
    EXPECT_EQ(run.duplicates, 0) << "seed " << seed;
    EXPECT_TRUE(run.fused_throughout) << "seed " << seed;
  }
}

}  // namespace
}  // namespace wellclear::tracking
