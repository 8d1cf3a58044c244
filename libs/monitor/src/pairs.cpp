#include "wellclear/monitor/pairs.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <tuple>
#include <unordered_map>

namespace wellclear::monitor {
namespace {

// Checks one candidate pair against the reach and records it under the
// objects' indices in the caller's span.
class Collector {
 public:
  Collector(double reach_m, double look_ahead_s, PairSearchResult& out)
      : reach2_(reach_m * reach_m), look_ahead_s_(look_ahead_s), out_(out) {}

  void Check(const Object& vehicle, const Object& other, std::size_t first, std::size_t second) {
    const double distance2 = (other.position - vehicle.position).squaredNorm();
    if (distance2 > reach2_) return;
    ++out_.pairs_checked;
    const double distance = std::sqrt(distance2);
    const double clearance = distance - (vehicle.body_radius_m + other.body_radius_m);
    if (!out_.min_distance_m || distance < *out_.min_distance_m) out_.min_distance_m = distance;
    if (!out_.min_clearance_m || clearance < *out_.min_clearance_m)
      out_.min_clearance_m = clearance;
    // Most pairs within the cycle's reach are beyond their own: CLEAR.
    if (distance > ReachOf(vehicle, other, look_ahead_s_)) return;
    const PairAssessment p = AssessPair(vehicle, other, first, second, look_ahead_s_);
    if (p.level != AlertLevel::kClear) out_.alerting.push_back(p);
  }

 private:
  double reach2_;
  double look_ahead_s_;
  PairSearchResult& out_;
};

// Whether (vehicle, other) is a pair to evaluate, counted once.
bool IsPair(std::span<const Object> objects, std::size_t vehicle, std::size_t other) {
  return objects[vehicle].vehicle && (!objects[other].vehicle || vehicle < other);
}

using CellKey = std::uint64_t;

CellKey Key(std::int64_t ix, std::int64_t iy) {
  return (static_cast<std::uint64_t>(ix) << 32) ^ (static_cast<std::uint64_t>(iy) & 0xffffffffU);
}

void SearchBruteForce(std::span<const Object> objects, Collector& collect) {
  for (std::size_t i = 0; i < objects.size(); ++i) {
    if (!objects[i].vehicle) continue;
    for (std::size_t j = 0; j < objects.size(); ++j) {
      if (j != i && IsPair(objects, i, j)) collect.Check(objects[i], objects[j], i, j);
    }
  }
}

void SearchGrid(std::span<const Object> objects, double reach_m, Collector& collect) {
  // Cells of R/2 (a hair larger: a pair at exactly R must not fall three
  // cells apart), searched 5×5 around each vehicle: 6.25 R² of candidates
  // instead of the 9 R² of R-sized cells searched 3×3.
  constexpr std::int64_t kSpan = 2;
  const double cell = reach_m * (1.0 + 1e-9) / static_cast<double>(kSpan) + 1e-9;
  // The objects copied into cell order, so that the candidates of a cell
  // are contiguous in memory; `index` maps back to the caller's span.
  std::vector<std::pair<CellKey, std::size_t>> keyed(objects.size());
  std::vector<std::pair<std::int64_t, std::int64_t>> cell_of(objects.size());
  for (std::size_t i = 0; i < objects.size(); ++i) {
    const Vec2& p = objects[i].position;
    cell_of[i] = {static_cast<std::int64_t>(std::floor(p.x() / cell)),
                  static_cast<std::int64_t>(std::floor(p.y() / cell))};
    keyed[i] = {Key(cell_of[i].first, cell_of[i].second), i};
  }
  std::sort(keyed.begin(), keyed.end());
  // What the candidate loop reads, compact; the whole object only for a
  // pair within reach.
  struct Candidate {
    Vec2 position = Vec2::Zero();
    std::size_t index = 0;
    bool vehicle = false;
  };
  std::vector<Object> sorted(objects.size());
  std::vector<Candidate> candidates(objects.size());
  for (std::size_t k = 0; k < keyed.size(); ++k) {
    const std::size_t i = keyed[k].second;
    sorted[k] = objects[i];
    candidates[k] = {objects[i].position, i, objects[i].vehicle};
  }
  const double reach2 = reach_m * reach_m;
  // Cell → [begin, end) in `sorted`.
  std::unordered_map<CellKey, std::pair<std::size_t, std::size_t>> cells;
  cells.reserve(keyed.size());
  for (std::size_t b = 0; b < keyed.size();) {
    std::size_t e = b;
    while (e < keyed.size() && keyed[e].first == keyed[b].first) ++e;
    cells.emplace(keyed[b].first, std::make_pair(b, e));
    b = e;
  }
  for (std::size_t a = 0; a < sorted.size(); ++a) {
    if (!sorted[a].vehicle) continue;
    const std::size_t i = candidates[a].index;
    const Vec2 p = candidates[a].position;
    const auto [ix, iy] = cell_of[i];
    for (std::int64_t dx = -kSpan; dx <= kSpan; ++dx) {
      for (std::int64_t dy = -kSpan; dy <= kSpan; ++dy) {
        const auto it = cells.find(Key(ix + dx, iy + dy));
        if (it == cells.end()) continue;
        for (std::size_t b = it->second.first; b < it->second.second; ++b) {
          const Candidate& c = candidates[b];
          // Each pair once, as brute force orders it: a vehicle pair with
          // the smaller index first.
          if (c.index == i || (c.vehicle && c.index < i)) continue;
          if ((c.position - p).squaredNorm() > reach2) continue;
          collect.Check(sorted[a], sorted[b], i, c.index);
        }
      }
    }
  }
}

}  // namespace

double PairReach(std::span<const Object> objects, double look_ahead_s) {
  double max_body = 0.0, max_radius = 0.0, max_avoidance = 0.0, max_speed = 0.0;
  double min_gain = std::numeric_limits<double>::infinity();
  bool any_vehicle = false;
  for (const Object& o : objects) {
    max_body = std::max(max_body, o.body_radius_m);
    max_radius = std::max(max_radius, o.radius_m);
    max_speed = std::max(max_speed, o.velocity.norm());
    if (o.vehicle) {
      any_vehicle = true;
      max_avoidance = std::max(max_avoidance, o.avoidance_radius_m);
      min_gain = std::min(min_gain, o.gain_l);
    }
  }
  if (!any_vehicle) return 0.0;
  // max_radius covers r_s of every vehicle too (a vehicle's r_o is its r_s).
  const double filtered_slack = min_gain > 0.0 ? 2.0 * max_speed / min_gain : 0.0;
  return std::max({2.0 * max_body,
                   std::max(max_avoidance, max_radius) + max_radius + filtered_slack,
                   2.0 * max_radius + look_ahead_s * 2.0 * max_speed});
}

PairSearchResult FindPairs(std::span<const Object> objects, double look_ahead_s,
                           PairSearch search) {
  PairSearchResult out;
  out.reach_m = PairReach(objects, look_ahead_s);
  Collector collect(out.reach_m, look_ahead_s, out);
  if (search == PairSearch::kBruteForce || !(out.reach_m > 0.0)) {
    SearchBruteForce(objects, collect);
  } else {
    SearchGrid(objects, out.reach_m, collect);
  }
  std::sort(out.alerting.begin(), out.alerting.end(),
            [](const PairAssessment& a, const PairAssessment& b) {
              return std::tie(a.first, a.second) < std::tie(b.first, b.second);
            });
  return out;
}

}  // namespace wellclear::monitor
