// The constant-velocity Kalman filter against one step computed by hand.
#include "wellclear/tracking/kalman.hpp"

#include <Eigen/LU>
#include <cmath>
#include <gtest/gtest.h>
#include <stdexcept>

namespace wellclear::tracking {
namespace {

// Given x = (0, 0, 10, 0), P = I, Δt = 1 s, q = 3 m²/s³, so that per axis
//   F P Fᵀ = [1 1; 0 1][1 1; 0 1]ᵀ = [2 1; 1 1],
//   Q      = q [Δt³/3 Δt²/2; Δt²/2 Δt] = [1 1.5; 1.5 3],
//   P⁻     = [3 2.5; 2.5 4]  (position, velocity of one axis),
// and x⁻ = (10, 0, 10, 0).
TEST(Kalman, PredictionMatchesTheHandComputation) {
  CvState s;
  s.x << 0.0, 0.0, 10.0, 0.0;
  s.P = Mat4::Identity();
  Predict(s, 1.0, 3.0);

  Mat4 expected_P;
  expected_P << 3.0, 0.0, 2.5, 0.0,  //
      0.0, 3.0, 0.0, 2.5,            //
      2.5, 0.0, 4.0, 0.0,            //
      0.0, 2.5, 0.0, 4.0;
  EXPECT_TRUE(s.x.isApprox(Vec4(10.0, 0.0, 10.0, 0.0), 1e-15)) << s.x.transpose();
  EXPECT_TRUE(s.P.isApprox(expected_P, 1e-15)) << s.P;
}

// Then a plot z = (12, 1) with R = I: per axis S = 3 + 1 = 4,
// K = P⁻Hᵀ/S = (0.75, 0.625);
//   x: ν = 2 → p = 10 + 1.5 = 11.5, v = 10 + 1.25 = 11.25;
//   y: ν = 1 → p = 0.75,            v = 0.625;
//   P = P⁻ − K S Kᵀ = [3 − 2.25, 2.5 − 1.875; ·, 4 − 1.5625]
//     = [0.75 0.625; 0.625 2.4375];
//   d² = 2²/4 + 1²/4 = 1.25.
TEST(Kalman, UpdateMatchesTheHandComputation) {
  CvState s;
  s.x << 0.0, 0.0, 10.0, 0.0;
  s.P = Mat4::Identity();
  Predict(s, 1.0, 3.0);
  const Innovation innovation = Update(s, Vec2(12.0, 1.0), Mat2::Identity());

  Mat4 expected_P;
  expected_P << 0.75, 0.0, 0.625, 0.0,  //
      0.0, 0.75, 0.0, 0.625,            //
      0.625, 0.0, 2.4375, 0.0,          //
      0.0, 0.625, 0.0, 2.4375;
  EXPECT_TRUE(innovation.nu.isApprox(Vec2(2.0, 1.0), 1e-15));
  EXPECT_TRUE(innovation.S.isApprox(4.0 * Mat2::Identity(), 1e-15));
  EXPECT_NEAR(innovation.distance2, 1.25, 1e-14);
  EXPECT_TRUE(s.x.isApprox(Vec4(11.5, 0.75, 11.25, 0.625), 1e-14)) << s.x.transpose();
  EXPECT_TRUE(s.P.isApprox(expected_P, 1e-14)) << s.P;
}

// The block-wise prediction equals F P Fᵀ + Q with the full matrices, for a
// P with every correlation present.
TEST(Kalman, PredictionEqualsTheMatrixFormula) {
  Mat4 A;
  A << 2, 0.3, -0.1, 0.5,  //
      0.1, 3, 0.2, -0.4,   //
      0.7, -0.2, 1, 0.3,   //
      0.0, 0.6, -0.5, 2;
  CvState s;
  s.x << 1.0, -2.0, 3.0, 0.5;
  s.P = A * A.transpose();
  const Mat4 F = TransitionMatrix(0.37);
  const Mat4 expected = F * s.P * F.transpose() + ProcessNoise(0.37, 1.7);
  const Vec4 expected_x = F * s.x;
  Predict(s, 0.37, 1.7);
  EXPECT_TRUE(s.P.isApprox(expected, 1e-13));
  EXPECT_TRUE(s.x.isApprox(expected_x, 1e-15));
}

// The Joseph form equals the textbook P = (I − K H) P⁻ with a correlated R.
TEST(Kalman, JosephUpdateEqualsTheSimpleForm) {
  CvState s = InitialState(Vec2(5.0, 5.0), Mat2{{4.0, 1.0}, {1.0, 3.0}}, 20.0);
  Predict(s, 0.1, 2.0);
  const Mat2 R{{2.0, -0.5}, {-0.5, 1.5}};
  Eigen::Matrix<double, 2, 4> H = Eigen::Matrix<double, 2, 4>::Zero();
  H(0, 0) = H(1, 1) = 1.0;
  const Mat2 S = H * s.P * H.transpose() + R;
  const Eigen::Matrix<double, 4, 2> K = s.P * H.transpose() * S.inverse();
  const Mat4 expected = (Mat4::Identity() - K * H) * s.P;
  const Vec2 z(6.0, 3.0);
  const Vec4 expected_x = s.x + K * (z - H * s.x);
  Update(s, z, R);
  EXPECT_TRUE(s.P.isApprox(expected, 1e-12));
  EXPECT_TRUE(s.x.isApprox(expected_x, 1e-13));
}

TEST(Kalman, SinglePointInitiationHasZeroVelocityAndItsVariance) {
  const CvState s = InitialState(Vec2(1.0, 2.0), 4.0 * Mat2::Identity(), 30.0);
  EXPECT_EQ(s.position(), Vec2(1.0, 2.0));
  EXPECT_EQ(s.velocity(), Vec2::Zero());
  EXPECT_EQ(s.position_covariance(), 4.0 * Mat2::Identity());
  EXPECT_EQ(s.velocity_covariance(), 900.0 * Mat2::Identity());
  EXPECT_TRUE((s.P.topRightCorner<2, 2>().isZero(0.0)));
}

TEST(Kalman, MahalanobisIsInfiniteForASingularCovariance) {
  EXPECT_TRUE(std::isinf(MahalanobisSquared(Vec2(1.0, 0.0), Mat2::Zero())));
  EXPECT_NEAR(MahalanobisSquared(Vec2(1.0, 1.0), Mat2{{2.0, 1.0}, {1.0, 2.0}}), 2.0 / 3.0, 1e-15);
}

TEST(Kalman, NegativeStepIsABrokenPrecondition) {
  CvState s;
  EXPECT_THROW(Predict(s, -0.1, 1.0), std::invalid_argument);
  EXPECT_THROW(Predict(s, 0.1, -1.0), std::invalid_argument);
}

// Two independent estimates of the whole state with equal covariances: the
// update lands half-way with half the covariance, and d² is νᵀ (2P)⁻¹ ν.
TEST(Kalman, FullStateUpdateWeighsTwoEqualEstimatesEqually) {
  CvState s;
  s.x << 0.0, 0.0, 10.0, 0.0;
  s.P = Vec4(4.0, 4.0, 1.0, 1.0).asDiagonal();
  const Vec4 z(2.0, -2.0, 8.0, 2.0);
  const double d2 = UpdateFullState(s, z, Vec4(4.0, 4.0, 1.0, 1.0).asDiagonal());
  EXPECT_TRUE(s.x.isApprox(Vec4(1.0, -1.0, 9.0, 1.0), 1e-12));
  EXPECT_TRUE(s.P.isApprox(Mat4(Vec4(2.0, 2.0, 0.5, 0.5).asDiagonal()), 1e-12));
  EXPECT_NEAR(d2, 4.0 / 8.0 + 4.0 / 8.0 + 4.0 / 2.0 + 4.0 / 2.0, 1e-12);
}

TEST(Kalman, FullStateUpdateRefusesASingularCovariance) {
  CvState s;
  s.P.setZero();
  const Vec4 before = s.x;
  EXPECT_TRUE(std::isinf(UpdateFullState(s, Vec4::Ones(), Mat4::Zero())));
  EXPECT_EQ(s.x, before);
}

}  // namespace
}  // namespace wellclear::tracking
