#include "wellclear/sim/simulator.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>

#include "wellclear/avoidance/functions.hpp"

namespace wellclear::sim {

Simulator::Simulator(Scenario scenario) : scenario_(std::move(scenario)) {
  for (const Finding& f : CheckScenario(scenario_)) {
    if (f.severity == Finding::Severity::kError) {
      throw std::invalid_argument("Simulator: invalid scenario: " + f.message);
    }
  }
  total_steps_ = std::lround(scenario_.duration_s / scenario_.control_period_s);
  const std::size_t nv = scenario_.vehicles.size();
  const std::size_t no = scenario_.obstacles.size();

  std::vector<Vec2> positions;
  for (const VehicleSpec& v : scenario_.vehicles) {
    kinematics_.push_back({v.position, v.velocity});
    positions.push_back(v.position);
    VehicleSummary summary;
    summary.id = v.id;
    per_vehicle_.push_back(std::move(summary));
  }
  waypoint_index_.assign(nv, 0);
  last_outside_time_.assign(nv, -1.0);
  outside_now_.assign(nv, false);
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
  pairs_.resize(nv * no + nv * (nv - (nv > 0 ? 1 : 0)) / 2);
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

  // Combined obstacles depend only on the grouping vehicle's r_a: compute
  // them once per distinct r_a at this instant.
  std::vector<std::pair<double, std::vector<avoidance::CombinedObstacle>>> combined;
  if (scenario_.combine_parallel_obstacles && !obstacles.empty()) {
    moving_.clear();
    for (const ObstacleState& o : obstacles)
      moving_.push_back({o.position, o.velocity, o.radius_m});
  }

  for (std::size_t i = 0; i < nv; ++i) {
    const VehicleSpec& spec = scenario_.vehicles[i];
    VehicleSample& s = snapshot_.vehicles[i];
    const double l = spec.params.gain_l;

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

    // Filled by index into a buffer sized once: push_back per obstacle was a
    // fifth of the run time (perf, paper_super_conflict).
    const std::vector<avoidance::CombinedObstacle>* groups = nullptr;
    if (scenario_.combine_parallel_obstacles && !obstacles.empty()) {
      const double r_a = spec.params.avoidance_radius_m;
      for (auto& [radius, g] : combined) {
        if (radius == r_a) groups = &g;
      }
      if (groups == nullptr) {
        combined.emplace_back(r_a, avoidance::CombineParallelObstacles(
                                       moving_, {r_a, scenario_.combine_velocity_tolerance_mps}));
        groups = &combined.back().second;
      }
    }
    const std::size_t n_obstacles = groups != nullptr ? groups->size() : obstacles.size();
    const std::size_t n_vehicles = scenario_.vehicles_avoid_each_other ? nv - 1 : 0;
    law_obstacles_.resize(n_obstacles + n_vehicles);
    avoidance::FilteredObstacle* slot = law_obstacles_.data();
    if (groups != nullptr) {
      for (const avoidance::CombinedObstacle& g : *groups) {
        *slot++ = {avoidance::FilteredPosition(g.obstacle.position, g.obstacle.velocity, l),
                   g.obstacle.radius_m};
      }
    } else {
      for (const ObstacleState& o : obstacles) {
        *slot++ = {avoidance::FilteredPosition(o.position, o.velocity, l), o.radius_m};
      }
    }
    if (n_vehicles > 0) {
      for (std::size_t j = 0; j < nv; ++j) {
        if (j == i) continue;
        *slot++ = {snapshot_.vehicles[j].filtered_position,
                   scenario_.vehicles[j].params.safety_radius_m};
      }
    }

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

void Simulator::Observe() {
  const double t = static_cast<double>(step_) * scenario_.control_period_s;
  snapshot_.time_s = t;
  const std::size_t nv = scenario_.vehicles.size();
  const std::size_t no = scenario_.obstacles.size();

  auto update_pair = [&](std::size_t pair, bool in_conflict) {
    PairState& p = pairs_[pair];
    if (in_conflict && !p.in_conflict) ++conflicts_;
    if (!in_conflict && p.in_conflict) last_conflict_end_s_ = t;
    p.in_conflict = in_conflict;
  };
  auto lower = [](std::optional<double>& slot, double value) {
    if (!slot || value < *slot) slot = value;
  };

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
      lower(s.obstacle_clearance_m, filtered - o.radius_m);
      lower(sum.min_obstacle_clearance_true_m, (s.position - o.position).norm() - o.radius_m);
      update_pair(i * no + k, filtered <= spec.params.safety_radius_m + o.radius_m);
    }
    if (s.obstacle_clearance_m) lower(sum.min_obstacle_clearance_m, *s.obstacle_clearance_m);

    const Vec2& last = spec.waypoints.back();
    if ((s.position - last).norm() > spec.arrival_tolerance_m) last_outside_time_[i] = t;
  }

  // Pairs of vehicles, with plain minima first and optionals set once per
  // vehicle (the pair loop is O(n²) per step).
  constexpr double kNone = std::numeric_limits<double>::infinity();
  separation_scratch_.assign(nv, kNone);
  clearance_scratch_.assign(nv, kNone);
  std::size_t pair = nv * no;
  for (std::size_t i = 0; i < nv; ++i) {
    const Vec2& xi_i = snapshot_.vehicles[i].filtered_position;
    const double r_i = scenario_.vehicles[i].params.safety_radius_m;
    for (std::size_t j = i + 1; j < nv; ++j, ++pair) {
      const double r_j = scenario_.vehicles[j].params.safety_radius_m;
      const double d = (xi_i - snapshot_.vehicles[j].filtered_position).norm();
      separation_scratch_[i] = std::min(separation_scratch_[i], d);
      separation_scratch_[j] = std::min(separation_scratch_[j], d);
      clearance_scratch_[i] = std::min(clearance_scratch_[i], d - r_j);
      clearance_scratch_[j] = std::min(clearance_scratch_[j], d - r_i);
      update_pair(pair, d <= r_i + r_j);
    }
  }
  if (nv > 1) {
    for (std::size_t i = 0; i < nv; ++i) {
      lower(per_vehicle_[i].min_vehicle_separation_m, separation_scratch_[i]);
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
  for (std::size_t k = 0; k < snapshot_.obstacles.size(); ++k) {
    AdvanceObstacle(scenario_.obstacles[k], h, snapshot_.obstacles[k]);
  }
  ++step_;
  // Aim obstacles at this new instant: chase targets are the vehicles' new
  // positions.
  for (std::size_t k = 0; k < snapshot_.obstacles.size(); ++k) {
    const int target = chase_target_[k];
    const Vec2 target_position = target >= 0
                                     ? kinematics_[static_cast<std::size_t>(target)].position
                                     : snapshot_.obstacles[k].position;
    AimObstacle(scenario_.obstacles[k], target_position, snapshot_.obstacles[k]);
  }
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
  for (const PairState& p : pairs_) {
    if (p.in_conflict) out.last_conflict_end_s = out.duration_s;  // still going: ends with the run
  }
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
            const std::function<void(double)>& on_progress) {
  Simulator sim(scenario);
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
