#include "wellclear/avoidance/combine.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <optional>
#include <random>
#include <utility>

namespace wellclear::avoidance {
namespace {

constexpr double kContainTolerance_m = 1e-7;

// Below this many obstacles the pairwise loop is cheaper than a grid.
constexpr std::size_t kGridThreshold = 32;

// Pairs near in velocity per obstacle below which trying them costs less
// than building the position grid to look for fewer (a pair tried is a few
// instructions, a grid built and counted about a hundred per obstacle).
constexpr std::size_t kFewPairsPerObstacle = 8;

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

namespace {

std::size_t Find(std::vector<std::size_t>& parent, std::size_t i) {
  while (parent[i] != i) i = parent[i] = parent[parent[i]];  // path halving
  return i;
}

// The root of a union is the smaller root: every root is its set's smallest
// member.
void Unite(std::vector<std::size_t>& parent, std::size_t i, std::size_t j) {
  const std::size_t ri = Find(parent, i), rj = Find(parent, j);
  if (ri != rj) parent[std::max(ri, rj)] = std::min(ri, rj);
}

// Whether the workspace's parallel pairs are those of these velocities.
bool SameVelocities(std::span<const MovingObstacle> obstacles, double tolerance_mps,
                    const CombineWorkspace& ws) {
  if (!ws.parallel_pairs_known || ws.parallel_tolerance_mps != tolerance_mps ||
      ws.velocities.size() != obstacles.size()) {
    return false;
  }
  for (std::size_t i = 0; i < obstacles.size(); ++i) {
    if (obstacles[i].velocity != ws.velocities[i]) return false;
  }
  return true;
}

}  // namespace

int LabelParallelGroups(std::span<const MovingObstacle> obstacles, const CombineParams& params,
                        CombineWorkspace& ws, std::vector<int>& labels) {
  const std::size_t n = obstacles.size();
  std::vector<std::size_t>& parent = ws.parent;
  parent.resize(n);
  for (std::size_t i = 0; i < n; ++i) parent[i] = i;
  const double tol_sq = params.velocity_tolerance_mps * params.velocity_tolerance_mps;
  // Too close to pass between (the negation of eq. 38).
  const double r_a = params.avoidance_radius_m;
  auto too_close = [r_a](const MovingObstacle& a, const MovingObstacle& b) {
    const double reach = 2.0 * r_a + a.radius_m + b.radius_m;
    return (a.position - b.position).squaredNorm() < reach * reach;
  };
  auto parallel = [&](std::size_t i, std::size_t j) {
    return (obstacles[i].velocity - obstacles[j].velocity).squaredNorm() <= tol_sq;
  };
  auto link = [&](std::size_t i, std::size_t j) {
    if (parallel(i, j) && too_close(obstacles[i], obstacles[j])) Unite(parent, i, j);
  };

  double largest_radius = 0.0;
  bool finite = true;           // the grid indexes finite positions only
  bool finite_velocity = true;  // and the velocity grid finite velocities
  for (const MovingObstacle& o : obstacles) {
    largest_radius = std::max(largest_radius, o.radius_m);
    finite = finite && std::isfinite(o.position.x()) && std::isfinite(o.position.y());
    finite_velocity =
        finite_velocity && std::isfinite(o.velocity.x()) && std::isfinite(o.velocity.y());
  }
  const double cell = 2.0 * params.avoidance_radius_m + 2.0 * largest_radius;
  if (!params.use_grid || n < kGridThreshold || !(cell > 0.0) || !std::isfinite(cell) || !finite) {
    for (std::size_t i = 0; i < n; ++i) {
      for (std::size_t j = i + 1; j < n; ++j) link(i, j);
    }
  } else {
    // A uniform grid over the velocities (cells of the tolerance) or the
    // positions (cells at least as wide as the longest possible link): a
    // linked pair is near in both, and the pairs tried are those of
    // neighbouring cells, so the cost grows with the local density, not with
    // n². Traffic of many headings has few pairs near in velocity: those
    // parallel within the tolerance are kept (they depend on the velocities
    // alone: a control loop whose obstacles' velocities have not changed
    // since its last call reuses them) and tried for their positions, and
    // the position grid is not built. When the pairs near in velocity are
    // many (a flock, obstacles at rest) the grid with fewer pairs is
    // searched. Which pairs are tried never changes the groups, as long as
    // every linked pair is among them: a group's root is always its
    // smallest member. The margins cover the rounding of cell indices.
    const double tolerance = params.velocity_tolerance_mps;
    const bool by_velocity = finite_velocity && tolerance > 0.0 && std::isfinite(tolerance);
    if (by_velocity && !SameVelocities(obstacles, tolerance, ws)) {
      ws.velocities.clear();
      for (const MovingObstacle& o : obstacles) ws.velocities.push_back(o.velocity);
      ws.velocity_grid.Build(ws.velocities, tolerance * (1.0 + 1e-6));
      ws.parallel_pairs.clear();
      ws.parallel_pairs_are_all = ws.velocity_grid.ForEachNearPairWithin(
          kFewPairsPerObstacle * n, [&](std::uint32_t i, std::uint32_t j) {
            if (parallel(i, j)) ws.parallel_pairs.push_back({i, j});
          });
      ws.parallel_tolerance_mps = tolerance;
      ws.parallel_pairs_known = true;
    }
    if (by_velocity && ws.parallel_pairs_are_all) {
      for (const auto& [i, j] : ws.parallel_pairs) {
        if (too_close(obstacles[i], obstacles[j])) Unite(parent, i, j);
      }
    } else {
      ws.points.clear();
      for (const MovingObstacle& o : obstacles) ws.points.push_back(o.position);
      ws.grid.Build(ws.points, cell * (1.0 + 1e-6));
      const bool positions =
          !by_velocity || ws.grid.NearPairCount() <= ws.velocity_grid.NearPairCount();
      (positions ? ws.grid : ws.velocity_grid).ForEachNearPair(link);
    }
  }

  // Labels in order of each group's smallest member.
  labels.assign(n, -1);
  std::vector<int>& label_of_root = ws.label_of_root;
  label_of_root.assign(n, -1);
  int count = 0;
  for (std::size_t i = 0; i < n; ++i) {
    int& root_label = label_of_root[Find(parent, i)];
    if (root_label < 0) root_label = count++;
    labels[i] = root_label;
  }
  return count;
}

namespace {

// The obstacle that stands for a group: the smallest circle enclosing the
// members' circles, moving with their mean velocity.
MovingObstacle Combine(std::span<const MovingObstacle> obstacles, const std::vector<int>& members,
                       std::vector<Circle>& circles) {
  circles.clear();
  Vec2 velocity_sum = Vec2::Zero();
  for (int m : members) {
    const MovingObstacle& o = obstacles[static_cast<std::size_t>(m)];
    circles.push_back({o.position, o.radius_m});
    velocity_sum += o.velocity;
  }
  const Circle enclosing = SmallestEnclosingCircle(circles);
  return {enclosing.centre, velocity_sum / static_cast<double>(members.size()), enclosing.radius_m};
}

}  // namespace

void CombineParallelObstacles(std::span<const MovingObstacle> obstacles,
                              const CombineParams& params, CombineWorkspace& ws,
                              std::vector<MovingObstacle>& out) {
  const int groups = LabelParallelGroups(obstacles, params, ws, ws.labels);
  out.resize(static_cast<std::size_t>(groups));
  ws.group_size.assign(static_cast<std::size_t>(groups), 0);
  for (int label : ws.labels) ++ws.group_size[static_cast<std::size_t>(label)];
  for (std::size_t i = 0; i < obstacles.size(); ++i) {
    const auto g = static_cast<std::size_t>(ws.labels[i]);
    if (ws.group_size[g] == 1) out[g] = obstacles[i];
  }
  if (static_cast<std::size_t>(groups) == obstacles.size()) return;  // nothing to combine
  for (std::size_t g = 0; g < ws.group_size.size(); ++g) {
    if (ws.group_size[g] < 2) continue;
    ws.members.clear();
    for (std::size_t i = 0; i < obstacles.size(); ++i) {
      if (ws.labels[i] == static_cast<int>(g)) ws.members.push_back(static_cast<int>(i));
    }
    out[g] = Combine(obstacles, ws.members, ws.circles);
  }
}

std::vector<CombinedObstacle> CombineParallelObstacles(std::span<const MovingObstacle> obstacles,
                                                       const CombineParams& params) {
  CombineWorkspace ws;
  std::vector<int> labels;
  const int count = LabelParallelGroups(obstacles, params, ws, labels);
  std::vector<CombinedObstacle> groups(static_cast<std::size_t>(count));
  for (std::size_t i = 0; i < obstacles.size(); ++i) {
    groups[static_cast<std::size_t>(labels[i])].members.push_back(static_cast<int>(i));
  }
  std::vector<Circle> circles;
  for (CombinedObstacle& group : groups) {
    group.obstacle = group.members.size() == 1
                         ? obstacles[static_cast<std::size_t>(group.members[0])]
                         : Combine(obstacles, group.members, circles);
  }
  return groups;
}

}  // namespace wellclear::avoidance
