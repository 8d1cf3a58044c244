#include "wellclear/tracking/kalman.hpp"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <limits>
#include <stdexcept>

namespace wellclear::tracking {

CvState InitialState(const Vec2& position, const Mat2& covariance, double velocity_sigma_mps) {
  CvState state;
  state.x << position, 0.0, 0.0;
  state.P.setZero();
  state.P.topLeftCorner<2, 2>() = covariance;
  state.P.bottomRightCorner<2, 2>() = Mat2::Identity() * velocity_sigma_mps * velocity_sigma_mps;
  return state;
}

Mat4 TransitionMatrix(double dt_s) {
  Mat4 F = Mat4::Identity();
  F(0, 2) = dt_s;
  F(1, 3) = dt_s;
  return F;
}

Mat4 ProcessNoise(double dt_s, double q) {
  const double a = q * dt_s * dt_s * dt_s / 3.0;
  const double b = q * dt_s * dt_s / 2.0;
  const double c = q * dt_s;
  Mat4 Q = Mat4::Zero();
  Q(0, 0) = Q(1, 1) = a;
  Q(0, 2) = Q(2, 0) = Q(1, 3) = Q(3, 1) = b;
  Q(2, 2) = Q(3, 3) = c;
  return Q;
}

void Predict(CvState& state, double dt_s, double q) {
  if (!(dt_s >= 0.0) || !(q >= 0.0)) {
    throw std::invalid_argument("tracking::Predict: needs dt_s >= 0 and q >= 0");
  }
  if (dt_s == 0.0) return;
  // F P Fᵀ written out per 2×2 block (P = [A B; Bᵀ C]) instead of two 4×4
  // products: A' = A + Δt(B + Bᵀ) + Δt² C, B' = B + Δt C, C' = C. This is the
  // tracker's inner loop (every track, every scan).
  const Mat2 A = state.P.topLeftCorner<2, 2>();
  const Mat2 B = state.P.topRightCorner<2, 2>();
  const Mat2 C = state.P.bottomRightCorner<2, 2>();
  const double dt = dt_s;
  const Mat2 B_new = B + dt * C;
  const Mat2 A_new = A + dt * (B + B.transpose()) + dt * dt * C;
  const double qa = q * dt * dt * dt / 3.0;
  const double qb = q * dt * dt / 2.0;
  const double qc = q * dt;
  state.P.topLeftCorner<2, 2>() = A_new + qa * Mat2::Identity();
  state.P.topRightCorner<2, 2>() = B_new + qb * Mat2::Identity();
  state.P.bottomLeftCorner<2, 2>() = (B_new + qb * Mat2::Identity()).transpose();
  state.P.bottomRightCorner<2, 2>() = C + qc * Mat2::Identity();
  state.x.head<2>() += dt * state.x.tail<2>();
}

double MahalanobisSquared(const Vec2& nu, const Mat2& S) {
  const double det = S(0, 0) * S(1, 1) - S(0, 1) * S(1, 0);
  if (!(det > 0.0) || !(S(0, 0) > 0.0)) return std::numeric_limits<double>::infinity();
  // νᵀ S⁻¹ ν with S⁻¹ = [s11 −s01; −s10 s00] / det.
  return (nu.x() * (S(1, 1) * nu.x() - S(0, 1) * nu.y()) +
          nu.y() * (S(0, 0) * nu.y() - S(1, 0) * nu.x())) /
         det;
}

Innovation ComputeInnovation(const CvState& state, const Vec2& z, const Mat2& R) {
  Innovation innovation;
  innovation.nu = z - state.x.head<2>();
  innovation.S = state.P.topLeftCorner<2, 2>() + R;
  innovation.distance2 = MahalanobisSquared(innovation.nu, innovation.S);
  return innovation;
}

Innovation Update(CvState& state, const Vec2& z, const Mat2& R) {
  Innovation innovation = ComputeInnovation(state, z, R);
  // K = P Hᵀ S⁻¹: P Hᵀ is the first two columns of P.
  const Eigen::Matrix<double, 4, 2> PHt = state.P.leftCols<2>();
  const Eigen::Matrix<double, 4, 2> K = PHt * innovation.S.inverse();
  state.x += K * innovation.nu;
  Mat4 I_KH = Mat4::Identity();
  I_KH.leftCols<2>() -= K;
  state.P = I_KH * state.P * I_KH.transpose() + K * R * K.transpose();
  // Rounding leaves P asymmetric by ~1 ulp; keep it exactly symmetric so the
  // block-wise prediction above stays consistent.
  state.P = 0.5 * (state.P + state.P.transpose()).eval();
  return innovation;
}

double UpdateFullState(CvState& state, const Vec4& z, const Mat4& R) {
  const Vec4 nu = z - state.x;
  const Eigen::LLT<Mat4> S(state.P + R);
  if (S.info() != Eigen::Success) return std::numeric_limits<double>::infinity();
  // K = P S⁻¹ (S symmetric): solve S Kᵀ = P.
  const Mat4 K = S.solve(state.P).transpose();
  state.x += K * nu;
  const Mat4 I_K = Mat4::Identity() - K;
  state.P = I_K * state.P * I_K.transpose() + K * R * K.transpose();
  state.P = 0.5 * (state.P + state.P.transpose()).eval();
  return nu.dot(S.solve(nu));
}

}  // namespace wellclear::tracking
