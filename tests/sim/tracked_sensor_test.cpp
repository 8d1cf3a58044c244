// The Monte Carlo's tracked sensor: radar plots through the tracker, what
// the vehicle sees of its obstacles at each control instant.
#include "wellclear/sim/tracked_sensor.hpp"

#include <chrono>
#include <cmath>
#include <cstdint>
#include <gtest/gtest.h>
#include <iostream>
#include <set>
#include <stdexcept>
#include <vector>

namespace wellclear::sim {
namespace {

constexpr double kStepS = 0.01;  // the Monte Carlo's control period

avoidance::MovingObstacle Obstacle(Vec2 position, Vec2 velocity, double radius_m) {
  return {position, velocity, radius_m};
}

Vec2 TruthAt(const avoidance::MovingObstacle& o, StampNs stamp_ns) {
  return o.position + o.velocity * NsToSeconds(stamp_ns);
}

double TimeOfStep(int step) { return step * kStepS; }

// Flies the sensor from t = 0 to `end_s` in control steps; returns the last
// output (copied).
std::vector<SensedObstacle> RunTo(TrackedSensor& sensor, double end_s,
                                  std::span<const avoidance::MovingObstacle> truth) {
  std::vector<SensedObstacle> out;
  const int steps = static_cast<int>(std::lround(end_s / kStepS));
  for (int i = 0; i <= steps; ++i) {
    const auto seen = sensor.Observe(TimeOfStep(i), truth);
    out.assign(seen.begin(), seen.end());
  }
  return out;
}

TEST(TrackedSensor, DeliversNothingBeforeTheLatency) {
  TrackedSensorSettings settings;
  settings.latency_s = 0.1;
  TrackedSensor sensor(settings, 1);
  const std::vector<avoidance::MovingObstacle> truth{Obstacle({100, 50}, {5, -3}, 4)};
  for (int i = 0; i < 10; ++i) {  // t = 0 .. 0.09 s
    EXPECT_TRUE(sensor.Observe(TimeOfStep(i), truth).empty()) << "t = " << TimeOfStep(i);
    EXPECT_EQ(sensor.scans_delivered(), 0) << "t = " << TimeOfStep(i);
  }
  sensor.Observe(TimeOfStep(10), truth);  // t = 0.1 s: the scan of t = 0 arrives
  EXPECT_EQ(sensor.scans_delivered(), 1);
  EXPECT_EQ(sensor.last_scan_stamp_ns(), 0);
  sensor.Observe(TimeOfStep(19), truth);
  EXPECT_EQ(sensor.scans_delivered(), 1);
  sensor.Observe(TimeOfStep(20), truth);
  EXPECT_EQ(sensor.scans_delivered(), 2);
  EXPECT_EQ(sensor.last_scan_stamp_ns(), SecondsToNs(0.1));
}

TEST(TrackedSensor, WithoutLatencyTheFirstScanIsSeenAtOnce) {
  TrackedSensorSettings settings;
  settings.latency_s = 0.0;
  TrackedSensor sensor(settings, 1);
  const std::vector<avoidance::MovingObstacle> truth{Obstacle({100, 50}, {5, -3}, 4)};
  sensor.Observe(0.0, truth);
  EXPECT_EQ(sensor.scans_delivered(), 1);
  EXPECT_EQ(sensor.tracker().Tracks().size(), 1U);  // a tentative track, not shown
}

TEST(TrackedSensor, ShowsNoTrackBeforeItIsConfirmed) {
  // Pd = 1 and the default 3 of 5: confirmed by the third scan (t = 0.2 s),
  // delivered at 0.3 s.
  TrackedSensorSettings settings;
  settings.latency_s = 0.1;
  TrackedSensor sensor(settings, 7);
  const std::vector<avoidance::MovingObstacle> truth{Obstacle({-80, 20}, {-4, 6}, 4)};
  for (int i = 0; i < 30; ++i) {
    EXPECT_TRUE(sensor.Observe(TimeOfStep(i), truth).empty()) << "t = " << TimeOfStep(i);
  }
  EXPECT_EQ(sensor.scans_delivered(), 2);
  EXPECT_EQ(sensor.tracker().Tracks().size(), 1U);
  EXPECT_EQ(sensor.tracker().Tracks()[0].status, TrackStatus::kTentative);
  EXPECT_EQ(sensor.Observe(TimeOfStep(30), truth).size(), 1U);
}

TEST(TrackedSensor, TracksOneObstacleAtConstantVelocity) {
  TrackedSensorSettings settings;  // σ = 2 m, Pd = 1, 10 Hz, 0.1 s latency
  const avoidance::MovingObstacle o = Obstacle({100, 50}, {5, -3}, 4);
  const std::vector<avoidance::MovingObstacle> truth{o};
  TrackedSensor sensor(settings, 42);
  const StampNs latency_ns = SecondsToNs(settings.latency_s);
  for (int i = 0; i <= 200; ++i) {  // to t = 2 s
    const double t = TimeOfStep(i);
    const auto seen = sensor.Observe(t, truth);
    ASSERT_LE(seen.size(), 1U) << "t = " << t;
    if (t >= 0.5) {
      ASSERT_EQ(seen.size(), 1U) << "t = " << t;
    }
    for (const SensedObstacle& s : seen) {
      // Latency: only what was measured L ago or earlier; the stamp is the
      // last delivered scan's measurement time (Pd = 1: every scan hits).
      EXPECT_LE(s.stamp_ns, SecondsToNs(t) - latency_ns) << "t = " << t;
      EXPECT_EQ(s.stamp_ns, sensor.last_scan_stamp_ns()) << "t = " << t;
      EXPECT_LT((s.position - TruthAt(o, s.stamp_ns)).norm(), 3.0 * settings.sigma_m)
          << "t = " << t;
      EXPECT_EQ(s.radius_m, 4.0);
      EXPECT_GT(s.position_covariance.trace(), 0.0);
    }
  }
  const auto seen = sensor.Observe(2.0, truth);
  ASSERT_EQ(seen.size(), 1U);
  EXPECT_EQ(seen[0].stamp_ns, SecondsToNs(1.9));
  // After 2 s (20 scans of σ = 2 m) the velocity is known to about 0.5 m/s.
  EXPECT_LT((seen[0].velocity - o.velocity).norm(), 1.5)
      << seen[0].velocity.transpose() << " vs " << o.velocity.transpose();
  // The filter's position σ is below the plots' by then.
  EXPECT_LT(seen[0].position_covariance.trace(), 2.0 * settings.sigma_m * settings.sigma_m);
}

TEST(TrackedSensor, TracksWithMissedDetections) {
  TrackedSensorSettings settings;
  settings.detection_probability = 0.7;
  const avoidance::MovingObstacle o = Obstacle({-150, 30}, {8, 1}, 6);
  const std::vector<avoidance::MovingObstacle> truth{o};
  TrackedSensor sensor(settings, 3);
  const StampNs period_ns = SecondsToNs(settings.period_s);
  int steps_after_2s = 0;
  int steps_with_one = 0;
  for (int i = 0; i <= 1000; ++i) {  // 10 s
    const double t = TimeOfStep(i);
    const auto seen = sensor.Observe(t, truth);
    ASSERT_LE(seen.size(), 1U) << "t = " << t;
    if (t >= 2.0) {
      ++steps_after_2s;
      if (seen.size() == 1) ++steps_with_one;
    }
    for (const SensedObstacle& s : seen) {
      // A scan that missed the only obstacle leaves the track at the stamp
      // of the last one that hit.
      EXPECT_LE(s.stamp_ns, sensor.last_scan_stamp_ns());
      EXPECT_EQ(s.stamp_ns % period_ns, 0) << s.stamp_ns;
      EXPECT_LT((s.position - TruthAt(o, s.stamp_ns)).norm(), 4.0 * settings.sigma_m)
          << "t = " << t;
      EXPECT_EQ(s.radius_m, 6.0);
    }
  }
  // Never deleted (3 s without a plot at Pd = 0.7: 0.3^30), shown while coasting.
  EXPECT_EQ(steps_with_one, steps_after_2s);
  EXPECT_EQ(sensor.tracker().counters().tracks_confirmed, 1);
  const auto seen = sensor.Observe(10.0, truth);
  ASSERT_EQ(seen.size(), 1U);
  EXPECT_LT((seen[0].velocity - o.velocity).norm(), 1.0);
}

TEST(TrackedSensor, GivesEachTrackItsObstaclesRadius) {
  TrackedSensorSettings settings;
  settings.detection_probability = 0.9;
  const std::vector<avoidance::MovingObstacle> truth{Obstacle({200, 100}, {-6, 0}, 3),
                                                     Obstacle({-50, -200}, {0, 7}, 15)};
  TrackedSensor sensor(settings, 11);
  const auto seen = RunTo(sensor, 3.0, truth);
  ASSERT_EQ(seen.size(), 2U);
  std::set<double> radii;
  for (const SensedObstacle& s : seen) {
    radii.insert(s.radius_m);
    const avoidance::MovingObstacle& own = s.radius_m == 3.0 ? truth[0] : truth[1];
    EXPECT_LT((s.position - TruthAt(own, s.stamp_ns)).norm(), 4.0 * settings.sigma_m);
    EXPECT_LT((s.velocity - own.velocity).norm(), 1.5);
  }
  EXPECT_EQ(radii, (std::set<double>{3.0, 15.0}));
}

bool Same(std::span<const SensedObstacle> a, std::span<const SensedObstacle> b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a[i].position != b[i].position || a[i].velocity != b[i].velocity ||
        a[i].radius_m != b[i].radius_m || a[i].stamp_ns != b[i].stamp_ns ||
        a[i].position_covariance != b[i].position_covariance)
      return false;
  }
  return true;
}

TEST(TrackedSensor, IsDeterministicForASeed) {
  TrackedSensorSettings settings;
  settings.detection_probability = 0.8;
  const std::vector<avoidance::MovingObstacle> truth{
      Obstacle({120, 10}, {-5, 0}, 2), Obstacle({-60, 90}, {3, -4}, 8),
      Obstacle({30, -140}, {0, 9}, 12), Obstacle({-200, -20}, {10, 1}, 5)};
  TrackedSensor a(settings, 99);
  TrackedSensor b(settings, 99);
  TrackedSensor c(settings, 100);
  bool differs = false;
  std::size_t shown = 0;
  for (int i = 0; i <= 500; ++i) {
    const double t = TimeOfStep(i);
    const auto sa = a.Observe(t, truth);
    const auto sb = b.Observe(t, truth);
    const auto sc = c.Observe(t, truth);
    ASSERT_TRUE(Same(sa, sb)) << "t = " << t;
    if (!Same(sa, sc)) differs = true;
    shown = sa.size();
  }
  EXPECT_EQ(shown, truth.size());
  EXPECT_TRUE(differs);
}

TEST(TrackedSensor, DoesNotDependOnHowOftenItIsAsked) {
  // Scans run at their delivery time whatever the calls: one call at 3 s
  // gives what 301 calls give.
  TrackedSensorSettings settings;
  settings.detection_probability = 0.9;
  const std::vector<avoidance::MovingObstacle> truth{Obstacle({120, 10}, {-5, 0}, 2),
                                                     Obstacle({-60, 90}, {3, -4}, 8)};
  TrackedSensor stepped(settings, 5);
  TrackedSensor jumped(settings, 5);
  const auto a = RunTo(stepped, 3.0, truth);
  const auto b = jumped.Observe(3.0, truth);
  EXPECT_EQ(a.size(), 2U);
  EXPECT_TRUE(Same(a, b));
  EXPECT_EQ(stepped.scans_delivered(), jumped.scans_delivered());
}

TEST(TrackedSensor, RejectsBadSettingsAndTimeGoingBack) {
  auto with = [](auto change) {
    TrackedSensorSettings s;
    change(s);
    return s;
  };
  EXPECT_THROW(TrackedSensor(with([](auto& s) { s.period_s = 0.0; }), 1), std::invalid_argument);
  EXPECT_THROW(TrackedSensor(with([](auto& s) { s.sigma_m = 0.0; }), 1), std::invalid_argument);
  EXPECT_THROW(TrackedSensor(with([](auto& s) { s.detection_probability = 1.5; }), 1),
               std::invalid_argument);
  EXPECT_THROW(TrackedSensor(with([](auto& s) { s.latency_s = -0.1; }), 1), std::invalid_argument);
  EXPECT_THROW(TrackedSensor(with([](auto& s) { s.tracker.confirm_hits = 0; }), 1),
               std::invalid_argument);
  TrackedSensor sensor(TrackedSensorSettings{}, 1);
  const std::vector<avoidance::MovingObstacle> truth{Obstacle({0, 0}, {1, 0}, 1)};
  sensor.Observe(1.0, truth);
  EXPECT_THROW(sensor.Observe(0.5, truth), std::invalid_argument);
  EXPECT_THROW(sensor.Observe(std::nan(""), truth), std::invalid_argument);
  EXPECT_NO_THROW(sensor.Observe(1.0, truth));
}

TEST(TrackedSensor, CostPerObserve) {
  // Printed, not asserted: four obstacles, one 60 s encounter at 100 Hz.
  const std::vector<avoidance::MovingObstacle> truth{
      Obstacle({120, 10}, {-5, 0}, 2), Obstacle({-60, 90}, {3, -4}, 8),
      Obstacle({30, -140}, {0, 9}, 12), Obstacle({-200, -20}, {10, 1}, 5)};
  TrackedSensorSettings settings;
  settings.detection_probability = 0.9;
  constexpr int kSteps = 6000;
  TrackedSensor sensor(settings, 1);
  std::size_t shown = 0;
  const auto start = std::chrono::steady_clock::now();
  for (int i = 0; i <= kSteps; ++i) shown += sensor.Observe(TimeOfStep(i), truth).size();
  const auto elapsed = std::chrono::steady_clock::now() - start;
  const double us = std::chrono::duration<double, std::micro>(elapsed).count();
  std::cout << "[ cost     ] " << us / (kSteps + 1) << " us per Observe (4 obstacles, "
            << sensor.scans_delivered() << " scans, " << us / sensor.scans_delivered()
            << " us per scan; " << static_cast<double>(shown) / (kSteps + 1)
            << " tracks shown per call)\n";
  EXPECT_GT(shown, 0U);
}

}  // namespace
}  // namespace wellclear::sim
