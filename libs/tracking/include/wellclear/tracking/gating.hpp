#pragma once

// Mahalanobis gating with a uniform spatial grid.
//
// A plot j is a candidate for track i when d² = νᵀ S⁻¹ ν ≤ g with ν the
// position difference and S = P_i + R_j (the track's predicted position
// covariance plus the plot's). d² is χ² with 2 degrees of freedom for a plot
// of that track, so g = 9.21 keeps 99 % of them (kGate99Percent2Dof).
//
// Candidates are found without comparing every track with every plot: the
// plots are binned in square cells, and each track looks only at the cells
// under its gate's bounding box. Over the ellipse νᵀ S⁻¹ ν ≤ g the largest
// |ν_x| is √(g S_xx), and S_xx = P_xx + R_xx ≤ P_xx + max_j R_j,xx, so the box
// with half-widths √(g (P_xx + max R_xx)), √(g (P_yy + max R_yy)) holds every
// plot that can pass. The work per track is the number of plots near it (the
// local density), not the number of plots.

#include <span>
#include <vector>

#include "wellclear/core/vec2.hpp"

namespace wellclear::tracking {

/// χ² quantiles: P(χ²_k ≤ g) = 0.99 for k = 2 and 4 degrees of freedom.
inline constexpr double kGate99Percent2Dof = 9.2103;
inline constexpr double kGate99Percent4Dof = 13.2767;

/// A Gaussian position: mean and 2×2 covariance (a predicted track, a plot).
struct GaussianPoint {
  Vec2 position = Vec2::Zero();
  Mat2 covariance = Mat2::Zero();
};

/// A track–plot pair inside the gate.
struct GatedPair {
  int track = 0;
  int plot = 0;
  double distance2 = 0.0;  ///< νᵀ (P + R)⁻¹ ν

  bool operator==(const GatedPair&) const = default;
};

struct GridOptions {
  /// Cell edge. 0 = automatic: twice the median gate half-width of the
  /// tracks, so a typical gate box covers at most 2 × 2 cells.
  double cell_m = 0.0;
};

/// Every pair with d² ≤ gate, sorted by (track, plot). Precondition:
/// finite positions, symmetric positive semi-definite covariances (the sum
/// P + R positive definite), gate ≥ 0.
std::vector<GatedPair> FindGatedPairs(std::span<const GaussianPoint> tracks,
                                      std::span<const GaussianPoint> plots, double gate,
                                      const GridOptions& options = {});

}  // namespace wellclear::tracking
