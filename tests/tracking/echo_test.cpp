// A radar that sees the vehicles as well as the obstacles (traffic's
// `sees_vehicles: true`), in process (no DDS): the demo scenario flown by
// libs/sim, scanned by the simulated radar of the demo (10 Hz, σ = 2 m,
// Pd = 0.95, one false plot per scan, 50 ms latency), tracked by the default
// tracker, which is given every vehicle's own state after each scan as
// wellclear-tracker is.
//
// Given six vehicles that turn hard around each other in the centre, when
// their radar returns are tracked, then no vehicle is ever shadowed by a
// second, unfused track of itself (an established track within 3 m of it,
// with its velocity within 3 m/s, and nowhere near a real obstacle) — the
// echo that agents would avoid and the monitor would report as a collision.
#include <algorithm>
#include <cmath>
#include <gtest/gtest.h>
#include <set>
#include <string>
#include <vector>

#include "test_radar.hpp"

#include "wellclear/config/scenario_file.hpp"
#include "wellclear/sim/radar.hpp"
#include "wellclear/sim/simulator.hpp"
#include "wellclear/tracking/tracker.hpp"

namespace wellclear::tracking {
namespace {

constexpr StampNs kT0 = 1'700'000'000 * kNsPerSecond;

struct EchoRun {
  long echo_scans = 0;           // scans with at least one echo track
  std::set<std::string> echoes;  // their track ids
  std::set<std::string> vehicles_fused;
};

EchoRun FlyDemo(std::uint64_t seed) {
  const auto loaded = config::LoadScenarioFile(std::string(WELLCLEAR_SOURCE_DIR) +
                                               "/deploy/scenarios/demo.textproto");
  EXPECT_TRUE(loaded) << loaded.error().message;
  if (!loaded) return {};
  sim::Simulator simulator(loaded.value().scenario);
  const sim::Scenario& scenario = simulator.scenario();

  sim::RadarParams params = sim::Sigma2Radar("radar1", Vec2::Zero(), 800.0);
  params.detection_probability = 0.95;
  params.false_plots_per_scan = 1.0;
  params.latency_s = 0.05;
  sim::RadarModel radar(params, seed);
  Tracker tracker;
  EchoRun run;

  const auto steps_per_scan =
      static_cast<long>(std::lround(params.update_period_s / scenario.control_period_s));
  for (long k = 0; !simulator.done(); ++k) {
    if (simulator.step_index() % steps_per_scan == 0) {
      const sim::Snapshot& now = simulator.snapshot();
      const StampNs stamp = kT0 + SecondsToNs(now.time_s);
      std::vector<sim::RadarTarget> targets;
      for (std::size_t i = 0; i < now.vehicles.size(); ++i)
        targets.push_back({scenario.vehicles[i].id, now.vehicles[i].position, "", "", {}});
      for (std::size_t i = 0; i < now.obstacles.size(); ++i)
        targets.push_back({scenario.obstacles[i].id, now.obstacles[i].position, "", "", {}});
      const sim::RadarScan scan = radar.Scan(stamp, targets);
      std::vector<Plot> plots;
      for (const sim::RadarPlot& r : scan.plots) {
        Plot p;
        p.sensor_id = r.sensor_id;
        p.stamp_ns = r.stamp_ns;
        p.position = r.position;
        p.covariance = r.covariance;
        plots.push_back(p);
      }
      EXPECT_TRUE(tracker.Update(plots, scan.delivery_stamp_ns).empty());
      std::vector<VehicleReport> reports;
      for (std::size_t i = 0; i < now.vehicles.size(); ++i) {
        reports.push_back(
            {scenario.vehicles[i].id, stamp, now.vehicles[i].position, now.vehicles[i].velocity});
      }
      tracker.FuseCooperative(reports);

      bool echo_now = false;
      for (const Track& t : tracker.Tracks()) {
        if (t.status != TrackStatus::kConfirmed && t.status != TrackStatus::kCoasting) continue;
        if (t.source == TrackSource::kFused) {
          run.vehicles_fused.insert(t.external_id);
          continue;
        }
        bool near_obstacle = false;
        for (const sim::ObstacleState& o : now.obstacles)
          near_obstacle = near_obstacle || (t.position - o.position).norm() < o.radius_m + 10.0;
        if (near_obstacle) continue;
        for (const sim::VehicleSample& v : now.vehicles) {
          if ((t.position - v.position).norm() < 3.0 && (t.velocity - v.velocity).norm() < 3.0) {
            echo_now = true;
            run.echoes.insert(t.track_id);
          }
        }
      }
      if (echo_now) ++run.echo_scans;
    }
    simulator.Step();
  }
  return run;
}

TEST(Echo, VehiclesSeenByTheRadarAreNeverShadowedByTheirOwnEcho) {
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    const EchoRun run = FlyDemo(seed);
    EXPECT_EQ(run.echo_scans, 0) << "seed " << seed << ": " << run.echoes.size() << " echo tracks";
    EXPECT_EQ(run.vehicles_fused.size(), 6U) << "seed " << seed;
  }
}

}  // namespace
}  // namespace wellclear::tracking
