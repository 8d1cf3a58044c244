// Airspace sectors against the law (issue 23, docs/sectors.md): with
// sectors, an agent's law sees only what its cells deliver — the objects
// written into a cell it has open (bus::SectoredWriter: each object into
// every cell within reach_m of it; bus::SectoredReader: the cells within
// reach_m of the vehicle open, closed beyond 2 × reach_m, as the agent does).
// Over the super conflict scaled over 4 cells and a generated airspace of 16
// cells with moving obstacles, at every step and for every vehicle:
// - every obstacle and vehicle within reach_m (its avoidance area plus the
//   look-ahead) is among what its cells deliver;
// - its law, run on what its cells deliver only, gives the command of the
//   unsectored run bit for bit.
// This is the geometry of sectors; that the cells are open and matched by
// the time their data matters is what the process tests show
// (surveillance_integration_test, the encounter at a corner of four cells).
#include <cstddef>
#include <gtest/gtest.h>
#include <set>
#include <string>
#include <vector>

#include "test_scenarios.hpp"

#include "wellclear/core/sectors.hpp"
#include "wellclear/guidance/step.hpp"
#include "wellclear/guidance/world.hpp"
#include "wellclear/sim/simulator.hpp"

namespace wellclear::sim {
namespace {

struct SectoredRun {
  long steps = 0;
  long laws_checked = 0;
  long missing = 0;           // objects within reach that the cells did not deliver
  long commands_differ = 0;   // steps whose sectored command is not the unsectored one
  std::size_t delivered = 0;  // objects delivered, summed over vehicles and steps
  std::size_t whole = 0;      // objects there were, likewise
  std::size_t max_open = 0;   // cells a vehicle had open, at most
};

// The vehicle's law on what its cells deliver.
Vec2 SectoredCommand(const Scenario& scenario, const Snapshot& s, std::size_t i,
                     const std::vector<std::size_t>& obstacles,
                     const std::vector<std::size_t>& vehicles, int waypoint_index,
                     guidance::World& world, guidance::Guidance& guidance) {
  guidance::WorldOptions options;
  options.combine_parallel_obstacles = scenario.combine_parallel_obstacles;
  options.combine_velocity_tolerance_mps = scenario.combine_velocity_tolerance_mps;
  options.vehicles_are_obstacles = scenario.vehicles_avoid_each_other;
  world.Begin(0, options);
  for (const std::size_t k : obstacles) {
    const ObstacleState& o = s.obstacles[k];
    guidance::KnownObstacle known{o.position, o.velocity, o.radius_m};
    known.vertical = o.vertical;
    world.AddObstacle(known);
  }
  int self = -1;
  for (const std::size_t j : vehicles) {
    const VehicleSpec& spec = scenario.vehicles[j];
    guidance::KnownVehicle known{s.vehicles[j].position, s.vehicles[j].velocity, spec.params.gain_l,
                                 spec.params.safety_radius_m};
    known.vertical = spec.safety_extent();
    const int index = world.AddVehicle(known);
    if (j == i) self = index;
  }
  const VehicleSpec& spec = scenario.vehicles[i];
  const guidance::ReaderView view{spec.params.avoidance_radius_m, spec.avoidance_extent()};
  world.Finish({std::span<const guidance::ReaderView>(&view, 1), spec.params.avoidance_radius_m,
                spec.params.gain_l});
  guidance::VehicleInput input(
      {s.vehicles[i].position, s.vehicles[i].velocity}, spec.params, spec.law,
      {spec.waypoints, static_cast<std::uint32_t>(waypoint_index), spec.arrival_tolerance_m}, self);
  input.band = spec.avoidance_extent();
  return guidance.Step(world, input).command;
}

SectoredRun FlyWithSectors(const Scenario& scenario, double side_m, double reach_m) {
  const SectorGrid grid(side_m);
  Simulator sim(scenario);
  const std::size_t nv = scenario.vehicles.size();
  const std::size_t no = scenario.obstacles.size();
  std::vector<SectorSubscription> reads(nv, SectorSubscription(grid, reach_m, 2 * reach_m));
  std::vector<SectorPublication> writes(nv + no, SectorPublication(grid, reach_m));
  std::vector<int> waypoint(nv, 0);
  guidance::World world;
  guidance::Guidance guidance;
  SectoredRun run;
  while (true) {
    const Snapshot& s = sim.snapshot();
    const auto position = [&](std::size_t n) {
      return n < nv ? s.vehicles[n].position : s.obstacles[n - nv].position;
    };
    for (std::size_t n = 0; n < nv + no; ++n) writes[n].Update(position(n));
    for (std::size_t i = 0; i < nv; ++i) {
      reads[i].Update(s.vehicles[i].position);
      const std::set<SectorCell>& open = reads[i].open();
      run.max_open = std::max(run.max_open, open.size());
      std::vector<std::size_t> obstacles, vehicles;
      for (std::size_t n = 0; n < nv + no; ++n) {
        bool delivered = n == i;  // its own state
        for (const SectorCell& c : writes[n].cells()) delivered = delivered || open.count(c) != 0;
        if (!delivered && (position(n) - s.vehicles[i].position).norm() <= reach_m) ++run.missing;
        if (!delivered) continue;
        (n < nv ? vehicles : obstacles).push_back(n < nv ? n : n - nv);
        if (n != i) ++run.delivered;
      }
      run.whole += nv + no - 1;
      const Vec2 command =
          SectoredCommand(scenario, s, i, obstacles, vehicles, waypoint[i], world, guidance);
      if (!(command == s.vehicles[i].command)) ++run.commands_differ;
      ++run.laws_checked;
      waypoint[i] = s.vehicles[i].waypoint_index;
    }
    if (sim.done()) break;
    sim.Step();
    ++run.steps;
  }
  return run;
}

void ExpectSameLawWithSectors(const Scenario& scenario, double side_m, double reach_m) {
  const SectoredRun run = FlyWithSectors(scenario, side_m, reach_m);
  std::cout << scenario.vehicles.size() << " vehicles, " << scenario.obstacles.size()
            << " obstacles, cells of " << side_m << " m, reach " << reach_m
            << " m: " << run.laws_checked << " steps of a law, "
            << 100.0 * static_cast<double>(run.delivered) / static_cast<double>(run.whole)
            << " % of the other objects delivered, at most " << run.max_open << " cells open\n";
  EXPECT_GT(run.steps, 100);
  EXPECT_EQ(run.missing, 0);
  EXPECT_EQ(run.commands_differ, 0);
  // Sectors cut what a vehicle receives (or the test shows nothing).
  EXPECT_LT(run.delivered, run.whole);
}

TEST(SectoredView, SuperConflictOverFourCellsFliesAsWithoutSectors) {
  // The paper's 41 vehicles on a circle of 400 m around the corner of four
  // cells of 450 m, 90 s at 20 Hz (they meet in the centre); reach 100 m:
  // r_a 22.5 + r_s 15 + 2 × 5.25 m/s × 6 s.
  ExpectSameLawWithSectors(testing::ShortSuperConflict(), 450.0, 100.0);
}

TEST(SectoredView, GeneratedAirspaceWithObstaclesFliesAsWithoutSectors) {
  // 80 vehicles and 20 moving obstacles in 400 m × 400 m over cells of
  // 100 m, obstacles combined and not.
  for (const bool combine : {false, true}) {
    Scenario scenario = testing::Generated(80, 400.0, 20, 10.0);
    scenario.control_period_s = 0.05;
    scenario.combine_parallel_obstacles = combine;
    SCOPED_TRACE(combine ? "combined" : "uncombined");
    ExpectSameLawWithSectors(scenario, 100.0, 60.0);
  }
}

}  // namespace
}  // namespace wellclear::sim
