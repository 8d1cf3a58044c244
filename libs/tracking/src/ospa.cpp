#include "wellclear/tracking/ospa.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "wellclear/tracking/assignment.hpp"

namespace wellclear::tracking {

double Ospa(std::span<const Vec2> estimates, std::span<const Vec2> truths, double cutoff_m,
            double order_p) {
  if (!(cutoff_m > 0.0) || !(order_p >= 1.0)) {
    throw std::invalid_argument("tracking::Ospa: needs cutoff_m > 0 and order_p >= 1");
  }
  const std::span<const Vec2> small = estimates.size() <= truths.size() ? estimates : truths;
  const std::span<const Vec2> large = estimates.size() <= truths.size() ? truths : estimates;
  const auto m = static_cast<int>(small.size());
  const auto n = static_cast<int>(large.size());
  if (n == 0) return 0.0;
  const double penalty = std::pow(cutoff_m, order_p);
  std::vector<AssignmentEdge> edges;
  edges.reserve(small.size() * large.size());
  for (int i = 0; i < m; ++i) {
    for (int j = 0; j < n; ++j) {
      const double d = std::min(
          cutoff_m,
          (small[static_cast<std::size_t>(i)] - large[static_cast<std::size_t>(j)]).norm());
      edges.push_back({i, j, std::pow(d, order_p)});
    }
  }
  // A miss of an element of the smaller set costs c^p, exactly what pairing it
  // with any leftover element of the larger set costs at most, so the
  // optimum equals the one that pairs every element of the smaller set.
  const std::vector<int> chosen = SolveSparseAssignment(m, n, edges, penalty);
  double matched = 0.0;
  for (int i = 0; i < m; ++i) {
    const int j = chosen[static_cast<std::size_t>(i)];
    matched +=
        j < 0
            ? penalty
            : edges[static_cast<std::size_t>(i) * large.size() + static_cast<std::size_t>(j)].cost;
  }
  return std::pow((matched + penalty * static_cast<double>(n - m)) / static_cast<double>(n),
                  1.0 / order_p);
}

}  // namespace wellclear::tracking
