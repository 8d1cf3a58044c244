// The monitor's state over time (monitor.hpp): hysteresis, lifecycle,
// cooperative tracks, latency compensation, staleness, truth.
#include "wellclear/monitor/monitor.hpp"

#include <cmath>
#include <gtest/gtest.h>
#include <vector>

#include "test_objects.hpp"

namespace wellclear::monitor {
namespace {

constexpr StampNs kT0 = 1'800'000'000'000'000'000;

StampNs At(double seconds) { return kT0 + SecondsToNs(seconds); }

// An EN_ROUTE vehicle with the paper's parameters (v_m 6 m/s).
VehicleState Uav(const std::string& id, Vec2 p, StampNs stamp, Vec2 v = Vec2::Zero()) {
  VehicleState s = fixtures::MakeVehicleState(id, p, v, stamp);
  s.max_speed_mps = 6;
  s.mode = VehicleMode::kEnRoute;
  return s;
}

Track Obstacle(const std::string& id, Vec2 p, StampNs stamp, Vec2 v = Vec2::Zero()) {
  return fixtures::MakeConfirmedTrack(id, p, v, stamp, 10);
}

// uav1 at rest at the origin and track trk-1 (r 10) on the x axis at
// `distance` (ADVISORY ≤ 17.5, CONFLICT ≤ 15, COLLISION ≤ 10.5), both fresh.
class StaticPair : public ::testing::Test {
 protected:
  std::vector<AlertEvent> Step(double t_s, double distance) {
    monitor.OnVehicleState(Uav("uav1", {0, 0}, At(t_s)));
    monitor.OnTrack(Obstacle("trk-1", {distance, 0}, At(t_s)));
    std::vector<AlertEvent> events = monitor.Evaluate(At(t_s)).events;
    all.insert(all.end(), events.begin(), events.end());
    return events;
  }
  [[nodiscard]] AlertLevel Level() const {
    const std::vector<Encounter> active = monitor.ActiveEncounters();
    return active.empty() ? AlertLevel::kClear : active.front().alert.level;
  }

  Monitor monitor{MonitorConfig{}};
  std::vector<AlertEvent> all;
};

TEST_F(StaticPair, ALevelRisesAtOnce) {
  EXPECT_TRUE(Step(0.0, 30).empty());
  const std::vector<AlertEvent> e = Step(0.05, 14);
  ASSERT_EQ(e.size(), 1U);
  EXPECT_EQ(e[0].kind, AlertEventKind::kBegin);
  EXPECT_EQ(e[0].encounter.alert.level, AlertLevel::kConflict);
  EXPECT_EQ(e[0].encounter.alert.first_id, "trk-1");  // first_id < second_id
  EXPECT_EQ(e[0].encounter.alert.second_id, "uav1");
  EXPECT_EQ(e[0].encounter.begin_ns, At(0.05));
  EXPECT_NEAR(e[0].encounter.alert.distance_m, 14.0, 1e-9);
  // Further up at once too.
  const std::vector<AlertEvent> up = Step(0.1, 10);
  ASSERT_EQ(up.size(), 1U);
  EXPECT_EQ(up[0].kind, AlertEventKind::kUpdate);
  EXPECT_EQ(up[0].encounter.alert.level, AlertLevel::kCollision);
}

TEST_F(StaticPair, ALevelFallsOnlyAfterTheHoldBeyondTheMargin) {
  Step(0.0, 14);  // CONFLICT
  // 15.5 m: out of CONFLICT (15 m) but within the 1 m margin: held as long
  // as it stays there.
  for (double t = 0.1; t < 5.0; t += 0.1) {
    Step(t, 15.5);
    ASSERT_EQ(Level(), AlertLevel::kConflict) << t;
  }
  // 16.5 m: beyond the margin; CONFLICT holds for 1 s, then ADVISORY.
  double fell_at = -1;
  for (double t = 5.0; t < 8.0; t += 0.1) {
    Step(t, 16.5);
    if (Level() != AlertLevel::kConflict) {
      fell_at = t;
      break;
    }
  }
  EXPECT_NEAR(fell_at, 6.0, 0.11);
  EXPECT_EQ(Level(), AlertLevel::kAdvisory);
  // Far away: ADVISORY holds 1 s, then the encounter ends.
  double ended_at = -1;
  for (double t = 6.1; t < 9.0; t += 0.1) {
    for (const AlertEvent& e : Step(t, 40)) {
      if (e.kind == AlertEventKind::kEnd) ended_at = t;
    }
    if (ended_at > 0) break;
  }
  EXPECT_NEAR(ended_at, 7.1, 0.11);
  EXPECT_TRUE(monitor.ActiveEncounters().empty());

  ASSERT_EQ(all.size(), 3U);
  EXPECT_EQ(all[0].kind, AlertEventKind::kBegin);
  EXPECT_EQ(all[1].kind, AlertEventKind::kUpdate);
  EXPECT_EQ(all[1].encounter.alert.level, AlertLevel::kAdvisory);
  EXPECT_EQ(all[1].encounter.alert.since_ns, all[1].encounter.alert.stamp_ns);
  const Encounter& end = all[2].encounter;
  EXPECT_EQ(all[2].kind, AlertEventKind::kEnd);
  EXPECT_EQ(end.alert.level, AlertLevel::kClear);
  EXPECT_EQ(end.worst_level, AlertLevel::kConflict);
  EXPECT_EQ(end.begin_ns, At(0.0));
  EXPECT_GT(end.end_ns, end.begin_ns);
  EXPECT_NEAR(end.min_distance_m, 14.0, 1e-9);
}

TEST_F(StaticPair, NoFlickerOnADistanceOscillatingAroundAThreshold) {
  // 15 m ± 0.8 m at 1 Hz: in and out of CONFLICT, never beyond the margin.
  for (int i = 0; i <= 400; ++i) {
    const double t = i * 0.05;
    Step(t, 15.0 + 0.8 * std::sin(2 * M_PI * t));
  }
  // 15 m ± 3 m at 4 Hz: beyond the margin, but each time for less than the hold.
  for (int i = 401; i <= 800; ++i) {
    const double t = i * 0.05;
    Step(t, 15.0 + 3.0 * std::sin(2 * M_PI * 4 * t));
  }
  ASSERT_EQ(all.size(), 1U);
  EXPECT_EQ(all[0].kind, AlertEventKind::kBegin);
  EXPECT_EQ(Level(), AlertLevel::kConflict);
}

TEST(Monitor, NoFlickerWhenTheClosestApproachWaversAroundTheLookAhead) {
  // A track closing head-on from 100 m at a speed that puts its closest
  // approach (distance 0) 9.5 s, then 10.5 s ahead, each for 1.5 s (longer
  // than the hold): WARNING begins once and holds (look-ahead 10 s + 2 s).
  Monitor monitor{MonitorConfig{}};
  std::vector<AlertEvent> all;
  for (int i = 0; i <= 200; ++i) {
    const double t = i * 0.05;
    const double distance = 100.0;  // held there: only the velocity wavers
    const double t_cpa = (i / 30) % 2 == 0 ? 9.5 : 10.5;
    monitor.OnVehicleState(Uav("uav1", {0, 0}, At(t)));
    monitor.OnTrack(Obstacle("trk-1", {distance, 0}, At(t), {-distance / t_cpa, 0}));
    const std::vector<AlertEvent> events = monitor.Evaluate(At(t)).events;
    all.insert(all.end(), events.begin(), events.end());
  }
  ASSERT_EQ(all.size(), 1U);
  EXPECT_EQ(all[0].kind, AlertEventKind::kBegin);
  EXPECT_EQ(all[0].encounter.alert.level, AlertLevel::kWarning);

  // Without the time margin it flickers: the same run ends and begins again.
  MonitorConfig no_margin;
  no_margin.hysteresis_time_s = 0.0;
  Monitor flicker{no_margin};
  int begins = 0;
  for (int i = 0; i <= 200; ++i) {
    const double t = i * 0.05;
    const double t_cpa = (i / 30) % 2 == 0 ? 9.5 : 10.5;
    flicker.OnVehicleState(Uav("uav1", {0, 0}, At(t)));
    flicker.OnTrack(Obstacle("trk-1", {100.0, 0}, At(t), {-100.0 / t_cpa, 0}));
    for (const AlertEvent& e : flicker.Evaluate(At(t)).events)
      begins += e.kind == AlertEventKind::kBegin ? 1 : 0;
  }
  EXPECT_GE(begins, 2);
}

TEST_F(StaticPair, WorstLevelAndMinimumDistanceOverTheEncounter) {
  Step(0.0, 17);
  Step(0.1, 10.2);
  Step(0.2, 17);
  const std::vector<Encounter> active = monitor.ActiveEncounters();
  ASSERT_EQ(active.size(), 1U);
  EXPECT_EQ(active[0].worst_level, AlertLevel::kCollision);
  EXPECT_EQ(active[0].alert.level, AlertLevel::kCollision);  // still held
  EXPECT_NEAR(active[0].min_distance_m, 10.2, 1e-9);
  EXPECT_NEAR(active[0].alert.distance_m, 17.0, 1e-9);
}

TEST(Monitor, AnObjectGoneEndsTheEncounterAtOnce) {
  Monitor m{MonitorConfig{}};
  m.OnVehicleState(Uav("uav1", {0, 0}, At(0)));
  m.OnTrack(Obstacle("trk-1", {14, 0}, At(0)));
  ASSERT_EQ(m.Evaluate(At(0)).events.size(), 1U);
  Track deleted = Obstacle("trk-1", {14, 0}, At(0.1));
  deleted.status = TrackStatus::kDeleted;
  m.OnTrack(deleted);
  m.OnVehicleState(Uav("uav1", {0, 0}, At(0.1)));
  const std::vector<AlertEvent> e = m.Evaluate(At(0.1)).events;
  ASSERT_EQ(e.size(), 1U);
  EXPECT_EQ(e[0].kind, AlertEventKind::kEnd);
  EXPECT_EQ(e[0].encounter.alert.level, AlertLevel::kClear);
  EXPECT_EQ(e[0].encounter.end_ns, At(0.1));
}

TEST(Monitor, StaleObjectsLeaveVehiclesStayNotAlive) {
  Monitor m{MonitorConfig{}};
  m.OnVehicleState(Uav("uav1", {0, 0}, At(0)));
  m.OnVehicleState(Uav("uav2", {8, 0}, At(0)));
  m.OnTrack(Obstacle("trk-1", {-14, 0}, At(0)));
  EXPECT_EQ(m.Evaluate(At(0)).events.size(), 2U);
  // uav1 keeps reporting; uav2 and the track fall silent for more than 2 s.
  std::vector<AlertEvent> ends;
  for (double t = 0.5; t <= 2.5; t += 0.5) {
    m.OnVehicleState(Uav("uav1", {0, 0}, At(t)));
    const std::vector<AlertEvent> e = m.Evaluate(At(t)).events;
    ends.insert(ends.end(), e.begin(), e.end());
  }
  ASSERT_EQ(ends.size(), 2U);
  for (const AlertEvent& e : ends) EXPECT_EQ(e.kind, AlertEventKind::kEnd);
  EXPECT_TRUE(m.Tracks().empty());
  ASSERT_EQ(m.vehicles().size(), 2U);
  EXPECT_TRUE(m.vehicles().at("uav1").alive);
  EXPECT_FALSE(m.vehicles().at("uav2").alive);
  // A new sample brings it back.
  m.OnVehicleState(Uav("uav2", {8, 0}, At(3)));
  m.OnVehicleState(Uav("uav1", {0, 0}, At(3)));
  EXPECT_EQ(m.Evaluate(At(3)).events.size(), 1U);
  EXPECT_TRUE(m.vehicles().at("uav2").alive);
}

TEST(Monitor, ACooperativeTrackIsTheVehicleItself) {
  Monitor m{MonitorConfig{}};
  m.OnVehicleState(Uav("uav1", {0, 0}, At(0)));
  m.OnVehicleState(Uav("uav2", {12, 0}, At(0)));  // ADVISORY with uav1
  Track own = Obstacle("trk-7", {0.3, 0}, At(0));
  own.source = TrackSource::kFused;
  own.external_id = "uav1";
  m.OnTrack(own);
  const CycleReport r = m.Evaluate(At(0));
  EXPECT_EQ(r.pairs_checked, 1U);  // uav1–uav2 only: the track 0.3 m from uav1 is uav1
  ASSERT_EQ(r.events.size(), 1U);
  EXPECT_EQ(r.events[0].encounter.alert.first_id, "uav1");
  EXPECT_EQ(r.events[0].encounter.alert.second_id, "uav2");
  EXPECT_TRUE(m.Tracks().empty());
}

TEST(Monitor, ObjectsArePropagatedToTheEvaluationInstant) {
  Monitor m{MonitorConfig{}};
  // The track's sample is 1 s old: at 26 m, closing at 10 m/s, so at `now`
  // it is at 16 m with ξ_k at 14 m — CONFLICT.
  m.OnVehicleState(Uav("uav1", {0, 0}, At(1)));
  m.OnTrack(Obstacle("trk-1", {26, 0}, At(1), {-10, 0}));
  // Without propagation 26 m (and ξ_k 24 m) is outside r_a + r_k = 17.5.
  const CycleReport r = m.Evaluate(At(2));
  ASSERT_EQ(r.events.size(), 1U);
  EXPECT_NEAR(r.events[0].encounter.alert.distance_m, 16.0, 1e-6);
  EXPECT_EQ(r.events[0].encounter.alert.level, AlertLevel::kConflict);  // ξ_k at 14 m
}

TEST(Monitor, OlderSamplesDoNotReplaceNewerOnes) {
  Monitor m{MonitorConfig{}};
  m.OnVehicleState(Uav("uav1", {0, 0}, At(1)));
  m.OnVehicleState(Uav("uav1", {50, 0}, At(0.5)));
  EXPECT_EQ(m.vehicles().at("uav1").state.position.x(), 0.0);
}

TEST(Monitor, TrueSeparationFromTruth) {
  Monitor m{MonitorConfig{}};
  TruthState truth;
  truth.object_id = "obstacle1";
  truth.radius_m = 10;
  auto step = [&](double t, double x) {
    m.OnVehicleState(Uav("uav1", {0, 0}, At(t)));
    truth.stamp_ns = At(t);
    truth.position = {x, 0};
    m.OnTruth(truth);
    m.Evaluate(At(t));
  };
  step(0, 30);
  EXPECT_NEAR(*m.vehicles().at("uav1").true_clearance_m, 30 - 0.5 - 10, 1e-9);
  EXPECT_EQ(m.truth_summary().losses_of_separation, 0);
  step(1, 14);  // inside r_s + r_truth = 15: one loss
  step(2, 13);  // the same episode
  step(3, 20);
  step(4, 12);  // a second one
  EXPECT_EQ(m.truth_summary().losses_of_separation, 2);
  EXPECT_NEAR(*m.truth_summary().min_clearance_m, 12 - 10.5, 1e-9);
  EXPECT_NEAR(*m.truth_summary().min_clearance_run_m, 12 - 10.5, 1e-9);
  step(5, 25);
  EXPECT_NEAR(*m.truth_summary().min_clearance_m, 25 - 10.5, 1e-9);
  EXPECT_NEAR(*m.vehicles().at("uav1").min_true_clearance_m, 12 - 10.5, 1e-9);
}

TEST(Monitor, BadConfigThrows) {
  MonitorConfig c;
  c.look_ahead_s = 0;
  EXPECT_FALSE(CheckMonitorConfig(c).empty());
  EXPECT_THROW(Monitor{c}, std::invalid_argument);
  c = MonitorConfig{};
  c.hysteresis_margin_m = std::nan("");
  ASSERT_EQ(CheckMonitorConfig(c).size(), 1U);
  EXPECT_EQ(CheckMonitorConfig(c)[0].field, "hysteresis_margin_m");
}

}  // namespace
}  // namespace wellclear::monitor
