#pragma once

// The scalar and vector building blocks of the avoidance law, each the
// equation of Quan, Fu, Cai, "Practical Control for Multicopters to Avoid
// Non-Cooperative Moving Obstacles" (shared/seed, cited as "the paper") that
// it names. Header-only so the command loop inlines them.

#include <cmath>

#include "wellclear/core/vec2.hpp"

namespace wellclear::avoidance {

/// Saturation that keeps direction, paper eq. (2):
/// sat(v, m) = v if ‖v‖ ≤ m, else m v/‖v‖. Precondition: m > 0.
inline Vec2 Sat(const Vec2& v, double limit) {
  const double norm_sq = v.squaredNorm();
  if (norm_sq <= limit * limit) return v;
  return v * (limit / std::sqrt(norm_sq));
}

/// Coefficients of the cubic of the bump function, paper eq. (13).
struct BumpCubic {
  double a, b, c, d;
};

inline BumpCubic BumpCoefficients(double d1, double d2) {
  const double denom = (d1 - d2) * (d1 - d2) * (d1 - d2);
  return {-2.0 / denom, 3.0 * (d1 + d2) / denom, -6.0 * d1 * d2 / denom,
          d2 * d2 * (3.0 * d1 - d2) / denom};
}

/// The bump σ(x, d1, d2) of paper eq. (13): 1 for x ≤ d1, 0 for x ≥ d2, the
/// cubic A x³ + B x² + C x + D between. Precondition: d1 < d2.
///
/// The cubic is evaluated in the equal, better-conditioned form
/// (1 − t)² (1 + 2t) with t = (x − d1)/(d2 − d1): the monomial form cancels
/// to ~1e-12 near the ends and can go slightly negative just below d2.
inline double Bump(double x, double d1, double d2) {
  if (x <= d1) return 1.0;
  if (x >= d2) return 0.0;
  const double t = (x - d1) / (d2 - d1);
  return (1.0 - t) * (1.0 - t) * (1.0 + 2.0 * t);
}

/// ∂σ/∂x, the derivative printed below paper eq. (13): 3A x² + 2B x + C
/// between d1 and d2 (evaluated as −6 t (1 − t)/(d2 − d1)), 0 elsewhere.
inline double BumpDerivative(double x, double d1, double d2) {
  if (x <= d1 || x >= d2) return 0.0;
  const double t = (x - d1) / (d2 - d1);
  return -6.0 * t * (1.0 - t) / (d2 - d1);
}

/// tan 67.5° and sin 45°, the constants of the smooth saturation (eq. 14).
inline constexpr double kTan67_5 = 2.414213562373095;  // 1 + √2
inline constexpr double kSin45 = 0.7071067811865476;   // √2 / 2

/// Largest ε_s for which x1 ≥ 0: tan67.5° / (tan67.5° sin45° − 1), below
/// paper eq. (14).
inline constexpr double kMaxEpsilonS = kTan67_5 / (kTan67_5 * kSin45 - 1.0);

/// The knots x1 < x2 of the smooth saturation, paper eq. (14):
/// x2 = 1 + ε_s / tan 67.5°, x1 = x2 − ε_s sin 45°.
struct SmoothSatKnots {
  double x1, x2;
};

inline SmoothSatKnots SmoothSatKnotsFor(double epsilon_s) {
  const double x2 = 1.0 + epsilon_s / kTan67_5;
  return {x2 - kSin45 * epsilon_s, x2};
}

/// Smooth approximation s(x, ε_s) of min(x, 1) for x ≥ 0, paper eq. (14):
/// x up to x1, the arc (1 − ε_s) + sqrt(ε_s² − (x − x2)²) up to x2, then 1.
inline double SmoothSat(double x, double epsilon_s) {
  const SmoothSatKnots k = SmoothSatKnotsFor(epsilon_s);
  if (x <= k.x1) return x;
  if (x >= k.x2) return 1.0;
  const double u = x - k.x2;
  return (1.0 - epsilon_s) + std::sqrt(epsilon_s * epsilon_s - u * u);
}

/// ∂s/∂x, printed below paper eq. (16): 1, (x2 − x)/sqrt(ε_s² − (x − x2)²), 0.
inline double SmoothSatDerivative(double x, double epsilon_s) {
  const SmoothSatKnots k = SmoothSatKnotsFor(epsilon_s);
  if (x <= k.x1) return 1.0;
  if (x >= k.x2) return 0.0;
  const double u = x - k.x2;
  return -u / std::sqrt(epsilon_s * epsilon_s - u * u);
}

/// Filtered position ξ = p + v/l, paper eq. (5); for an obstacle the same
/// form with the vehicle's own l (paper §II-A-2). Precondition: l > 0.
inline Vec2 FilteredPosition(const Vec2& position, const Vec2& velocity, double gain_l) {
  return position + velocity / gain_l;
}

}  // namespace wellclear::avoidance
