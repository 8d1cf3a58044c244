#pragma once

// Optimal sub-pattern assignment (OSPA) distance between two finite sets of
// positions (Schuhmacher, Vo, Vo, "A consistent metric for performance
// evaluation of multi-object filters", IEEE TSP 56(8), 2008):
//
//   for |X| = m ≤ n = |Y|, d_c(x, y) = min(c, ‖x − y‖),
//   OSPA_p,c(X, Y) = ( (1/n) (min_π Σ_i d_c(x_i, y_π(i))^p + c^p (n − m)) )^(1/p)
//
// c (m) is the cutoff: the price of a missed or a false object, and the most a
// localisation error can count; p ≥ 1 the order (p = 2 weighs large errors
// like an RMSE). 0 when both sets are empty; c when exactly one is.

#include <span>

#include "wellclear/core/vec2.hpp"

namespace wellclear::tracking {

/// Preconditions (std::invalid_argument): cutoff_m > 0, order_p ≥ 1.
double Ospa(std::span<const Vec2> estimates, std::span<const Vec2> truths, double cutoff_m,
            double order_p);

}  // namespace wellclear::tracking
