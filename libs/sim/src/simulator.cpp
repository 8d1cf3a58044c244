#include "wellclear/sim/simulator.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>

#include "wellclear/avoidance/functions.hpp"

namespace wellclear::sim {

Simulator::Simulator(Scenario scenario, NeighbourSearch search, int threads)
    : scenario_(std::move(scenario)), search_(search) {
  if (threads < 1) throw std::invalid_argument("Simulator: threads must be >= 1");
  for (const Finding& f : CheckScenario(scenario_)) {
    if (f.severity == Finding::Severity::kError) {
      throw std::invalid_argument("Simulator: invalid scenario: " + f.message);
    }
  }
  total_steps_ = std::lround(scenario_.duration_s / scenario_.control_period_s);
  const std::size_t nv = scenario_.vehicles.size();

  std::vector<Vec2> positions;
  min_gain_l_ = std::numeric_limits<double>::infinity();
  // The summary gives each vehicle's altitude when the scenario sets any.
  const bool altitudes = std::any_of(scenario_.vehicles.begin(), scenario_.vehicles.end(),
                                     [](const VehicleSpec& u) { return u.altitude_m.has_value(); });
  for (const VehicleSpec& v : scenario_.vehicles) {
    max_safety_radius_m_ = std::max(max_safety_radius_m_, v.params.safety_radius_m);
    max_avoidance_radius_m_ = std::max(max_avoidance_radius_m_, v.params.avoidance_radius_m);
    min_gain_l_ = std::min(min_gain_l_, v.params.gain_l);
    const guidance::ReaderView view{v.params.avoidance_radius_m, v.avoidance_extent()};
    if (std::find(views_.begin(), views_.end(), view) == views_.end()) views_.push_back(view);
    kinematics_.push_back({v.position, v.velocity});
    exact_step_.push_back(avoidance::ExactStepFor(v.params.gain_l, scenario_.control_period_s));
    safety_extent_.push_back(v.safety_extent());
    safety_radius_m_.push_back(v.params.safety_radius_m);
    gain_l_.push_back(v.params.gain_l);
    positions.push_back(v.position);
    VehicleSummary summary;
    summary.id = v.id;
    if (altitudes) summary.altitude_m = v.altitude();
    per_vehicle_.push_back(std::move(summary));
  }
  waypoint_index_.assign(nv, 0);
  last_outside_time_.assign(nv, -1.0);
  for (const ObstacleSpec& o : scenario_.obstacles) {
    int target = -1;
    if (o.motion == MotionKind::kChase) {
      for (std::size_t i = 0; i < nv; ++i) {
        if (scenario_.vehicles[i].id == o.target_vehicle_id) target = static_cast<int>(i);
      }
    }
    chase_target_.push_back(target);
    snapshot_.obstacles.push_back(InitialObstacleState(o, positions, target));
  }
  snapshot_.vehicles.resize(nv);
  next_kinematics_.resize(nv);
  next_step_length_m_.resize(nv);
  next_world_vehicles_.resize(nv);
  for (std::size_t i = 0; i < nv; ++i) world_vehicles_.push_back(WorldVehicle(i, kinematics_[i]));
  // No more parts than vehicles; a pool only for two or more.
  const int parts = static_cast<int>(std::clamp<std::size_t>(nv, 1, threads));
  parts_.resize(static_cast<std::size_t>(parts));
  if (parts > 1) pool_ = std::make_unique<WorkerPool>(parts);
  Advance();
}

// The World of this instant: the obstacles as they are (truth: stamped now,
// nothing to propagate or inflate), the vehicles at their ξ, combined sets
// for each distinct r_a and, for the grid search, their grids.
void Simulator::BuildWorld() {
  guidance::WorldOptions options;
  options.combine_parallel_obstacles = scenario_.combine_parallel_obstacles;
  options.combine_velocity_tolerance_mps = scenario_.combine_velocity_tolerance_mps;
  options.vehicles_are_obstacles = scenario_.vehicles_avoid_each_other;
  options.index = search_ == NeighbourSearch::kGrid;
  world_.Begin(0, options);
  for (const ObstacleState& o : snapshot_.obstacles) {
    guidance::KnownObstacle known{o.position, o.velocity, o.radius_m};
    known.vertical = o.vertical;
    world_.AddObstacle(known);
  }
  world_.AddVehicles(world_vehicles_);
  world_.Finish({views_, max_avoidance_radius_m_, min_gain_l_});
  snapshot_.combined.clear();
  // Each combined set once, in the order the vehicles first use it (views
  // whose bands meet the same obstacles share a set).
  listed_sets_.clear();
  for (const guidance::ReaderView& view : views_) {
    const guidance::ObstacleSet& set = world_.ForReader(view);
    if (!set.combined) break;  // none is combined
    if (std::find(listed_sets_.begin(), listed_sets_.end(), &set) != listed_sets_.end()) continue;
    listed_sets_.push_back(&set);
    for (std::size_t g = 0; g < set.obstacles.size(); ++g) {
      if (set.members(g) > 1) {
        snapshot_.combined.push_back({view.avoidance_radius_m, set.obstacles[g], set.members(g)});
      }
    }
  }
}

// Vehicle i at this instant: its command from the World, the state that
// command leads to one period on, whether it is outside its arrival tolerance.
void Simulator::StepVehicle(std::size_t i, guidance::Guidance& guidance) {
  const VehicleSpec& spec = scenario_.vehicles[i];
  VehicleSample& s = snapshot_.vehicles[i];
  s.position = kinematics_[i].position;
  s.velocity = kinematics_[i].velocity;
  s.filtered_position = world_.vehicles()[i].filtered_position;
  guidance::VehicleInput input(
      kinematics_[i], spec.params, spec.law,
      {spec.waypoints, static_cast<std::uint32_t>(waypoint_index_[i]), spec.arrival_tolerance_m},
      static_cast<int>(i));
  input.band = spec.avoidance_extent();
  const guidance::StepResult& r = guidance.Step(world_, input);
  waypoint_index_[i] = static_cast<int>(r.waypoint_index);
  s.waypoint_index = waypoint_index_[i];
  s.waypoint_distance_m = (s.filtered_position - r.target).norm();
  s.command = r.command;
  s.mode = r.mode;
  next_kinematics_[i] = avoidance::StepExact(kinematics_[i], r.command, exact_step_[i]);
  next_step_length_m_[i] = (next_kinematics_[i].position - kinematics_[i].position).norm();
  next_world_vehicles_[i] = WorldVehicle(i, next_kinematics_[i]);
  if ((s.position - spec.waypoints.back()).norm() > spec.arrival_tolerance_m) {
    last_outside_time_[i] = snapshot_.time_s;
  }
}

// Vehicle i in a World: at its state (stamped now), its l, its safety
// radius and volume.
guidance::Vehicle Simulator::WorldVehicle(std::size_t i, const avoidance::Kinematics& state) const {
  guidance::KnownVehicle known{state.position, state.velocity, gain_l_[i], safety_radius_m_[i]};
  known.vertical = safety_extent_[i];
  return guidance::VehicleAfter(known, 0.0);
}

void Simulator::Advance() {
  const double t = static_cast<double>(step_) * scenario_.control_period_s;
  snapshot_.time_s = t;
  BuildWorld();
  const std::size_t nv = scenario_.vehicles.size();
  const bool grid = search_ == NeighbourSearch::kGrid;
  auto part = [&](int p) {
    std::vector<std::uint64_t>& conflicts = parts_[static_cast<std::size_t>(p)].conflicts;
    guidance::Guidance& guidance = parts_[static_cast<std::size_t>(p)].guidance;
    conflicts.clear();
    const auto [begin, end] = WorkerPool::Slice(nv, p, static_cast<int>(parts_.size()));
    // In scenario order: each vehicle's own data are read in sequence (in
    // the grid's cell order they came in no order at all, which cost more
    // than the searches' reads gained, measured at 1,000 and 10,000).
    for (std::size_t i = begin; i < end; ++i) {
      StepVehicle(i, guidance);
      if (grid) ObserveGrid(i, conflicts);
    }
  };
  if (pool_) {
    pool_->Run(part);
  } else {
    part(0);
  }
  for (const Part& done : parts_) {
    in_conflict_.insert(in_conflict_.end(), done.conflicts.begin(), done.conflicts.end());
  }
  if (!grid) ObserveBruteForce();
  UpdateConflicts(t);
}

std::uint64_t Simulator::ObstaclePairId(std::size_t i, std::size_t k) const {
  return static_cast<std::uint64_t>(i) * (scenario_.vehicles.size() + scenario_.obstacles.size()) +
         scenario_.vehicles.size() + k;
}

std::uint64_t Simulator::VehiclePairId(std::size_t i, std::size_t j) const {
  return static_cast<std::uint64_t>(i) * (scenario_.vehicles.size() + scenario_.obstacles.size()) +
         j;
}

void Simulator::UpdateConflicts(double t) {
  // A conflict begins for a pair in conflict now and not before, and ends
  // for one in conflict before and not now.
  std::sort(in_conflict_.begin(), in_conflict_.end());
  // One merge of the two sorted lists (most pairs are in both).
  auto now = in_conflict_.begin(), before = was_in_conflict_.begin();
  while (now != in_conflict_.end() || before != was_in_conflict_.end()) {
    if (before == was_in_conflict_.end() || (now != in_conflict_.end() && *now < *before)) {
      ++conflicts_;  // begins
      ++now;
    } else if (now == in_conflict_.end() || *before < *now) {
      last_conflict_end_s_ = t;  // ends
      ++before;
    } else {
      ++now;
      ++before;
    }
  }
  std::swap(in_conflict_, was_in_conflict_);
  in_conflict_.clear();
}

namespace {

void Lower(std::optional<double>& slot, double value) {
  slot = slot ? std::min(*slot, value) : value;  // a select, not a branch on the values
}

}  // namespace

// The records of vehicle i at this instant (after StepVehicle set its sample):
// the nearest obstacle and vehicle and the pairs in conflict, from two ring
// walks, nearest first, that stop once nothing unseen can lower a minimum or
// be in conflict. The other vehicles' ξ_j are the World's (the values their
// samples get). The bodies have no branch that depends on the distances
// (minima, not comparisons): the walks see a handful of points each, and a
// mispredicted branch costs more than the arithmetic it would skip.
void Simulator::ObserveGrid(std::size_t i, std::vector<std::uint64_t>& conflicts) {
  const std::size_t nv = scenario_.vehicles.size();
  constexpr double kNone = std::numeric_limits<double>::infinity();
  VehicleSample& s = snapshot_.vehicles[i];
  VehicleSummary& sum = per_vehicle_[i];
  const double l = gain_l_[i];
  const double r_s = safety_radius_m_[i];
  const VerticalExtent& safety = safety_extent_[i];
  const Vec2 xi = s.filtered_position;
  const Vec2 p = s.position;
  s.obstacle_clearance_m.reset();
  s.vehicle_clearance_m.reset();
  const guidance::ObstacleSet& plain = world_.plain();
  if (!plain.obstacles.empty()) {
    // One walk, nearest ξ first, for three things: the filtered clearance
    // ‖ξ − ξ_k‖ − r_k (ξ_k is within max |v_k| / l of the indexed p_k), the
    // true clearance ‖p − p_k‖ − r_k (p_k is within ‖ξ − p‖ = ‖v‖/l more of
    // ξ than of p) and the conflicts ‖ξ − ξ_k‖ ≤ r_s + r_k.
    double filtered_clearance = kNone, true_clearance = kNone;
    const double slack = plain.max_speed_mps / l + plain.max_radius_m;
    const double true_slack = (xi - p).norm() + plain.max_radius_m;
    const std::vector<guidance::Obstacle>& obstacles = plain.obstacles;
    plain.grid.ForEachByRing(
        xi,
        [&](std::uint32_t k, const Vec2&) {
          if (!VerticallyOverlap(safety, plain.vertical[k])) return;  // no conflict at any distance
          const guidance::Obstacle& o = obstacles[k];
          const Vec2 xi_k = avoidance::FilteredPosition(o.position, o.velocity, l);
          const double filtered = (xi - xi_k).norm();
          filtered_clearance = std::min(filtered_clearance, filtered - o.radius_m);
          true_clearance = std::min(true_clearance, (p - o.position).norm() - o.radius_m);
          if (filtered <= r_s + o.radius_m) conflicts.push_back(ObstaclePairId(i, k));
        },
        [&](double bound) {
          return bound - slack >= filtered_clearance && bound - slack > r_s &&
                 bound - true_slack >= true_clearance;
        });
    if (filtered_clearance != kNone) {
      s.obstacle_clearance_m = filtered_clearance;
      Lower(sum.min_obstacle_clearance_m, filtered_clearance);
      Lower(sum.min_obstacle_clearance_true_m, true_clearance);
    }
  }
  if (nv < 2) return;
  // Nearest other vehicle by ξ: separation ‖ξ − ξ_j‖ and clearance
  // ‖ξ − ξ_j‖ − r_s,j; and, in the same walk, the pairs in conflict
  // (‖ξ − ξ_j‖ ≤ r_s + r_s,j, each pair once).
  double separation = kNone, clearance = kNone;
  const double conflict_reach = r_s + max_safety_radius_m_;
  world_.vehicle_grid().ForEachByRing(
      xi,
      [&](std::uint32_t j, const Vec2& xi_j) {
        // Itself and those its volume does not meet are infinitely far (a
        // select: which j is i is no pattern a predictor learns).
        const bool counts = (j != i) & VerticallyOverlap(safety, safety_extent_[j]);
        const double r_j = safety_radius_m_[j];
        const double d = counts ? (xi - xi_j).norm() : kNone;
        separation = std::min(separation, d);
        clearance = std::min(clearance, d - r_j);
        if (d <= r_s + r_j && j > i) conflicts.push_back(VehiclePairId(i, j));
      },
      [&](double bound) {
        return bound >= separation && bound - max_safety_radius_m_ >= clearance &&
               bound > conflict_reach;
      });
  if (separation == kNone) return;  // no other vehicle meets it vertically
  Lower(sum.min_vehicle_separation_m, separation);
  s.vehicle_clearance_m = clearance;
}

void Simulator::ObserveBruteForce() {
  const std::size_t nv = scenario_.vehicles.size();
  const std::size_t no = scenario_.obstacles.size();

  for (std::size_t i = 0; i < nv; ++i) {
    const VehicleSpec& spec = scenario_.vehicles[i];
    VehicleSample& s = snapshot_.vehicles[i];
    VehicleSummary& sum = per_vehicle_[i];
    s.obstacle_clearance_m.reset();
    s.vehicle_clearance_m.reset();
    const VerticalExtent safety = spec.safety_extent();
    for (std::size_t k = 0; k < no; ++k) {
      const ObstacleState& o = snapshot_.obstacles[k];
      if (!VerticallyOverlap(safety, o.vertical)) continue;
      const Vec2 xi_k = avoidance::FilteredPosition(o.position, o.velocity, spec.params.gain_l);
      const double filtered = (s.filtered_position - xi_k).norm();
      Lower(s.obstacle_clearance_m, filtered - o.radius_m);
      Lower(sum.min_obstacle_clearance_true_m, (s.position - o.position).norm() - o.radius_m);
      if (filtered <= spec.params.safety_radius_m + o.radius_m) {
        in_conflict_.push_back(ObstaclePairId(i, k));
      }
    }
    if (s.obstacle_clearance_m) Lower(sum.min_obstacle_clearance_m, *s.obstacle_clearance_m);
  }

  // Pairs of vehicles, with plain minima first and optionals set once per
  // vehicle (the pair loop is O(n²) per step).
  constexpr double kNone = std::numeric_limits<double>::infinity();
  separation_scratch_.assign(nv, kNone);
  clearance_scratch_.assign(nv, kNone);
  for (std::size_t i = 0; i < nv; ++i) {
    const Vec2& xi_i = snapshot_.vehicles[i].filtered_position;
    const double r_i = scenario_.vehicles[i].params.safety_radius_m;
    const VerticalExtent safety_i = scenario_.vehicles[i].safety_extent();
    for (std::size_t j = i + 1; j < nv; ++j) {
      if (!VerticallyOverlap(safety_i, scenario_.vehicles[j].safety_extent())) continue;
      const double r_j = scenario_.vehicles[j].params.safety_radius_m;
      const double d = (xi_i - snapshot_.vehicles[j].filtered_position).norm();
      separation_scratch_[i] = std::min(separation_scratch_[i], d);
      separation_scratch_[j] = std::min(separation_scratch_[j], d);
      clearance_scratch_[i] = std::min(clearance_scratch_[i], d - r_j);
      clearance_scratch_[j] = std::min(clearance_scratch_[j], d - r_i);
      if (d <= r_i + r_j) in_conflict_.push_back(VehiclePairId(i, j));
    }
  }
  if (nv > 1) {
    for (std::size_t i = 0; i < nv; ++i) {
      if (separation_scratch_[i] == kNone) continue;  // none meets it vertically
      Lower(per_vehicle_[i].min_vehicle_separation_m, separation_scratch_[i]);
      snapshot_.vehicles[i].vehicle_clearance_m = clearance_scratch_[i];
    }
  }
}

void Simulator::Step() {
  if (done()) return;
  const double h = scenario_.control_period_s;
  for (std::size_t i = 0; i < kinematics_.size(); ++i) {
    per_vehicle_[i].path_length_m += next_step_length_m_[i];
  }
  std::swap(kinematics_, next_kinematics_);
  std::swap(world_vehicles_, next_world_vehicles_);
  // Obstacles aim at this new instant: chase targets are the vehicles' new
  // positions.
  StepObstacles(scenario_.obstacles, h, snapshot_.obstacles,
                [this](std::size_t k) -> std::optional<Vec2> {
                  const int target = chase_target_[k];
                  if (target < 0) return std::nullopt;
                  return kinematics_[static_cast<std::size_t>(target)].position;
                });
  ++step_;
  Advance();
}

Summary Simulator::summary() const {
  Summary out;
  out.scenario = scenario_.name;
  out.duration_s = static_cast<double>(step_) * scenario_.control_period_s;
  out.control_period_s = scenario_.control_period_s;
  out.conflicts = conflicts_;
  out.last_conflict_end_s = last_conflict_end_s_;
  // A conflict still going ends with the run.
  if (!was_in_conflict_.empty()) out.last_conflict_end_s = out.duration_s;
  for (std::size_t i = 0; i < per_vehicle_.size(); ++i) {
    VehicleSummary v = per_vehicle_[i];
    const VehicleSpec& spec = scenario_.vehicles[i];
    v.final_waypoint_distance_m = (kinematics_[i].position - spec.waypoints.back()).norm();
    v.arrived = v.final_waypoint_distance_m <= spec.arrival_tolerance_m;
    if (v.arrived) {
      // The first instant after the last one spent outside the tolerance.
      v.arrival_time_s =
          last_outside_time_[i] < 0.0 ? 0.0 : last_outside_time_[i] + scenario_.control_period_s;
    }
    out.vehicles.push_back(std::move(v));
  }
  return out;
}

Summary Run(const Scenario& scenario, const std::function<void(const Snapshot&)>& on_sample,
            const std::function<void(double)>& on_progress, NeighbourSearch search, int threads) {
  Simulator sim(scenario, search, threads);
  const long every =
      std::max(1L, std::lround(scenario.output_period_s / scenario.control_period_s));
  const long progress_every = std::max(1L, sim.total_steps() / 100);
  if (on_sample) on_sample(sim.snapshot());
  while (!sim.done()) {
    sim.Step();
    if (on_sample && (sim.step_index() % every == 0 || sim.done())) on_sample(sim.snapshot());
    if (on_progress && (sim.step_index() % progress_every == 0 || sim.done())) {
      on_progress(static_cast<double>(sim.step_index()) / static_cast<double>(sim.total_steps()));
    }
  }
  return sim.summary();
}

}  // namespace wellclear::sim
