#pragma once

// What a vehicle's guidance knows at one control instant: the obstacles
// (tracks, truths, a sensor's view) and the other vehicles, propagated to
// the instant and inflated, the combined obstacles for each avoidance radius
// in use (paper §IV-E), and, when many vehicles read the same view, grids
// over them. One World serves every vehicle stepped at that instant, so
// combining is done once per distinct view (r_a and altitude band), not once
// per vehicle.
//
// The vertical axis (docs/design.md): the paper's law is horizontal; an
// obstacle k enters the law of a vehicle at z_i with avoidance half height
// h_a,i iff |z_i − z_k| ≤ h_a,i + h_k (core/vertical.hpp: always when the
// altitude is unknown or a half height unbounded). Another vehicle j counts
// with h_k = h_s,j. Combining groups only the obstacles in a view's set.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <span>
#include <vector>

#include "wellclear/avoidance/combine.hpp"
#include "wellclear/avoidance/functions.hpp"
#include "wellclear/core/point_grid.hpp"
#include "wellclear/core/time.hpp"
#include "wellclear/core/vec2.hpp"
#include "wellclear/core/vertical.hpp"

namespace wellclear::guidance {

/// An obstacle as it is known: its state at `stamp_ns` (the measurement
/// instant, DESIGN.md §2) and the uncertainty of its position.
struct KnownObstacle {
  Vec2 position = Vec2::Zero();  ///< p_k at stamp_ns, m
  Vec2 velocity = Vec2::Zero();  ///< v_k, m/s
  double radius_m = 0.0;         ///< r_k before inflation
  StampNs stamp_ns = 0;
  Mat2 position_covariance = Mat2::Zero();  ///< P_pos, m²; for the κ margin
  /// z_k at stamp_ns and h_k; unknown altitude = everywhere.
  VerticalExtent vertical = VerticalExtent::Everywhere();
  double vertical_speed_mps = 0.0;  ///< m/s up: z_k is propagated with it
};

/// Another vehicle as it is known (a VehicleState).
struct KnownVehicle {
  Vec2 position = Vec2::Zero();  ///< p_j at stamp_ns
  Vec2 velocity = Vec2::Zero();  ///< v_j
  double gain_l = 0.0;           ///< its l_j; ≤ 0 when unknown (then the reader's own l)
  double safety_radius_m = 0.0;  ///< r_s,j: its radius as an obstacle
  StampNs stamp_ns = 0;
  /// z_j at stamp_ns and h_s,j: its safety volume, how it counts as an obstacle.
  VerticalExtent vertical = VerticalExtent::Everywhere();
  double vertical_speed_mps = 0.0;
};

/// How a World turns what is known into the law's obstacles.
struct WorldOptions {
  /// Paper §IV-E: obstacles moving in parallel that are too close to pass
  /// between form one obstacle, for each reader's r_a.
  bool combine_parallel_obstacles = true;
  double combine_velocity_tolerance_mps = avoidance::kDefaultCombineVelocityToleranceMps;
  /// Benchmarks only: false groups by trying every pair (the same groups).
  bool combine_with_grid = true;
  /// Uncertainty margin (DESIGN.md §4): r_k grows by κ · sqrt(λmax(P_pos)); 0 = off.
  double uncertainty_kappa = 0.0;
  /// Latency margin (docs/safety.md): r_k grows by ‖v_k‖ × this, how far
  /// the obstacle moves in the worst case of a latency not compensated; 0 = off.
  double latency_margin_s = 0.0;
  /// FAILSAFE: r_k grows by this much per second of the obstacle's age
  /// (how far it may have strayed from its propagation); 0 = off.
  double radius_growth_mps = 0.0;
  /// Whether the other vehicles are obstacles of the law (they are always
  /// kept, for observers).
  bool vehicles_are_obstacles = true;
  /// Index obstacles and vehicles in grids so that each reader's step looks
  /// only at what is near it: for views that many vehicles read. The law
  /// sees the same active obstacles in the same order either way.
  bool index = false;
};

/// What one reader's law takes from a World: its r_a (the combined
/// groups depend on it) and its avoidance volume's vertical extent (z_i,
/// h_a,i: which obstacles are in its set).
struct ReaderView {
  double avoidance_radius_m = 0.0;
  VerticalExtent avoidance = VerticalExtent::Everywhere();

  bool operator==(const ReaderView&) const = default;
};

/// The readers a World is prepared for: the combined sets and the grids'
/// reach depend on them.
struct Readers {
  std::span<const ReaderView> views;    ///< every distinct view that will step
  double max_avoidance_radius_m = 0.0;  ///< max r_a over the readers (index only)
  double min_gain_l = 0.0;              ///< min l over the readers (index only)
};

/// An obstacle at the instant: propagated and inflated.
using Obstacle = avoidance::MovingObstacle;

/// Another vehicle at the instant.
struct Vehicle {
  Vec2 position = Vec2::Zero();  ///< propagated to the instant
  Vec2 velocity = Vec2::Zero();
  Vec2 filtered_position = Vec2::Zero();  ///< ξ_j = p_j + v_j/l_j (valid when gain_l > 0)
  double gain_l = 0.0;                    ///< ≤ 0: unknown, ξ_j with the reader's l
  double radius_m = 0.0;                  ///< r_s,j
  VerticalExtent vertical;                ///< z_j (propagated), h_s,j
};

/// The obstacles as the law of some readers sees them: as they are, or
/// combined for one r_a; with the bounds a search for the ones near a reader
/// needs (its ξ_k = p_k + v_k/l lies within max |v_k| / l of p_k) and, in a
/// World with index, a grid.
struct ObstacleSet {
  /// The grouping's view (combined sets): its r_a and the band whose
  /// obstacles were grouped (everywhere when no band applies).
  ReaderView view;
  bool combined = false;
  std::vector<Obstacle> obstacles;  ///< one per group, ordered by smallest member
  /// The plain set's z_k, h_k per obstacle (a reader keeps those its band
  /// meets); empty for a combined set, whose members are already its view's.
  std::vector<VerticalExtent> vertical;
  avoidance::CombineWorkspace workspace;  ///< labels/group_size of the grouping when combined
  PointGrid grid;                         ///< over the positions (World with index)
  double max_radius_m = 0.0;              ///< max r_k
  double max_speed_mps = 0.0;             ///< max ‖v_k‖

  /// Members of group g (1 for a set that is not combined).
  [[nodiscard]] int members(std::size_t g) const { return combined ? workspace.group_size[g] : 1; }
};

class World {
 public:
  /// Starts a view of the instant `now_ns`, forgetting the one before
  /// (buffers are kept: a control loop reuses one World).
  void Begin(StampNs now_ns, const WorldOptions& options);
  /// An obstacle, propagated from its stamp to the instant with its velocity
  /// (latency compensation; a stamp after the instant counts as now) and
  /// inflated by the options' margins. Returns its index.
  std::size_t AddObstacle(const KnownObstacle& obstacle);
  /// Another vehicle, propagated the same way. Returns its index.
  std::size_t AddVehicle(const KnownVehicle& vehicle);
  /// Vehicles already at the instant (VehicleAfter of each, ξ_j with its
  /// own l > 0): a simulator forms them beside each vehicle's step, in
  /// parallel, and hands them over in one copy.
  void AddVehicles(std::span<const Vehicle> vehicles);
  /// Forms the combined sets for the readers' views and, with index, the
  /// grids. Call once after the last Add and before any reader steps.
  /// Preconditions (std::invalid_argument): with index, every vehicle's l
  /// is known and the readers' bounds are > 0.
  void Finish(const Readers& readers);

  [[nodiscard]] StampNs now_ns() const { return now_ns_; }
  [[nodiscard]] const WorldOptions& options() const { return options_; }
  /// The obstacles at the instant, uncombined, in the order added.
  [[nodiscard]] std::span<const Obstacle> obstacles() const { return plain_.obstacles; }
  [[nodiscard]] std::span<const Vehicle> vehicles() const { return vehicles_; }
  /// The obstacles as they are (with their grid when indexed).
  [[nodiscard]] const ObstacleSet& plain() const { return plain_; }
  /// The set the law of a reader with this view uses: combined for it, or
  /// the plain one (whose vertical extents the reader filters). Precondition:
  /// the view was among Finish's (when combining).
  [[nodiscard]] const ObstacleSet& ForReader(const ReaderView& view) const {
    return CombinesAny() ? Combined(Normalised(view)) : plain_;
  }
  /// ForReader of a reader without a band (every altitude).
  [[nodiscard]] const ObstacleSet& ForAvoidanceRadius(double avoidance_radius_m) const {
    return ForReader({avoidance_radius_m});
  }
  /// Grid over the vehicles' ξ_j in cells that hold every vehicle a reader
  /// can see (r_a + r_s,j) within the 3 × 3 around it (index only).
  [[nodiscard]] const PointGrid& vehicle_grid() const { return vehicle_grid_; }
  [[nodiscard]] double max_vehicle_radius_m() const { return max_vehicle_radius_m_; }
  /// max ‖v_j‖ over the vehicles (what a grown avoidance area can reach).
  [[nodiscard]] double max_vehicle_speed_mps() const { return max_vehicle_speed_mps_; }

 private:
  /// A combined set's max_radius_m and max_speed_mps (the plain set's are
  /// kept as obstacles are added). The largest speed is the square root of
  /// the largest square: the same value, the rounded square root being
  /// monotonic, and one root in all.
  static void Bound(ObstacleSet& set);
  void Index(ObstacleSet& set, const Readers& readers);
  [[nodiscard]] const ObstacleSet& Combined(const ReaderView& view) const;
  /// The view whose combined set a reader uses: without a band when it has
  /// none or no obstacle is bounded vertically (every obstacle is in its set).
  [[nodiscard]] ReaderView Normalised(const ReaderView& view) const {
    if (!any_bounded_obstacle_ || !view.avoidance.bounded()) return {view.avoidance_radius_m};
    return view;
  }
  [[nodiscard]] bool CombinesAny() const {
    return options_.combine_parallel_obstacles && plain_.obstacles.size() > 1;
  }

  StampNs now_ns_ = 0;
  WorldOptions options_;
  ObstacleSet plain_;
  std::vector<ObstacleSet> combined_;  // one per distinct r_a; only the first combined_used_
  std::size_t combined_used_ = 0;
  std::vector<Vehicle> vehicles_;
  PointGrid vehicle_grid_;
  double max_vehicle_radius_m_ = 0.0;
  double max_vehicle_speed_mps_ = 0.0;
  bool any_bounded_obstacle_ = false;
  double plain_max_radius_m_ = 0.0, plain_max_speed_sq_ = 0.0;  // of the obstacles added
  std::vector<Vec2> points_;                                    // scratch for the grids
  std::vector<Obstacle> in_band_;  // scratch: a band's obstacles, for combining
};

/// λmax of a symmetric 2×2 covariance (its largest variance), ≥ 0.
double LargestEigenvalue(const Mat2& covariance);

/// Seconds from a measurement's stamp to `now_ns` (0 for one from now or later).
inline double AgeSeconds(StampNs stamp_ns, StampNs now_ns) {
  return stamp_ns >= now_ns ? 0.0 : NsToSeconds(now_ns - stamp_ns);
}

/// Latency compensation (DESIGN.md §4): where something measured at
/// `position` moving at `velocity` is `age_s` later.
inline Vec2 PropagatedPosition(const Vec2& position, const Vec2& velocity, double age_s) {
  return age_s > 0.0 ? Vec2(position + velocity * age_s) : position;
}

// Inline: the simulator adds every vehicle and obstacle at every step.
inline std::size_t World::AddObstacle(const KnownObstacle& o) {
  const double age_s = AgeSeconds(o.stamp_ns, now_ns_);
  Obstacle out{PropagatedPosition(o.position, o.velocity, age_s), o.velocity, o.radius_m};
  if (options_.uncertainty_kappa > 0.0) {
    out.radius_m +=
        options_.uncertainty_kappa * std::sqrt(LargestEigenvalue(o.position_covariance));
  }
  if (options_.latency_margin_s > 0.0) {
    out.radius_m += options_.latency_margin_s * o.velocity.norm();
  }
  if (options_.radius_growth_mps > 0.0) out.radius_m += options_.radius_growth_mps * age_s;
  plain_.obstacles.push_back(out);
  plain_max_radius_m_ = std::max(plain_max_radius_m_, out.radius_m);
  plain_max_speed_sq_ = std::max(plain_max_speed_sq_, out.velocity.squaredNorm());
  VerticalExtent vertical = o.vertical;
  if (vertical.bounded()) {
    vertical.altitude_m += o.vertical_speed_mps * age_s;
    any_bounded_obstacle_ = true;
  }
  plain_.vertical.push_back(vertical);
  return plain_.obstacles.size() - 1;
}

/// A known vehicle `age_s` after its stamp, as a World holds it: position
/// and altitude propagated, ξ_j with its own l (when known).
inline Vehicle VehicleAfter(const KnownVehicle& v, double age_s) {
  Vehicle out;
  out.position = PropagatedPosition(v.position, v.velocity, age_s);
  out.velocity = v.velocity;
  out.gain_l = v.gain_l;
  out.radius_m = v.safety_radius_m;
  out.vertical = v.vertical;
  out.vertical.altitude_m += v.vertical_speed_mps * age_s;
  // Another vehicle sits at ξ_j = p_j + v_j/l_j with its own l (DESIGN.md §4).
  if (v.gain_l > 0.0) {
    out.filtered_position = avoidance::FilteredPosition(out.position, out.velocity, v.gain_l);
  }
  return out;
}

inline std::size_t World::AddVehicle(const KnownVehicle& v) {
  const Vehicle out = VehicleAfter(v, AgeSeconds(v.stamp_ns, now_ns_));
  max_vehicle_radius_m_ = std::max(max_vehicle_radius_m_, out.radius_m);
  max_vehicle_speed_mps_ = std::max(max_vehicle_speed_mps_, out.velocity.norm());
  vehicles_.push_back(out);
  return vehicles_.size() - 1;
}

inline void World::AddVehicles(std::span<const Vehicle> vehicles) {
  vehicles_.insert(vehicles_.end(), vehicles.begin(), vehicles.end());
  // The largest speed as the square root of the largest square: the same
  // value (the rounded square root is monotonic), one root in all.
  double speed_sq = 0.0;
  for (const Vehicle& v : vehicles) {
    max_vehicle_radius_m_ = std::max(max_vehicle_radius_m_, v.radius_m);
    speed_sq = std::max(speed_sq, v.velocity.squaredNorm());
  }
  max_vehicle_speed_mps_ = std::max(max_vehicle_speed_mps_, std::sqrt(speed_sq));
}

}  // namespace wellclear::guidance
