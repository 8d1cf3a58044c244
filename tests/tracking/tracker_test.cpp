// Track management (M of N, coasting, deletion), identities and plot checks
// of the Tracker, on noise-free plots whose outcomes are known.
#include "wellclear/tracking/tracker.hpp"

#include <cmath>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <limits>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace wellclear::tracking {
namespace {

using ::testing::HasSubstr;

constexpr StampNs kScan = kNsPerSecond / 10;  // 10 Hz
constexpr StampNs kStart = 1'700'000'000 * kNsPerSecond;

StampNs ScanTime(int k) { return kStart + k * kScan; }

Plot PlotAt(const Vec2& position, StampNs stamp, std::string external_id = "") {
  Plot p;
  p.sensor_id = "radar1";
  p.stamp_ns = stamp;
  p.position = position;
  p.covariance = Mat2::Identity();
  p.external_id = std::move(external_id);
  if (!p.external_id.empty()) p.source = TrackSource::kAdsb;
  return p;
}

// A target moving east at 10 m/s from the origin: its plot of scan k.
Plot MovingTarget(int k) { return PlotAt(Vec2(1.0 * k, 0.0), ScanTime(k)); }

const Track* Find(const Tracker& tracker, const std::string& id) {
  for (const Track& t : tracker.Tracks()) {
    if (t.track_id == id) return &t;
  }
  return nullptr;
}

const Track* FindByExternal(const Tracker& tracker, const std::string& external_id) {
  for (const Track& t : tracker.Tracks()) {
    if (t.external_id == external_id) return &t;
  }
  return nullptr;
}

// Runs one scan: the given plots at scan k, now = the scan time.
void Scan(Tracker& tracker, int k, const std::vector<Plot>& plots) {
  const std::vector<Error> errors = tracker.Update(plots, ScanTime(k));
  ASSERT_TRUE(errors.empty()) << errors.front().message;
}

// Given M = 3 of N = 5, when a target is hit on every scan, then its track is
// TENTATIVE after scans 1 and 2 and CONFIRMED from scan 3 on.
TEST(TrackManagement, ThreeHitsInARowConfirm) {
  Tracker tracker;
  std::vector<TrackStatus> seen;
  for (int k = 0; k < 4; ++k) {
    Scan(tracker, k, {MovingTarget(k)});
    ASSERT_EQ(tracker.Tracks().size(), 1U);
    seen.push_back(tracker.Tracks()[0].status);
  }
  EXPECT_EQ(seen, (std::vector<TrackStatus>{TrackStatus::kTentative, TrackStatus::kTentative,
                                            TrackStatus::kConfirmed, TrackStatus::kConfirmed}));
  EXPECT_EQ(tracker.counters().tracks_confirmed, 1);
  EXPECT_EQ(tracker.Tracks()[0].track_id, "T1");
}

// Hit, miss, hit, miss, hit: the third hit falls in the fifth scan, still
// inside N = 5, so it confirms there.
TEST(TrackManagement, ThreeHitsOutOfFiveConfirm) {
  Tracker tracker;
  const bool hits[] = {true, false, true, false, true};
  for (int k = 0; k < 5; ++k) {
    Scan(tracker, k, hits[k] ? std::vector<Plot>{MovingTarget(k)} : std::vector<Plot>{});
    ASSERT_EQ(tracker.Tracks().size(), 1U) << "scan " << k;
    EXPECT_EQ(tracker.Tracks()[0].status, k < 4 ? TrackStatus::kTentative : TrackStatus::kConfirmed)
        << "scan " << k;
  }
}

// Hit then three misses: after the fourth scan one hit plus one scan left
// cannot make 3 of 5, so the track is deleted at once — reported DELETED by
// that call, and gone after the next.
TEST(TrackManagement, TentativeTrackThatCannotReachMOfNIsDeletedAndReportedOnce) {
  Tracker tracker;
  Scan(tracker, 0, {MovingTarget(0)});
  for (int k = 1; k <= 2; ++k) {
    Scan(tracker, k, {});
    ASSERT_EQ(tracker.Tracks().size(), 1U);
    EXPECT_EQ(tracker.Tracks()[0].status, TrackStatus::kTentative);
  }
  Scan(tracker, 3, {});
  ASSERT_EQ(tracker.Tracks().size(), 1U);
  EXPECT_EQ(tracker.Tracks()[0].status, TrackStatus::kDeleted);
  EXPECT_EQ(tracker.counters().tracks_deleted, 1);
  Scan(tracker, 4, {});
  EXPECT_TRUE(tracker.Tracks().empty());
  EXPECT_EQ(tracker.counters().tracks_deleted, 1);
  EXPECT_EQ(tracker.counters().tracks_confirmed, 0);
}

// A confirmed track that misses a scan is COASTING — predicted on with its
// velocity, its covariance growing — and CONFIRMED again on the next hit.
TEST(TrackManagement, MissedScanCoastsAndAHitConfirmsAgain) {
  Tracker tracker;
  for (int k = 0; k < 10; ++k) Scan(tracker, k, {MovingTarget(k)});
  ASSERT_EQ(tracker.Tracks().size(), 1U);
  const Track before = tracker.Tracks()[0];
  ASSERT_EQ(before.status, TrackStatus::kConfirmed);
  EXPECT_NEAR(before.velocity.x(), 10.0, 0.5);

  // Scan 10 sees only a far-away clutter plot, so the track is predicted to
  // scan 10 but not updated.
  Scan(tracker, 10, {PlotAt(Vec2(5000.0, 5000.0), ScanTime(10))});
  const Track* coasting = Find(tracker, before.track_id);
  ASSERT_NE(coasting, nullptr);
  EXPECT_EQ(coasting->status, TrackStatus::kCoasting);
  EXPECT_EQ(coasting->stamp_ns, ScanTime(10));
  EXPECT_NEAR(coasting->position.x(), 10.0, 0.2);
  EXPECT_GT(coasting->position_covariance.trace(), before.position_covariance.trace());
  EXPECT_LT(coasting->quality, before.quality);

  Scan(tracker, 11, {MovingTarget(11)});
  EXPECT_EQ(Find(tracker, before.track_id)->status, TrackStatus::kConfirmed);
}

// The event-driven path (issue 23): a scan's plots arriving one at a time,
// each Ingest-ed as it comes, then the scan ended, give the tracks one
// Update of the whole scan gives — M of N counts scans, not arrivals — and
// each Ingest names the tracks it updated.
TEST(TrackManagement, PlotsIngestedOneByOneCountAsOneScan) {
  Tracker whole, split;
  for (int k = 0; k < 8; ++k) {
    const Plot a = MovingTarget(k);
    const Plot b = PlotAt(Vec2(1.0 * k, 500.0), ScanTime(k));
    Scan(whole, k, {a, b});
    ASSERT_TRUE(split.Ingest(std::vector<Plot>{a}).empty());
    ASSERT_EQ(split.Updated().size(), 1U) << "scan " << k;
    EXPECT_NEAR(split.Updated()[0].position.y(), 0.0, 1.0);
    ASSERT_TRUE(split.Ingest(std::vector<Plot>{b}).empty());
    ASSERT_EQ(split.Updated().size(), 1U);
    EXPECT_NEAR(split.Updated()[0].position.y(), 500.0, 1.0);
    split.EndScan(ScanTime(k));
    ASSERT_EQ(split.Tracks().size(), whole.Tracks().size()) << "scan " << k;
    for (std::size_t i = 0; i < whole.Tracks().size(); ++i) {
      EXPECT_EQ(split.Tracks()[i].status, whole.Tracks()[i].status) << "scan " << k;
      EXPECT_EQ(split.Tracks()[i].quality, whole.Tracks()[i].quality) << "scan " << k;
      EXPECT_TRUE(split.Tracks()[i].position.isApprox(whole.Tracks()[i].position));
    }
  }
  EXPECT_EQ(split.Tracks()[0].status, TrackStatus::kConfirmed);
  EXPECT_EQ(split.counters().scans, 8);
  EXPECT_EQ(split.counters().tracks_confirmed, 2);
}

// A COASTING track that a plot updates is published CONFIRMED at once, not
// at the end of the scan.
TEST(TrackManagement, AHitEndsCoastingAtOnce) {
  Tracker tracker;
  for (int k = 0; k < 5; ++k) Scan(tracker, k, {MovingTarget(k)});
  Scan(tracker, 5, {});
  ASSERT_EQ(tracker.Tracks()[0].status, TrackStatus::kCoasting);
  ASSERT_TRUE(tracker.Ingest(std::vector<Plot>{MovingTarget(6)}).empty());
  ASSERT_EQ(tracker.Updated().size(), 1U);
  EXPECT_EQ(tracker.Updated()[0].status, TrackStatus::kConfirmed);
  EXPECT_EQ(tracker.Updated()[0].source_stamp_ns, ScanTime(6));
}

// With coast_time_s = 3 s: a confirmed track silent for 3 s stays (COASTING);
// the first scan after that deletes it — reported DELETED once, then gone.
TEST(TrackManagement, CoastingTrackIsDeletedAfterTheCoastTimeAndReportedOnce) {
  Tracker tracker;
  for (int k = 0; k < 5; ++k) Scan(tracker, k, {MovingTarget(k)});
  const std::string id = tracker.Tracks().at(0).track_id;
  int deleted_reports = 0;
  int k = 5;
  for (; k <= 4 + 30; ++k) {  // last update at scan 4; scan 34 is exactly 3 s later
    Scan(tracker, k, {});
    ASSERT_NE(Find(tracker, id), nullptr) << "scan " << k;
    EXPECT_EQ(Find(tracker, id)->status, TrackStatus::kCoasting) << "scan " << k;
  }
  for (; k < 45; ++k) {
    Scan(tracker, k, {});
    const Track* t = Find(tracker, id);
    if (t != nullptr && t->status == TrackStatus::kDeleted) ++deleted_reports;
  }
  EXPECT_EQ(deleted_reports, 1);
  EXPECT_TRUE(tracker.Tracks().empty());
  EXPECT_EQ(tracker.counters().tracks_deleted, 1);
}

// Given two identified tracks A at x = 0 and B at x = 100, when a report of A
// arrives at x = 95 (right next to B), then it updates A — the identity
// decides, not the distance — and B neither moves nor changes identity.
TEST(Identity, IdentifiedReportUpdatesItsOwnTrackEvenWhenAnotherIsCloser) {
  Tracker tracker;
  for (int k = 0; k < 5; ++k) {
    Scan(tracker, k,
         {PlotAt(Vec2(0.0, 0.0), ScanTime(k), "a1b2c3"),
          PlotAt(Vec2(100.0, 0.0), ScanTime(k), "d4e5f6")});
  }
  const Track a = *FindByExternal(tracker, "a1b2c3");
  const Track b = *FindByExternal(tracker, "d4e5f6");
  EXPECT_EQ(a.status, TrackStatus::kConfirmed);  // identified: confirmed at once
  EXPECT_EQ(a.source, TrackSource::kAdsb);

  Scan(tracker, 5, {PlotAt(Vec2(95.0, 0.0), ScanTime(5), "a1b2c3")});
  const Track* a_after = Find(tracker, a.track_id);
  const Track* b_after = Find(tracker, b.track_id);
  ASSERT_NE(a_after, nullptr);
  ASSERT_NE(b_after, nullptr);
  EXPECT_EQ(a_after->external_id, "a1b2c3");
  EXPECT_EQ(b_after->external_id, "d4e5f6");
  EXPECT_GT(a_after->position.x(), 10.0);  // pulled toward its report
  EXPECT_NEAR(b_after->position.x(), 100.0, 1e-6);
  EXPECT_EQ(tracker.Tracks().size(), 2U);
}

// A track with an identity never takes another: a report of a new identity
// C inside A's gate starts its own track, and A keeps its identity.
TEST(Identity, AnotherIdentityInTheGateStartsItsOwnTrack) {
  Tracker tracker;
  for (int k = 0; k < 5; ++k) Scan(tracker, k, {PlotAt(Vec2::Zero(), ScanTime(k), "aaaaaa")});
  Scan(tracker, 5, {PlotAt(Vec2(0.5, 0.0), ScanTime(5), "cccccc")});
  ASSERT_EQ(tracker.Tracks().size(), 2U);
  ASSERT_NE(FindByExternal(tracker, "aaaaaa"), nullptr);
  ASSERT_NE(FindByExternal(tracker, "cccccc"), nullptr);
  EXPECT_NE(FindByExternal(tracker, "aaaaaa")->track_id,
            FindByExternal(tracker, "cccccc")->track_id);
}

// A Remote ID drone heard first by its MAC, then with its Basic ID: one
// track, which takes the UAS ID and its operator's position; the MAC is
// free again afterwards.
TEST(Identity, ATrackTakesTheNewIdentityItsPreviousOneBecame) {
  Tracker tracker;
  for (int k = 0; k < 3; ++k) Scan(tracker, k, {PlotAt(Vec2(k, 0.0), ScanTime(k), "02:AA")});
  Plot named = PlotAt(Vec2(3.0, 0.0), ScanTime(3), "SERIAL1");
  named.previous_external_id = "02:AA";
  named.operator_position = Vec2(-50.0, 10.0);
  Scan(tracker, 3, {named});
  ASSERT_EQ(tracker.Tracks().size(), 1U);
  const Track& t = tracker.Tracks().front();
  EXPECT_EQ(t.external_id, "SERIAL1");
  ASSERT_TRUE(t.operator_position);
  EXPECT_EQ(*t.operator_position, Vec2(-50.0, 10.0));
  named.stamp_ns = ScanTime(4);
  Scan(tracker, 4, {named});
  EXPECT_EQ(tracker.Tracks().size(), 1U) << "the new identity finds the track directly";
  EXPECT_EQ(FindByExternal(tracker, "02:AA"), nullptr);
}

// An unidentified plot may join an identified track through gating (the
// primary radar return of a transponder aircraft), and an identity that no
// track carries yet is taken by the unidentified track it gates with.
TEST(Identity, UnidentifiedPlotsJoinByGatingAndARadarTrackTakesANewIdentity) {
  Tracker tracker;
  for (int k = 0; k < 5; ++k) Scan(tracker, k, {MovingTarget(k)});
  ASSERT_EQ(tracker.Tracks().size(), 1U);
  const std::string id = tracker.Tracks()[0].track_id;
  EXPECT_EQ(tracker.Tracks()[0].source, TrackSource::kRadar);

  Plot report = PlotAt(Vec2(5.0, 0.0), ScanTime(5), "abc123");
  report.callsign = "DLH4AB";
  report.altitude_m = 450.0;
  Scan(tracker, 5, {report});
  ASSERT_EQ(tracker.Tracks().size(), 1U);
  const Track& t = tracker.Tracks()[0];
  EXPECT_EQ(t.track_id, id);
  EXPECT_EQ(t.external_id, "abc123");
  EXPECT_EQ(t.source, TrackSource::kAdsb);
  EXPECT_EQ(t.callsign, "DLH4AB");
  EXPECT_EQ(t.altitude_m, std::optional<double>(450.0));

  Scan(tracker, 6, {MovingTarget(6)});  // radar again, no identity on the plot
  ASSERT_EQ(tracker.Tracks().size(), 1U);
  EXPECT_EQ(tracker.Tracks()[0].external_id, "abc123");
  EXPECT_EQ(tracker.counters().plots_used, 6);
  EXPECT_EQ(tracker.counters().plots_initiated, 1);
}

// The first scan of a transponder target brings its identified report and its
// primary return together: one track, not two.
TEST(Identity, PrimaryReturnOfANewTransponderTrackDoesNotStartADuplicate) {
  Tracker tracker;
  for (int k = 0; k < 10; ++k) {
    Scan(tracker, k, {MovingTarget(k), PlotAt(Vec2(1.0 * k + 0.3, 0.2), ScanTime(k), "abc123")});
    ASSERT_EQ(tracker.Tracks().size(), 1U) << "scan " << k;
  }
  EXPECT_EQ(tracker.Tracks()[0].external_id, "abc123");
  EXPECT_EQ(tracker.counters().tracks_initiated, 1);
}

// A transponder track coasts by time (its reports come at their own rate),
// not per missed scan.
TEST(Identity, TransponderTrackCoastsAfterItsOwnSilence) {
  TrackerConfig config;
  config.identified_coast_after_s = 1.0;
  Tracker tracker(config);
  Scan(tracker, 0, {PlotAt(Vec2::Zero(), ScanTime(0), "abc123")});
  for (int k = 1; k <= 10; ++k) {
    Scan(tracker, k, {});
    EXPECT_EQ(tracker.Tracks().at(0).status, TrackStatus::kConfirmed) << "scan " << k;
  }
  Scan(tracker, 11, {});
  EXPECT_EQ(tracker.Tracks().at(0).status, TrackStatus::kCoasting);
}

// Given two confirmed tracks that meet — one flying east, one north — when
// each scan brings two plots at the meeting point, then no plot updates
// either track (which is whose cannot be told), none starts a track, and
// both coast on their own velocities.
TEST(Association, PlotsBetweenTracksTooCloseToTellApartUpdateNeither) {
  Tracker tracker;
  for (int k = 0; k < 10; ++k) {
    Scan(tracker, k,
         {PlotAt(Vec2(-10.0 + 1.0 * k, 0.0), ScanTime(k)),
          PlotAt(Vec2(0.0, -10.0 + 1.0 * k), ScanTime(k))});
  }
  ASSERT_EQ(tracker.Tracks().size(), 2U);
  const std::int64_t ambiguous_before = tracker.counters().plots_ambiguous;
  Scan(tracker, 10, {PlotAt(Vec2(0.0, 0.0), ScanTime(10)), PlotAt(Vec2(0.1, 0.1), ScanTime(10))});
  ASSERT_EQ(tracker.Tracks().size(), 2U);
  for (const Track& t : tracker.Tracks()) EXPECT_EQ(t.status, TrackStatus::kCoasting);
  EXPECT_EQ(tracker.counters().plots_ambiguous - ambiguous_before, 2);
  EXPECT_NEAR(tracker.Tracks()[0].velocity.x(), 10.0, 1.0);
  EXPECT_NEAR(tracker.Tracks()[1].velocity.y(), 10.0, 1.0);
}

// A plot just outside a confirmed track's 99 % gate, inside its 99.99 %
// exclusion gate, is a stray of that track: it starts no duplicate. With
// the exclusion off it does.
TEST(Initiation, StrayPlotNextToAnEstablishedTrackStartsNoTrack) {
  for (const double exclusion : {18.42, 0.0}) {
    TrackerConfig config;
    config.initiation_exclusion_gate = exclusion;
    Tracker tracker(config);
    for (int k = 0; k < 10; ++k) Scan(tracker, k, {MovingTarget(k)});
    const Track& t = tracker.Tracks().at(0);
    const Vec2 predicted = t.position + 0.1 * t.velocity;
    const double s = t.position_covariance(1, 1) + 1.0 + 0.05;  // S_yy after prediction, roughly
    Scan(tracker, 10, {PlotAt(predicted + Vec2(0.0, std::sqrt(12.0 * s)), ScanTime(10))});
    EXPECT_EQ(tracker.Tracks().size(), exclusion > 0.0 ? 1U : 2U) << "exclusion " << exclusion;
    EXPECT_EQ(tracker.counters().plots_excluded, exclusion > 0.0 ? 1 : 0);
  }
}

TEST(Tracks, RadiusComesFromTheReportOrTheDefaultForTheSource) {
  TrackerConfig config;
  config.default_radius.radar_m = 7.0;
  config.default_radius.adsb_m = 25.0;
  Tracker tracker(config);
  Plot sized = PlotAt(Vec2(1000.0, 0.0), ScanTime(0));
  sized.radius_m = 3.0;
  Scan(tracker, 0,
       {PlotAt(Vec2::Zero(), ScanTime(0)), PlotAt(Vec2(0.0, 500.0), ScanTime(0), "abc123"), sized});
  std::multiset<double> radii;
  for (const Track& t : tracker.Tracks()) radii.insert(t.radius_m);
  EXPECT_EQ(radii, (std::multiset<double>{3.0, 7.0, 25.0}));
}

TEST(Tracks, QualityIsTheHitFractionOfTheLastNScans) {
  Tracker tracker;
  for (int k = 0; k < 6; ++k) Scan(tracker, k, {MovingTarget(k)});
  EXPECT_DOUBLE_EQ(tracker.Tracks().at(0).quality, 1.0);
  Scan(tracker, 6, {});
  EXPECT_DOUBLE_EQ(tracker.Tracks().at(0).quality, 0.8);
}

// Bad plots are expected input: each is rejected with a message naming the
// problem and counted; the good ones in the same call are used.
TEST(Plots, InvalidOrLatePlotsAreRejectedCountedAndNamed) {
  Tracker tracker;
  Scan(tracker, 5, {MovingTarget(5)});
  Plot nan = MovingTarget(6);
  nan.position.x() = std::numeric_limits<double>::quiet_NaN();
  Plot not_pd = MovingTarget(6);
  not_pd.covariance << 1.0, 2.0, 2.0, 1.0;
  Plot asymmetric = MovingTarget(6);
  asymmetric.covariance(0, 1) = 0.5;
  Plot late = MovingTarget(4);
  const std::vector<Plot> plots = {nan, not_pd, MovingTarget(6), asymmetric, late};
  const std::vector<Error> errors = tracker.Update(plots, ScanTime(6));
  ASSERT_EQ(errors.size(), 4U);
  EXPECT_THAT(errors[0].message, HasSubstr("plot 0 from sensor 'radar1': position is not finite"));
  EXPECT_THAT(errors[1].message, HasSubstr("plot 1"));
  EXPECT_THAT(errors[1].message, HasSubstr("not positive definite"));
  EXPECT_THAT(errors[2].message, HasSubstr("plot 3"));
  EXPECT_THAT(errors[2].message, HasSubstr("not symmetric"));
  EXPECT_THAT(errors[3].message, HasSubstr("plot 4"));
  EXPECT_THAT(errors[3].message, HasSubstr("older than plots already processed"));
  EXPECT_EQ(tracker.counters().plots_rejected, 4);
  EXPECT_EQ(tracker.counters().plots_in, 6);
  EXPECT_EQ(tracker.counters().plots_used, 1);
  EXPECT_EQ(tracker.Tracks().size(), 1U);
}

// A reported velocity (ADS-B ground speed and track) is measured with the
// position: the track has it from its first report instead of learning it
// over several, and a report's velocity moves the estimate at once.
TEST(Plots, AReportedVelocitySettlesTheTrackInOneReport) {
  Tracker tracker;
  Plot first = PlotAt(Vec2(0.0, 0.0), ScanTime(0), "4CA2D6");
  first.velocity = Vec2(60.0, -20.0);
  first.velocity_covariance = Mat2::Identity() * 4.0;  // σ 2 m/s
  Scan(tracker, 0, {first});
  const Track* t = FindByExternal(tracker, "4CA2D6");
  ASSERT_NE(t, nullptr);
  EXPECT_EQ(t->velocity, Vec2(60.0, -20.0));
  EXPECT_NEAR(t->state_covariance(2, 2), 4.0, 1e-12);
  // Without the velocity the same report starts at rest, as a radar plot does.
  Tracker without;
  Scan(without, 0, {PlotAt(Vec2(0.0, 0.0), ScanTime(0), "4CA2D6")});
  EXPECT_EQ(FindByExternal(without, "4CA2D6")->velocity, Vec2::Zero());

  // The next report, on the predicted path with a turned velocity: the
  // estimate follows the reported one within its noise in one update.
  Plot second = PlotAt(Vec2(6.0, -2.0), ScanTime(1), "4CA2D6");
  second.velocity = Vec2(40.0, -40.0);
  second.velocity_covariance = Mat2::Identity() * 4.0;
  Scan(tracker, 1, {second});
  t = FindByExternal(tracker, "4CA2D6");
  EXPECT_LT((t->velocity - Vec2(40.0, -40.0)).norm(), 15.0);

  // A velocity that cannot be used is refused with the plot, named.
  Plot bad = PlotAt(Vec2(10.0, -6.0), ScanTime(2), "4CA2D6");
  bad.velocity = Vec2(std::numeric_limits<double>::infinity(), 0.0);
  Plot bad_noise = PlotAt(Vec2(10.0, -6.0), ScanTime(2), "4CA2D6");
  bad_noise.velocity = Vec2(1.0, 0.0);
  bad_noise.velocity_covariance = Mat2::Zero();
  const std::vector<Error> errors = tracker.Update(std::vector<Plot>{bad, bad_noise}, ScanTime(2));
  ASSERT_EQ(errors.size(), 2U);
  EXPECT_THAT(errors[0].message, HasSubstr("velocity is not finite"));
  EXPECT_THAT(errors[1].message,
              HasSubstr("velocity_covariance [0 0; 0 0] is not positive definite"));
}

// An aircraft first multilaterated, then heard on its own ADS-B: one track,
// whose source says where its newest position came from. A radar plot that
// lands on it does not change its source.
TEST(Plots, ATransponderTrackTakesTheSourceOfItsNewestIdentifiedPlot) {
  Tracker tracker;
  Plot mlat = PlotAt(Vec2(0.0, 0.0), ScanTime(0), "4CA2D6");
  mlat.source = TrackSource::kMlat;
  Scan(tracker, 0, {mlat});
  ASSERT_NE(FindByExternal(tracker, "4CA2D6"), nullptr);
  EXPECT_EQ(FindByExternal(tracker, "4CA2D6")->source, TrackSource::kMlat);
  EXPECT_DOUBLE_EQ(tracker.config().default_radius.For(TrackSource::kMlat),
                   tracker.config().default_radius.adsb_m);
  Scan(tracker, 1, {PlotAt(Vec2(1.0, 0.0), ScanTime(1), "4CA2D6")});  // ADS-B
  EXPECT_EQ(FindByExternal(tracker, "4CA2D6")->source, TrackSource::kAdsb);
  mlat.stamp_ns = ScanTime(2);
  mlat.position = Vec2(2.0, 0.0);
  Scan(tracker, 2, {mlat});
  EXPECT_EQ(FindByExternal(tracker, "4CA2D6")->source, TrackSource::kMlat);
  EXPECT_EQ(tracker.Tracks().size(), 1U);
  Scan(tracker, 3, {PlotAt(Vec2(3.0, 0.0), ScanTime(3))});  // a radar plot on it
  EXPECT_EQ(FindByExternal(tracker, "4CA2D6")->source, TrackSource::kMlat);
}

TEST(Plots, AltitudesAreFilteredWithTheirClimbRateDatumAndCategory) {
  // A transponder track climbing 5 m/s from 100 m, exact altitudes.
  Tracker tracker;
  for (int k = 0; k < 30; ++k) {
    Plot p = PlotAt(Vec2(10.0 * k, 0.0), ScanTime(k), "4CA2D6");
    p.altitude_m = 100.0 + 5.0 * NsToSeconds(ScanTime(k) - kStart);
    p.altitude_source = AltitudeSource::kPressure;
    p.category = k == 0 ? ObjectCategory::kRotorcraft : ObjectCategory::kUnknown;
    Scan(tracker, k, {p});
  }
  const Track* t = FindByExternal(tracker, "4CA2D6");
  ASSERT_NE(t, nullptr);
  ASSERT_TRUE(t->altitude_m);
  const double truth = 100.0 + 5.0 * NsToSeconds(ScanTime(29) - kStart);
  EXPECT_NEAR(*t->altitude_m, truth, 1.0);
  EXPECT_NEAR(t->vertical_speed_mps, 5.0, 0.5);
  EXPECT_EQ(t->altitude_source, AltitudeSource::kPressure);
  // A later plot that says nothing of the category does not forget it.
  EXPECT_EQ(t->category, ObjectCategory::kRotorcraft);
  // A radar track without altitudes has none.
  Tracker radar;
  for (int k = 0; k < 3; ++k) Scan(radar, k, {MovingTarget(k)});
  EXPECT_FALSE(radar.Tracks().front().altitude_m);
}

TEST(Plots, PlotsOfOneCallAreProcessedInTimeOrder) {
  Tracker tracker;
  std::vector<Plot> batch;
  for (int k = 4; k >= 0; --k) batch.push_back(MovingTarget(k));  // newest first
  ASSERT_TRUE(tracker.Update(batch, ScanTime(4)).empty());
  ASSERT_EQ(tracker.Tracks().size(), 1U);
  EXPECT_EQ(tracker.Tracks()[0].stamp_ns, ScanTime(4));
  EXPECT_NEAR(tracker.Tracks()[0].position.x(), 4.0, 0.5);
}

TEST(Config, EveryViolatedConstraintIsNamed) {
  TrackerConfig config;
  config.process_noise_q = -1.0;
  config.confirm_hits = 6;
  config.coast_time_s = 0.0;
  config.default_radius.adsb_m = -2.0;
  const std::vector<ConfigIssue> issues = CheckTrackerConfig(config);
  ASSERT_EQ(issues.size(), 4U);
  EXPECT_EQ(issues[0].field, "process_noise_q");
  EXPECT_EQ(issues[0].message, "process_noise_q = -1: must be a finite value >= 0 (m²/s³)");
  EXPECT_EQ(issues[1].field, "confirm_hits");
  EXPECT_EQ(issues[2].field, "coast_time_s");
  EXPECT_EQ(issues[3].field, "default_radius.adsb_m");
  EXPECT_THROW(Tracker{config}, std::invalid_argument);
  EXPECT_TRUE(CheckTrackerConfig(TrackerConfig{}).empty());
}

}  // namespace
}  // namespace wellclear::tracking
