#pragma once

// The offline, deterministic scenario runner: every vehicle runs the same law
// the live agents run (libs/avoidance) on the paper's model, with the command
// held over each control period (exact discretisation, DESIGN.md §4).

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "wellclear/avoidance/combine.hpp"
#include "wellclear/avoidance/law.hpp"
#include "wellclear/avoidance/vehicle_model.hpp"
#include "wellclear/core/messages.hpp"
#include "wellclear/core/worker_pool.hpp"
#include "wellclear/guidance/step.hpp"
#include "wellclear/guidance/world.hpp"
#include "wellclear/sim/obstacle_motion.hpp"
#include "wellclear/sim/scenario.hpp"

namespace wellclear::sim {

struct VehicleSample {
  Vec2 position = Vec2::Zero();
  Vec2 velocity = Vec2::Zero();
  Vec2 filtered_position = Vec2::Zero();  ///< ξ = p + v/l
  Vec2 command = Vec2::Zero();            ///< v_c held over the period that starts here
  int waypoint_index = 0;
  VehicleMode mode = VehicleMode::kEnRoute;  ///< EN_ROUTE, AVOIDING or ARRIVED
  double waypoint_distance_m = 0.0;          ///< ‖ξ − p_wp‖, current waypoint
  /// min over real obstacles of ‖ξ − ξ_k‖ − r_k (ξ_k with this vehicle's l)
  /// whose volumes meet its safety volume vertically (|z − z_k| ≤ h_s + h_k);
  /// empty when there is none.
  std::optional<double> obstacle_clearance_m;
  /// min over other vehicles of ‖ξ − ξ_j‖ − r_s,j, the same way; empty when
  /// there is none.
  std::optional<double> vehicle_clearance_m;
};

/// A combined obstacle (paper §IV-E) as the vehicles' laws saw it.
struct CombinedGroup {
  double avoidance_radius_m = 0.0;     ///< the r_a it was formed for (and a band, in 3D)
  avoidance::MovingObstacle obstacle;  ///< the enclosing circle, moving with the mean velocity
  int members = 0;                     ///< obstacles in the group, ≥ 2
};

/// The whole state at one instant.
struct Snapshot {
  double time_s = 0.0;
  std::vector<VehicleSample> vehicles;   ///< in scenario order
  std::vector<ObstacleState> obstacles;  ///< in scenario order
  /// Groups of two or more obstacles, for each distinct r_a in the order the
  /// vehicles first have it (empty when obstacles are not combined).
  std::vector<CombinedGroup> combined;
};

struct VehicleSummary {
  std::string id;
  std::optional<double> altitude_m;  ///< the layer it held, when the scenario sets altitudes
  bool arrived = false;
  std::optional<double> arrival_time_s;
  double final_waypoint_distance_m = 0.0;
  std::optional<double> min_obstacle_clearance_m;
  std::optional<double> min_obstacle_clearance_true_m;
  std::optional<double> min_vehicle_separation_m;
  double path_length_m = 0.0;
};

/// The figures of the summary JSON (issue «Offline simulator»).
struct Summary {
  std::string scenario;
  double duration_s = 0.0;
  double control_period_s = 0.0;
  std::vector<VehicleSummary> vehicles;
  int conflicts = 0;
  std::optional<double> last_conflict_end_s;
};

/// How the Simulator finds the vehicles and obstacles near a vehicle: a
/// uniform grid (a step costs O(n) at bounded density) or every pair (O(n²),
/// the benchmarks' baseline). Both give the same snapshots and summary, bit
/// for bit: the law sees the same active obstacles in the same order, and
/// clearances are exact minima found nearest first.
enum class NeighbourSearch { kGrid, kBruteForce };

/// Steps a scenario. The caller owns the clock: each Step() advances one
/// control period. Preconditions (std::invalid_argument): CheckScenario has
/// no errors.
///
/// `threads` > 1 steps the vehicles in that many parts at once (a
/// WorkerPool started with the Simulator): every vehicle's command and
/// records depend only on the World of the instant, so the snapshots and the
/// summary are the same, bit for bit, on any number of threads.
class Simulator {
 public:
  explicit Simulator(Scenario scenario, NeighbourSearch search = NeighbourSearch::kGrid,
                     int threads = 1);

  /// The state at the current instant, including the commands that Step()
  /// will hold over the next period.
  [[nodiscard]] const Snapshot& snapshot() const { return snapshot_; }
  [[nodiscard]] const Scenario& scenario() const { return scenario_; }
  [[nodiscard]] long step_index() const { return step_; }
  [[nodiscard]] long total_steps() const { return total_steps_; }
  [[nodiscard]] bool done() const { return step_ >= total_steps_; }

  /// Advances vehicles and obstacles by one control period.
  void Step();

  /// Summary of everything from t = 0 up to the current instant.
  [[nodiscard]] Summary summary() const;

 private:
  // One instant: the World, then each vehicle's command, next state and
  // (grid search) records, in parallel parts; then the conflicts.
  void Advance();
  void BuildWorld();
  void StepVehicle(std::size_t i, guidance::Guidance& guidance);
  [[nodiscard]] guidance::Vehicle WorldVehicle(std::size_t i,
                                               const avoidance::Kinematics& state) const;
  void ObserveGrid(std::size_t i, std::vector<std::uint64_t>& conflicts);
  void ObserveBruteForce();
  void UpdateConflicts(double t);
  [[nodiscard]] std::uint64_t VehiclePairId(std::size_t i, std::size_t j) const;
  [[nodiscard]] std::uint64_t ObstaclePairId(std::size_t i, std::size_t k) const;

  Scenario scenario_;
  NeighbourSearch search_;
  long step_ = 0;
  long total_steps_ = 0;
  std::vector<avoidance::Kinematics> kinematics_;
  // The state one period on under this instant's command, and how far that
  // is: what Step() makes current.
  std::vector<avoidance::Kinematics> next_kinematics_;
  std::vector<double> next_step_length_m_;
  // Each vehicle as the World of this instant and of the next one has it
  // (formed in the parallel pass, handed to World::AddVehicles).
  std::vector<guidance::Vehicle> world_vehicles_;
  std::vector<guidance::Vehicle> next_world_vehicles_;
  std::vector<avoidance::ExactStep> exact_step_;  // per vehicle: its l and the period
  // Per vehicle, what the records read of every vehicle, packed.
  std::vector<VerticalExtent> safety_extent_;
  std::vector<double> safety_radius_m_;
  std::vector<double> gain_l_;
  std::vector<int> waypoint_index_;
  std::vector<int> chase_target_;  // per obstacle, vehicle index or −1
  Snapshot snapshot_;
  std::vector<VehicleSummary> per_vehicle_;
  std::vector<double> last_outside_time_;  // −1: never outside tolerance
  // Pairs in conflict at this instant and at the one before, as sorted ids.
  std::vector<std::uint64_t> in_conflict_;
  std::vector<std::uint64_t> was_in_conflict_;
  int conflicts_ = 0;
  std::optional<double> last_conflict_end_s_;
  // The guidance of every vehicle at this instant: one World read by all.
  guidance::World world_;
  // What one part of a step writes: its Guidance's buffers and the pairs it
  // found in conflict, each part on cache lines of its own (parts side by
  // side on one line made every vehicle's step a line taken from the other
  // core: the second thread gained nothing in some runs).
  struct alignas(64) Part {
    guidance::Guidance guidance;
    std::vector<std::uint64_t> conflicts;
  };
  std::vector<Part> parts_;
  std::unique_ptr<WorkerPool> pool_;
  std::vector<guidance::ReaderView> views_;  // distinct (r_a, band), in scenario order
  std::vector<const guidance::ObstacleSet*> listed_sets_;  // scratch of BuildWorld
  std::vector<double> separation_scratch_;
  std::vector<double> clearance_scratch_;
  double max_safety_radius_m_ = 0.0;
  double max_avoidance_radius_m_ = 0.0;
  double min_gain_l_ = 0.0;
};

/// Runs a scenario to its end. `on_sample` (optional) sees a Snapshot every
/// output period, starting at t = 0 and ending with the final instant;
/// `on_progress` (optional) is told the fraction done about 100 times.
Summary Run(const Scenario& scenario, const std::function<void(const Snapshot&)>& on_sample = {},
            const std::function<void(double)>& on_progress = {},
            NeighbourSearch search = NeighbourSearch::kGrid, int threads = 1);

}  // namespace wellclear::sim
