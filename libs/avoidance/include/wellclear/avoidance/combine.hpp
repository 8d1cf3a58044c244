#pragma once

// Combined obstacles (paper §IV-E(1), DESIGN.md §4 "beyond the paper"):
// obstacles that move in parallel and are too close for the law to pass
// between them one at a time become one obstacle.

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "wellclear/core/point_grid.hpp"
#include "wellclear/core/vec2.hpp"

namespace wellclear::avoidance {

/// A circle in the plane: centre (m) and radius (m).
struct Circle {
  Vec2 centre = Vec2::Zero();
  double radius_m = 0.0;
};

/// The smallest circle that encloses every given circle (exact, not a
/// bounding box): a randomised incremental construction (Welzl's scheme
/// applied to circles), deterministic for a given input. An empty input
/// gives a zero circle at the origin.
Circle SmallestEnclosingCircle(std::span<const Circle> circles);

/// An obstacle with its true (unfiltered) motion.
struct MovingObstacle {
  Vec2 position = Vec2::Zero();  ///< centre p_k, m
  Vec2 velocity = Vec2::Zero();  ///< v_k, m/s
  double radius_m = 0.0;         ///< r_k
};

/// One group of obstacles and the single obstacle that stands for it.
struct CombinedObstacle {
  MovingObstacle obstacle;   ///< enclosing circle, moving with the members' mean velocity
  std::vector<int> members;  ///< indices into the input, ascending
};

/// The one default of "parallel" (DESIGN.md §4): ‖v_i − v_j‖ ≤ 0.5 m/s. The
/// scenario and agent configuration fields of the same name default to it.
inline constexpr double kDefaultCombineVelocityToleranceMps = 0.5;

struct CombineParams {
  double avoidance_radius_m = 0.0;  ///< r_a of the vehicle doing the grouping
  double velocity_tolerance_mps =
      kDefaultCombineVelocityToleranceMps;  ///< "parallel": ‖v_i − v_j‖ ≤ this
  /// Find the pairs with the grid (the same groups as trying every pair,
  /// which `false` does: the baseline of benchmarks).
  bool use_grid = true;
};

/// Groups obstacles transitively: i and j are linked when ‖v_i − v_j‖ ≤ the
/// tolerance and ‖p_i − p_j‖ < 2 r_a + r_i + r_j (the negation of the paper's
/// separation condition, eq. 38). Each group becomes the smallest circle
/// enclosing its members' circles, moving with their mean velocity; a group
/// of one is the obstacle itself. Groups come out ordered by their smallest
/// member index. Pairs are found with uniform grids (wellclear::PointGrid):
/// one over the positions (cells at least 2 r_a + 2 max r_k wide) and one over
/// the velocities (cells of the tolerance), a linked pair being near in both;
/// the pairs of the grid with fewer to try are tried (traffic of many
/// headings: the velocities; a flock or obstacles at rest: the positions),
/// so the cost grows with local density rather than n².
std::vector<CombinedObstacle> CombineParallelObstacles(std::span<const MovingObstacle> obstacles,
                                                       const CombineParams& params);

/// Buffers reused by the allocation-free forms below (a control loop keeps
/// one).
struct CombineWorkspace {
  PointGrid grid, velocity_grid;
  std::vector<Vec2> points;
  /// The velocities of the last grouping that built velocity_grid, and the
  /// pairs of them parallel within parallel_tolerance_mps (all of them when
  /// parallel_pairs_are_all; too many to list otherwise): a grouping of
  /// obstacles with the same velocities in the same order reuses them.
  std::vector<Vec2> velocities;
  std::vector<std::array<std::uint32_t, 2>> parallel_pairs;
  double parallel_tolerance_mps = 0.0;
  bool parallel_pairs_known = false;
  bool parallel_pairs_are_all = false;
  std::vector<std::size_t> parent;
  std::vector<int> label_of_root, labels, group_size, members;
  std::vector<Circle> circles;
};

/// The grouping alone: labels[i] is the group of obstacle i, groups numbered
/// 0.. in order of their smallest member; returns the number of groups.
int LabelParallelGroups(std::span<const MovingObstacle> obstacles, const CombineParams& params,
                        CombineWorkspace& workspace, std::vector<int>& labels);

/// Same grouping as above, into `out`: one obstacle per group in the same
/// order (a group of one is the obstacle itself). Does not allocate once the
/// workspace and `out` have grown.
void CombineParallelObstacles(std::span<const MovingObstacle> obstacles,
                              const CombineParams& params, CombineWorkspace& workspace,
                              std::vector<MovingObstacle>& out);

}  // namespace wellclear::avoidance
