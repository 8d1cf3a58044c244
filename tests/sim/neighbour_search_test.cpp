// libs/sim: the grid neighbour search gives the same run as brute force over
// every pair — every snapshot and the summary equal bit for bit — on the
// paper's super conflict and on generated dense and sparse airspaces; and a
// run on several threads is the run on one.
#include <gtest/gtest.h>
#include <string>
#include <vector>

#include "sim_app.hpp"
#include "test_scenarios.hpp"

#include "wellclear/config/scenario_file.hpp"
#include "wellclear/sim/simulator.hpp"

namespace wellclear::sim {
namespace {

void ExpectSame(const std::optional<double>& grid, const std::optional<double>& brute,
                const std::string& what) {
  ASSERT_EQ(grid.has_value(), brute.has_value()) << what;
  if (grid) {
    EXPECT_EQ(*grid, *brute) << what;
  }
}

struct Setup {
  NeighbourSearch search = NeighbourSearch::kGrid;
  int threads = 1;
};

// Steps both simulators together and compares every instant (by default the
// grid against brute force, on one thread each).
void ExpectSameRun(const Scenario& scenario, Setup first = {},
                   Setup second = {NeighbourSearch::kBruteForce, 1}) {
  Simulator grid(scenario, first.search, first.threads);
  Simulator brute(scenario, second.search, second.threads);
  for (;;) {
    const Snapshot& g = grid.snapshot();
    const Snapshot& b = brute.snapshot();
    ASSERT_EQ(g.time_s, b.time_s);
    for (std::size_t i = 0; i < g.vehicles.size(); ++i) {
      const VehicleSample& vg = g.vehicles[i];
      const VehicleSample& vb = b.vehicles[i];
      const std::string at = scenario.vehicles[i].id + " at t = " + std::to_string(g.time_s);
      ASSERT_EQ(vg.position, vb.position) << at;
      ASSERT_EQ(vg.velocity, vb.velocity) << at;
      ASSERT_EQ(vg.command, vb.command) << at;
      ASSERT_EQ(vg.mode, vb.mode) << at;
      ASSERT_EQ(vg.waypoint_index, vb.waypoint_index) << at;
      ASSERT_EQ(vg.waypoint_distance_m, vb.waypoint_distance_m) << at;
      ExpectSame(vg.obstacle_clearance_m, vb.obstacle_clearance_m, "obstacle clearance, " + at);
      ExpectSame(vg.vehicle_clearance_m, vb.vehicle_clearance_m, "vehicle clearance, " + at);
      if (::testing::Test::HasFailure()) return;
    }
    for (std::size_t k = 0; k < g.obstacles.size(); ++k) {
      ASSERT_EQ(g.obstacles[k].position, b.obstacles[k].position);
    }
    if (grid.done()) break;
    grid.Step();
    brute.Step();
  }
  ASSERT_TRUE(brute.done());
  const Summary g = grid.summary();
  const Summary b = brute.summary();
  EXPECT_EQ(g.conflicts, b.conflicts);
  ExpectSame(g.last_conflict_end_s, b.last_conflict_end_s, "last conflict end");
  ASSERT_EQ(g.vehicles.size(), b.vehicles.size());
  for (std::size_t i = 0; i < g.vehicles.size(); ++i) {
    const VehicleSummary& vg = g.vehicles[i];
    const VehicleSummary& vb = b.vehicles[i];
    EXPECT_EQ(vg.arrived, vb.arrived) << vg.id;
    ExpectSame(vg.arrival_time_s, vb.arrival_time_s, vg.id + " arrival");
    EXPECT_EQ(vg.final_waypoint_distance_m, vb.final_waypoint_distance_m) << vg.id;
    ExpectSame(vg.min_obstacle_clearance_m, vb.min_obstacle_clearance_m, vg.id);
    ExpectSame(vg.min_obstacle_clearance_true_m, vb.min_obstacle_clearance_true_m, vg.id);
    ExpectSame(vg.min_vehicle_separation_m, vb.min_vehicle_separation_m, vg.id);
    EXPECT_EQ(vg.path_length_m, vb.path_length_m) << vg.id;
  }
}

using testing::Generated;

TEST(NeighbourSearch, SuperConflictGridEqualsBruteForce) {
  // Given the paper's 41 vehicles, at 20 Hz to keep the test short (the
  // first 90 s: both circles meet in the centre)
  const Scenario scenario = testing::ShortSuperConflict();
  // Then the grid run is the brute-force run
  ExpectSameRun(scenario);
}

TEST(NeighbourSearch, DenseAirspaceWithObstaclesGridEqualsBruteForce) {
  // Given 80 vehicles and 20 moving obstacles in 400 m × 400 m (a vehicle
  // every 45 m, r_a = 22.5 m), obstacles uncombined (the law sees them
  // through the grid) and combined
  for (const bool combine : {false, true}) {
    Scenario scenario = Generated(80, 400.0, 20, 10.0);
    scenario.control_period_s = 0.05;
    scenario.combine_parallel_obstacles = combine;
    SCOPED_TRACE(combine ? "combined" : "uncombined");
    ExpectSameRun(scenario);
  }
}

TEST(NeighbourSearch, LayeredAirspaceGridEqualsBruteForce) {
  // Given the dense airspace on three layers (0, 25, 50 m; h_s = 10 m,
  // h_a = 20 m) with obstacles at known altitudes, some climbing or
  // descending through the layers, combined and not
  for (const bool combine : {false, true}) {
    Scenario scenario = Generated(80, 400.0, 20, 10.0);
    scenario.control_period_s = 0.05;
    scenario.combine_parallel_obstacles = combine;
    for (std::size_t i = 0; i < scenario.vehicles.size(); ++i) {
      VehicleSpec& v = scenario.vehicles[i];
      v.altitude_m = 25.0 * static_cast<double>(i % 3);
      v.safety_half_height_m = 10.0;
      v.avoidance_half_height_m = 20.0;
    }
    for (std::size_t k = 0; k < scenario.obstacles.size(); ++k) {
      ObstacleSpec& o = scenario.obstacles[k];
      if (k % 4 == 3) continue;  // unknown altitude: every layer
      o.altitude_m = 12.5 * static_cast<double>(k % 5);
      o.half_height_m = 2.0;
      o.vertical_speed_mps = k % 2 == 0 ? 3.0 : -3.0;
    }
    SCOPED_TRACE(combine ? "combined" : "uncombined");
    ExpectSameRun(scenario);
  }
}

TEST(NeighbourSearch, FormationsCombinedThroughTheGridEqualBruteForce) {
  // Given the dense airspace crossed by two formations of four obstacles
  // flying in parallel 12 m apart (each becomes one combined obstacle that
  // the law sees through the combined set's own grid)
  Scenario scenario = Generated(80, 400.0, 20, 10.0);
  scenario.control_period_s = 0.05;
  for (int f = 0; f < 2; ++f) {
    for (int m = 0; m < 4; ++m) {
      ObstacleSpec o;
      o.id = "formation" + std::to_string(f) + "_" + std::to_string(m);
      o.radius_m = 3.0;
      o.position = f == 0 ? Vec2(-200.0, -30.0 + 12.0 * m) : Vec2(30.0 - 12.0 * m, 200.0);
      o.velocity = f == 0 ? Vec2(8.0, 0.0) : Vec2(0.0, -8.0);
      scenario.obstacles.push_back(o);
    }
  }
  // (the grouping does combine them: at least six obstacles fewer)
  const std::vector<avoidance::CombinedObstacle> groups = [&] {
    std::vector<avoidance::MovingObstacle> moving;
    for (const ObstacleSpec& o : scenario.obstacles)
      moving.push_back({o.position, o.velocity, o.radius_m});
    return avoidance::CombineParallelObstacles(
        moving,
        {scenario.vehicles[0].params.avoidance_radius_m, scenario.combine_velocity_tolerance_mps});
  }();
  ASSERT_LE(groups.size(), scenario.obstacles.size() - 6);
  // Then the grid run is the brute-force run
  ExpectSameRun(scenario);
}

TEST(NeighbourSearch, SparseAirspaceGridEqualsBruteForce) {
  // Given a few vehicles and obstacles tens of kilometres apart (the grid's
  // cells grow; the nearest is many cells away)
  Scenario scenario = Generated(6, 50'000.0, 3, 5.0);
  scenario.control_period_s = 0.05;
  ExpectSameRun(scenario);
}

TEST(Threads, SeveralThreadsGiveTheRunOfOne) {
  // Given the super conflict, the dense airspace with obstacles (combined)
  // and the layered one, on 2 and 3 threads (parts of unequal size)
  Scenario layered = Generated(80, 400.0, 20, 10.0);
  layered.control_period_s = 0.05;
  for (std::size_t i = 0; i < layered.vehicles.size(); ++i) {
    layered.vehicles[i].altitude_m = 25.0 * static_cast<double>(i % 3);
    layered.vehicles[i].safety_half_height_m = 10.0;
    layered.vehicles[i].avoidance_half_height_m = 20.0;
  }
  Scenario dense = Generated(80, 400.0, 20, 10.0);
  dense.control_period_s = 0.05;
  const Scenario super_conflict = testing::ShortSuperConflict();
  for (const Scenario* scenario : std::vector<const Scenario*>{&super_conflict, &dense, &layered}) {
    for (const int threads : {2, 3}) {
      SCOPED_TRACE(scenario->name + " on " + std::to_string(threads) + " threads");
      // Then every instant and the summary are those of one thread, with
      // the grid and with brute force
      ExpectSameRun(*scenario, {NeighbourSearch::kGrid, threads}, {NeighbourSearch::kGrid, 1});
      ExpectSameRun(*scenario, {NeighbourSearch::kBruteForce, threads},
                    {NeighbourSearch::kGrid, 1});
    }
  }
}

TEST(Threads, MoreThreadsThanVehiclesAndBadCounts) {
  // Given 3 vehicles on 8 threads: the same run as on one
  ExpectSameRun(Generated(3, 200.0, 2, 5.0), {NeighbourSearch::kGrid, 8},
                {NeighbourSearch::kGrid, 1});
  EXPECT_THROW(Simulator(Generated(3, 200.0, 2, 5.0), NeighbourSearch::kGrid, 0),
               std::invalid_argument);
}

TEST(NeighbourSearch, OneVehicleAloneHasNoVehicleClearance) {
  Simulator sim(Generated(1, 100.0, 0, 1.0));
  EXPECT_FALSE(sim.snapshot().vehicles[0].vehicle_clearance_m.has_value());
  EXPECT_FALSE(sim.snapshot().vehicles[0].obstacle_clearance_m.has_value());
}

}  // namespace
}  // namespace wellclear::sim
