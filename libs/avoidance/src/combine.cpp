#include "wellclear/avoidance/combine.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>
#include <optional>
#include <random>

namespace wellclear::avoidance {
namespace {

constexpr double kContainTolerance_m = 1e-7;

bool Contains(const Circle& outer, const Circle& inner) {
  return (inner.centre - outer.centre).norm() + inner.radius_m <=
         outer.radius_m + kContainTolerance_m;
}

// Smallest circle enclosing two circles: the larger one if it holds the other,
// else the circle tangent to both on the line through their centres.
Circle EncloseTwo(const Circle& a, const Circle& b) {
  if (Contains(a, b)) return a;
  if (Contains(b, a)) return b;
  const Vec2 ab = b.centre - a.centre;
  const double d = ab.norm();
  const double radius = 0.5 * (d + a.radius_m + b.radius_m);
  return {a.centre + ab * ((radius - a.radius_m) / d), radius};
}

// The circle internally tangent to all three (Apollonius' problem with every
// circle inside): ‖c − c_i‖ = R − r_i for i = 1..3. Subtracting the first
// equation from the others leaves two linear equations for c in terms of R;
// the first then gives a quadratic in R. Returns the smallest solution that
// encloses all three, or nothing when the centres are (nearly) collinear.
std::optional<Circle> TangentToThree(const Circle& c1, const Circle& c2, const Circle& c3) {
  const Vec2 o = c1.centre;  // work relative to c1 for precision
  const Vec2 p2 = c2.centre - o;
  const Vec2 p3 = c3.centre - o;
  const double r1 = c1.radius_m;
  const double a11 = 2.0 * p2.x(), a12 = 2.0 * p2.y();
  const double a21 = 2.0 * p3.x(), a22 = 2.0 * p3.y();
  const double b1 = p2.squaredNorm() - c2.radius_m * c2.radius_m + r1 * r1;
  const double b2 = p3.squaredNorm() - c3.radius_m * c3.radius_m + r1 * r1;
  const double e1 = 2.0 * (c2.radius_m - r1);
  const double e2 = 2.0 * (c3.radius_m - r1);
  const double det = a11 * a22 - a12 * a21;
  const double scale = std::max({p2.squaredNorm(), p3.squaredNorm(), 1e-300});
  if (std::abs(det) < 1e-12 * scale) return std::nullopt;
  // x = px + qx R, y = py + qy R
  const double px = (b1 * a22 - a12 * b2) / det, qx = (e1 * a22 - a12 * e2) / det;
  const double py = (a11 * b2 - a21 * b1) / det, qy = (a11 * e2 - a21 * e1) / det;
  const double qa = qx * qx + qy * qy - 1.0;
  const double qb = 2.0 * (px * qx + py * qy + r1);
  const double qc = px * px + py * py - r1 * r1;
  std::array<double, 2> roots{};
  int count = 0;
  if (std::abs(qa) < 1e-12) {
    if (std::abs(qb) < 1e-300) return std::nullopt;
    roots[count++] = -qc / qb;
  } else {
    const double disc = qb * qb - 4.0 * qa * qc;
    if (disc < 0.0) return std::nullopt;
    const double sq = std::sqrt(disc);
    // Numerically stable pair of roots.
    const double q = -0.5 * (qb + std::copysign(sq, qb));
    roots[count++] = q / qa;
    if (q != 0.0) roots[count++] = qc / q;
  }
  std::optional<Circle> best;
  for (int i = 0; i < count; ++i) {
    const double radius = roots[i];
    if (!(radius >= std::max({c1.radius_m, c2.radius_m, c3.radius_m}) - kContainTolerance_m))
      continue;
    const Circle candidate{o + Vec2(px + qx * radius, py + qy * radius), radius};
    if (Contains(candidate, c1) && Contains(candidate, c2) && Contains(candidate, c3) &&
        (!best || candidate.radius_m < best->radius_m)) {
      best = candidate;
    }
  }
  return best;
}

// Smallest circle enclosing three circles with the third known to lie on the
// boundary: the tangent circle when it exists, else (degenerate layouts) the
// smallest two-circle enclosure that holds all three.
Circle EncloseThree(const Circle& a, const Circle& b, const Circle& c) {
  if (auto tangent = TangentToThree(a, b, c)) return *tangent;
  std::optional<Circle> best;
  for (const Circle& candidate : {EncloseTwo(a, b), EncloseTwo(a, c), EncloseTwo(b, c)}) {
    if (Contains(candidate, a) && Contains(candidate, b) && Contains(candidate, c) &&
        (!best || candidate.radius_m < best->radius_m)) {
      best = candidate;
    }
  }
  return best ? *best : EncloseTwo(EncloseTwo(a, b), c);
}

// Union-find with path halving, for the transitive grouping.
class DisjointSets {
 public:
  explicit DisjointSets(std::size_t n) : parent_(n) {
    std::iota(parent_.begin(), parent_.end(), 0);
  }
  std::size_t Find(std::size_t i) {
    while (parent_[i] != i) i = parent_[i] = parent_[parent_[i]];
    return i;
  }
  void Unite(std::size_t i, std::size_t j) {
    i = Find(i);
    j = Find(j);
    if (i != j) parent_[std::max(i, j)] = std::min(i, j);
  }

 private:
  std::vector<std::size_t> parent_;
};

}  // namespace

Circle SmallestEnclosingCircle(std::span<const Circle> input) {
  if (input.empty()) return {};
  std::vector<Circle> circles(input.begin(), input.end());
  // Randomised order gives the expected linear time; a fixed seed keeps the
  // result reproducible.
  std::mt19937 rng(0x5eed);
  std::shuffle(circles.begin(), circles.end(), rng);
  Circle enclosing = circles[0];
  for (std::size_t i = 1; i < circles.size(); ++i) {
    if (Contains(enclosing, circles[i])) continue;
    enclosing = circles[i];
    for (std::size_t j = 0; j < i; ++j) {
      if (Contains(enclosing, circles[j])) continue;
      enclosing = EncloseTwo(circles[i], circles[j]);
      for (std::size_t k = 0; k < j; ++k) {
        if (Contains(enclosing, circles[k])) continue;
        enclosing = EncloseThree(circles[i], circles[j], circles[k]);
      }
    }
  }
  return enclosing;
}

std::vector<CombinedObstacle> CombineParallelObstacles(std::span<const MovingObstacle> obstacles,
                                                       const CombineParams& params) {
  const std::size_t n = obstacles.size();
  DisjointSets sets(n);
  const double tol_sq = params.velocity_tolerance_mps * params.velocity_tolerance_mps;
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = i + 1; j < n; ++j) {
      const MovingObstacle& a = obstacles[i];
      const MovingObstacle& b = obstacles[j];
      if ((a.velocity - b.velocity).squaredNorm() > tol_sq) continue;
      const double reach = 2.0 * params.avoidance_radius_m + a.radius_m + b.radius_m;
      if ((a.position - b.position).squaredNorm() < reach * reach) sets.Unite(i, j);
    }
  }

  std::vector<CombinedObstacle> groups;
  std::vector<int> group_of_root(n, -1);
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t root = sets.Find(i);
    if (group_of_root[root] < 0) {
      group_of_root[root] = static_cast<int>(groups.size());
      groups.emplace_back();
    }
    groups[static_cast<std::size_t>(group_of_root[root])].members.push_back(static_cast<int>(i));
  }

  std::vector<Circle> circles;
  for (CombinedObstacle& group : groups) {
    if (group.members.size() == 1) {
      group.obstacle = obstacles[static_cast<std::size_t>(group.members[0])];
      continue;
    }
    circles.clear();
    Vec2 velocity_sum = Vec2::Zero();
    for (int m : group.members) {
      const MovingObstacle& o = obstacles[static_cast<std::size_t>(m)];
      circles.push_back({o.position, o.radius_m});
      velocity_sum += o.velocity;
    }
    const Circle enclosing = SmallestEnclosingCircle(circles);
    group.obstacle = {enclosing.centre, velocity_sum / static_cast<double>(group.members.size()),
                      enclosing.radius_m};
  }
  return groups;
}

}  // namespace wellclear::avoidance
