#pragma once

#include <Eigen/Core>

namespace wellclear {

/// A horizontal vector in the local tangent plane: x = east, y = north, in
/// metres (positions) or metres per second (velocities) — DESIGN.md §2.
using Vec2 = Eigen::Vector2d;

/// A 2×2 matrix in the same frame (position covariance in m², for example).
using Mat2 = Eigen::Matrix2d;

}  // namespace wellclear
