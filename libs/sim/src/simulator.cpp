#include "wellclear/sim/simulator.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>

#include "wellclear/avoidance/functions.hpp"

namespace wellclear::sim {

Simulator::Simulator(Scenario scenario, NeighbourSearch search)
    : scenario_(std::move(scenario)), search_(search) {
  for (const Finding& f : CheckScenario(scenario_)) {
    if (f.severity == Finding::Severity::kError) {
      throw std::invalid_argument("Simulator: invalid scenario: " + f.message);
    }
  }
  total_steps_ = std::lround(scenario_.duration_s / scenario_.control_period_s);
  const std::size_t nv = scenario_.vehicles.size();

  std::vector<Vec2> positions;
  min_gain_l_ = std::numeric_limits<double>::infinity();
  for (const VehicleSpec& v : scenario_.vehicles) {
    max_safety_radius_m_ = std::max(max_safety_radius_m_, v.params.safety_radius_m);
    max_avoidance_radius_m_ = std::max(max_avoidance_radius_m_, v.params.avoidance_radius_m);
    min_gain_l_ = std::min(min_gain_l_, v.params.gain_l);
    kinematics_.push_back({v.position, v.velocity});
    positions.push_back(v.position);
    VehicleSummary summary;
    summary.id = v.id;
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
  ComputeCommands();
  Observe();
}

void Simulator::ComputeCommands() {
  const std::size_t nv = scenario_.vehicles.size();
  const auto& obstacles = snapshot_.obstacles;

  // Filtered positions of every vehicle at this instant, each with its own l.
  for (std::size_t i = 0; i < nv; ++i) {
    const VehicleSpec& spec = scenario_.vehicles[i];
    VehicleSample& s = snapshot_.vehicles[i];
    s.position = kinematics_[i].position;
    s.velocity = kinematics_[i].velocity;
    s.filtered_position = avoidance::FilteredPosition(s.position, s.velocity, spec.params.gain_l);
  }
  const bool grid = search_ == NeighbourSearch::kGrid;
  if (grid) {
    // Vehicles by ξ, in cells that hold every other vehicle a law can see
    // (r_a + r_s,j) within the 3 × 3 around it.
    grid_points_.clear();
    for (const VehicleSample& v : snapshot_.vehicles) grid_points_.push_back(v.filtered_position);
    vehicle_grid_.Build(grid_points_, max_avoidance_radius_m_ + max_safety_radius_m_);
  }
  plain_.obstacles.clear();
  for (const ObstacleState& o : obstacles)
    plain_.obstacles.push_back({o.position, o.velocity, o.radius_m});
  if (grid) plain_.Index(max_avoidance_radius_m_, min_gain_l_, grid_points_);
  // Combined obstacles depend only on the grouping vehicle's r_a: formed
  // (and indexed) once per distinct r_a at this instant.
  combined_sets_used_ = 0;
  auto combined_for = [&](double r_a) -> const ObstacleSet& {
    for (std::size_t k = 0; k < combined_sets_used_; ++k) {
      if (combined_sets_[k].avoidance_radius_m == r_a) return combined_sets_[k];
    }
    if (combined_sets_used_ == combined_sets_.size()) combined_sets_.emplace_back();
    ObstacleSet& set = combined_sets_[combined_sets_used_++];
    set.avoidance_radius_m = r_a;
    avoidance::CombineParallelObstacles(plain_.obstacles,
                                        {r_a, scenario_.combine_velocity_tolerance_mps},
                                        combine_workspace_, set.obstacles);
    if (grid) set.Index(max_avoidance_radius_m_, min_gain_l_, grid_points_);
    return set;
  };
  const bool combine = scenario_.combine_parallel_obstacles && !obstacles.empty();

  for (std::size_t i = 0; i < nv; ++i) {
    const VehicleSpec& spec = scenario_.vehicles[i];
    VehicleSample& s = snapshot_.vehicles[i];

    // Move on to the next waypoint once ξ is within tolerance of this one.
    int& wp_index = waypoint_index_[i];
    if (wp_index + 1 < static_cast<int>(spec.waypoints.size()) &&
        (s.filtered_position - spec.waypoints[static_cast<std::size_t>(wp_index)]).norm() <=
            spec.arrival_tolerance_m) {
      ++wp_index;
    }
    const Vec2& waypoint = spec.waypoints[static_cast<std::size_t>(wp_index)];
    s.waypoint_index = wp_index;
    s.waypoint_distance_m = (s.filtered_position - waypoint).norm();

    FillLawObstacles(i, combine ? combined_for(spec.params.avoidance_radius_m) : plain_);
    avoidance::ComputeCommand(s.filtered_position, waypoint, law_obstacles_, spec.params, spec.law,
                              command_);
    s.command = command_.command;
    const bool at_last = wp_index + 1 == static_cast<int>(spec.waypoints.size());
    if (command_.active_count > 0) {
      s.mode = VehicleMode::kAvoiding;
    } else if (at_last && (s.position - waypoint).norm() <= spec.arrival_tolerance_m) {
      s.mode = VehicleMode::kArrived;
    } else {
      s.mode = VehicleMode::kEnRoute;
    }
  }
}

void Simulator::ObstacleSet::Index(double max_avoidance_radius_m, double min_gain_l,
                                   std::vector<Vec2>& scratch) {
  scratch.clear();
  max_radius_m = 0.0;
  max_speed_mps = 0.0;
  for (const avoidance::MovingObstacle& o : obstacles) {
    scratch.push_back(o.position);
    max_radius_m = std::max(max_radius_m, o.radius_m);
    max_speed_mps = std::max(max_speed_mps, o.velocity.norm());
  }
  grid.Build(scratch, max_avoidance_radius_m + max_radius_m + max_speed_mps / min_gain_l);
}

// The law's obstacles for vehicle i: the obstacles of `set` (as they are or
// combined), then the other vehicles, each in scenario order. The grid leaves
// out only what is beyond the avoidance area (inactive: the law adds nothing
// for it), so the command is the same.
void Simulator::FillLawObstacles(std::size_t i, const ObstacleSet& set) {
  const std::size_t nv = scenario_.vehicles.size();
  const VehicleSpec& spec = scenario_.vehicles[i];
  const Vec2& xi = snapshot_.vehicles[i].filtered_position;
  const double l = spec.params.gain_l;
  law_obstacles_.clear();
  // Calls visit(k) for k in 0..count in ascending order: every k (brute
  // force), or those the grid finds within `radius_m` of ξ.
  auto for_each_in_order = [&](const PointGrid& grid, std::size_t count, double radius_m,
                               auto&& visit) {
    if (search_ == NeighbourSearch::kBruteForce) {
      for (std::size_t k = 0; k < count; ++k) visit(k);
      return;
    }
    candidates_.clear();
    grid.ForEachCandidate(xi, radius_m, [&](std::uint32_t k) { candidates_.push_back(k); });
    std::sort(candidates_.begin(), candidates_.end());
    for (const std::uint32_t k : candidates_) visit(k);
  };
  for_each_in_order(set.grid, set.obstacles.size(),
                    spec.params.avoidance_radius_m + set.max_radius_m + set.max_speed_mps / l,
                    [&](std::size_t k) {
                      const avoidance::MovingObstacle& o = set.obstacles[k];
                      law_obstacles_.push_back(
                          {avoidance::FilteredPosition(o.position, o.velocity, l), o.radius_m});
                    });
  if (!scenario_.vehicles_avoid_each_other) return;
  for_each_in_order(vehicle_grid_, nv, spec.params.avoidance_radius_m + max_safety_radius_m_,
                    [&](std::size_t j) {
                      if (j == i) return;
                      law_obstacles_.push_back({snapshot_.vehicles[j].filtered_position,
                                                scenario_.vehicles[j].params.safety_radius_m});
                    });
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
  for (const std::uint64_t id : in_conflict_) {
    if (!std::binary_search(was_in_conflict_.begin(), was_in_conflict_.end(), id)) ++conflicts_;
  }
  for (const std::uint64_t id : was_in_conflict_) {
    if (!std::binary_search(in_conflict_.begin(), in_conflict_.end(), id)) {
      last_conflict_end_s_ = t;
    }
  }
  std::swap(in_conflict_, was_in_conflict_);
  in_conflict_.clear();
}

void Simulator::Observe() {
  const double t = static_cast<double>(step_) * scenario_.control_period_s;
  snapshot_.time_s = t;
  if (search_ == NeighbourSearch::kGrid) {
    ObserveGrid();
  } else {
    ObserveBruteForce();
  }
  UpdateConflicts(t);
  for (std::size_t i = 0; i < scenario_.vehicles.size(); ++i) {
    const VehicleSpec& spec = scenario_.vehicles[i];
    if ((snapshot_.vehicles[i].position - spec.waypoints.back()).norm() >
        spec.arrival_tolerance_m) {
      last_outside_time_[i] = t;
    }
  }
}

namespace {

void Lower(std::optional<double>& slot, double value) {
  if (!slot || value < *slot) slot = value;
}

}  // namespace

void Simulator::ObserveGrid() {
  const std::size_t nv = scenario_.vehicles.size();
  const std::size_t no = scenario_.obstacles.size();
  constexpr double kNone = std::numeric_limits<double>::infinity();
  const auto& obstacles = snapshot_.obstacles;
  for (std::size_t i = 0; i < nv; ++i) {
    const VehicleSpec& spec = scenario_.vehicles[i];
    VehicleSample& s = snapshot_.vehicles[i];
    VehicleSummary& sum = per_vehicle_[i];
    const double l = spec.params.gain_l;
    const double r_s = spec.params.safety_radius_m;
    s.obstacle_clearance_m.reset();
    s.vehicle_clearance_m.reset();
    if (no > 0) {
      // One walk, nearest ξ first, for three things: the filtered clearance
      // ‖ξ − ξ_k‖ − r_k (ξ_k is within max |v_k| / l of the indexed p_k),
      // the true clearance ‖p − p_k‖ − r_k (p_k is within ‖ξ − p‖ = ‖v‖/l
      // more of ξ than of p) and the conflicts ‖ξ − ξ_k‖ ≤ r_s + r_k. It
      // stops once nothing unseen can lower either minimum or be in conflict.
      double filtered_clearance = kNone, true_clearance = kNone;
      const double slack = plain_.max_speed_mps / l + plain_.max_radius_m;
      const double true_slack = (s.filtered_position - s.position).norm() + plain_.max_radius_m;
      plain_.grid.ForEachByRing(
          s.filtered_position,
          [&](std::uint32_t k) {
            const ObstacleState& o = obstacles[k];
            const Vec2 xi_k = avoidance::FilteredPosition(o.position, o.velocity, l);
            const double filtered = (s.filtered_position - xi_k).norm();
            filtered_clearance = std::min(filtered_clearance, filtered - o.radius_m);
            true_clearance =
                std::min(true_clearance, (s.position - o.position).norm() - o.radius_m);
            if (filtered <= r_s + o.radius_m) in_conflict_.push_back(ObstaclePairId(i, k));
          },
          [&](double bound) {
            return bound - slack >= filtered_clearance && bound - slack > r_s &&
                   bound - true_slack >= true_clearance;
          });
      s.obstacle_clearance_m = filtered_clearance;
      Lower(sum.min_obstacle_clearance_m, filtered_clearance);
      Lower(sum.min_obstacle_clearance_true_m, true_clearance);
    }
    if (nv < 2) continue;
    // Nearest other vehicle by ξ: separation ‖ξ − ξ_j‖ and clearance
    // ‖ξ − ξ_j‖ − r_s,j; and, in the same walk, the pairs in conflict
    // (‖ξ − ξ_j‖ ≤ r_s + r_s,j, each pair once).
    double separation = kNone, clearance = kNone;
    vehicle_grid_.ForEachByRing(
        s.filtered_position,
        [&](std::uint32_t j) {
          if (j == i) return;
          const double r_j = scenario_.vehicles[j].params.safety_radius_m;
          const double d = (s.filtered_position - snapshot_.vehicles[j].filtered_position).norm();
          separation = std::min(separation, d);
          clearance = std::min(clearance, d - r_j);
          if (j > i && d <= r_s + r_j) in_conflict_.push_back(VehiclePairId(i, j));
        },
        [&](double bound) {
          return bound >= separation && bound - max_safety_radius_m_ >= clearance &&
                 bound > r_s + max_safety_radius_m_;
        });
    Lower(sum.min_vehicle_separation_m, separation);
    s.vehicle_clearance_m = clearance;
  }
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
    for (std::size_t k = 0; k < no; ++k) {
      const ObstacleState& o = snapshot_.obstacles[k];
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
    for (std::size_t j = i + 1; j < nv; ++j) {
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
      Lower(per_vehicle_[i].min_vehicle_separation_m, separation_scratch_[i]);
      snapshot_.vehicles[i].vehicle_clearance_m = clearance_scratch_[i];
    }
  }
}

void Simulator::Step() {
  if (done()) return;
  const double h = scenario_.control_period_s;
  for (std::size_t i = 0; i < kinematics_.size(); ++i) {
    const avoidance::Kinematics next = avoidance::StepExact(
        kinematics_[i], snapshot_.vehicles[i].command, scenario_.vehicles[i].params.gain_l, h);
    per_vehicle_[i].path_length_m += (next.position - kinematics_[i].position).norm();
    kinematics_[i] = next;
  }
  // Obstacles aim at this new instant: chase targets are the vehicles' new
  // positions.
  StepObstacles(scenario_.obstacles, h, snapshot_.obstacles,
                [this](std::size_t k) -> std::optional<Vec2> {
                  const int target = chase_target_[k];
                  if (target < 0) return std::nullopt;
                  return kinematics_[static_cast<std::size_t>(target)].position;
                });
  ++step_;
  ComputeCommands();
  Observe();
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
            const std::function<void(double)>& on_progress, NeighbourSearch search) {
  Simulator sim(scenario, search);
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
