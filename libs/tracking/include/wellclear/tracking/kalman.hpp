#pragma once

// Constant-velocity Kalman filter (Bar-Shalom, Li, Kirubarajan, "Estimation
// with Applications to Tracking and Navigation", §6.2.2 and §5.2).
//
// State x = (x, y, vx, vy) in the local east/north plane. Over a step Δt:
//
//   F = | I  Δt·I |        Q = q | Δt³/3·I  Δt²/2·I |
//       | 0    I  |              | Δt²/2·I    Δt·I  |
//
// the continuous white-noise-acceleration model with spectral density q
// (m²/s³): the acceleration is white noise and q Δt is the velocity variance
// it adds over Δt. A plot measures the position, z = H x + w, H = [I 0],
// w ~ N(0, R) with R the plot's 2×2 covariance:
//
//   ν = z − H x,  S = H P Hᵀ + R,  K = P Hᵀ S⁻¹,
//   x ← x + K ν,  P ← (I − K H) P (I − K H)ᵀ + K R Kᵀ   (Joseph form)
//
// and d² = νᵀ S⁻¹ ν is the squared Mahalanobis distance of the plot, χ² with
// 2 degrees of freedom when the plot comes from the track.

#include <Eigen/Core>

#include "wellclear/core/vec2.hpp"

namespace wellclear::tracking {

using Vec4 = Eigen::Vector4d;
using Mat4 = Eigen::Matrix4d;

/// Mean and covariance of one track's state (x, y, vx, vy).
struct CvState {
  Vec4 x = Vec4::Zero();
  Mat4 P = Mat4::Identity();

  [[nodiscard]] Vec2 position() const { return x.head<2>(); }
  [[nodiscard]] Vec2 velocity() const { return x.tail<2>(); }
  [[nodiscard]] Mat2 position_covariance() const { return P.topLeftCorner<2, 2>(); }
  [[nodiscard]] Mat2 velocity_covariance() const { return P.bottomRightCorner<2, 2>(); }
};

/// State from a first position measurement (single-point initiation): the
/// position and its covariance are the plot's, the velocity is zero with
/// covariance velocity_sigma² I, uncorrelated.
CvState InitialState(const Vec2& position, const Mat2& covariance, double velocity_sigma_mps);

/// The transition F and the process noise Q over dt_s for spectral density q.
Mat4 TransitionMatrix(double dt_s);
Mat4 ProcessNoise(double dt_s, double q);

/// x ← F x, P ← F P Fᵀ + Q. Precondition (throws std::invalid_argument):
/// dt_s ≥ 0, q ≥ 0.
void Predict(CvState& state, double dt_s, double q);

/// The innovation of a position measurement and its covariance.
struct Innovation {
  Vec2 nu = Vec2::Zero();  ///< z − H x
  Mat2 S = Mat2::Zero();   ///< H P Hᵀ + R
  double distance2 = 0.0;  ///< νᵀ S⁻¹ ν
};

Innovation ComputeInnovation(const CvState& state, const Vec2& z, const Mat2& R);

/// Squared Mahalanobis distance νᵀ S⁻¹ ν of a 2-vector, with the closed-form
/// 2×2 inverse. +∞ when S is not positive definite.
double MahalanobisSquared(const Vec2& nu, const Mat2& S);

/// The measurement update above (Joseph form, which keeps P symmetric and
/// positive definite under rounding). Returns the innovation it used.
Innovation Update(CvState& state, const Vec2& z, const Mat2& R);

/// The update with a measurement of the whole state, z = x + w, w ~ N(0, R)
/// (H = I, Joseph form): a cooperative vehicle's report of its own position
/// and velocity. Returns νᵀ S⁻¹ ν (4 dof); +∞, with the state unchanged,
/// when S = P + R is not positive definite.
double UpdateFullState(CvState& state, const Vec4& z, const Mat4& R);

}  // namespace wellclear::tracking
