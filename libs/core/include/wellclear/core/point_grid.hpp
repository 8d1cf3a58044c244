#pragma once

// A uniform grid over points of the plane for neighbour searches that must
// give the same answers as brute force: fixed-radius candidates (a superset
// of the points within the radius, the caller checks the distance) and
// nearest-first rings (the caller stops once a lower bound on the distance
// of everything not yet seen cannot beat what it has). The grid is dense
// over the points' bounding box, its cells grown so that there are at most
// about four per point: memory O(n) whatever the spread.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <span>
#include <stdexcept>
#include <vector>

#include "wellclear/core/vec2.hpp"

namespace wellclear {

class PointGrid {
 public:
  /// Indexes `points` (finite; throws std::invalid_argument otherwise) in
  /// square cells of side ≥ `min_cell_m` (> 0). Buffers are reused.
  void Build(std::span<const Vec2> points, double min_cell_m) {
    if (!(min_cell_m > 0.0)) throw std::invalid_argument("PointGrid: cell side must be > 0");
    order_.resize(points.size());
    cell_of_.resize(points.size());
    nx_ = ny_ = 0;
    cell_start_.assign(1, 0);
    if (points.empty()) return;
    Vec2 lo = points[0], hi = points[0];
    for (const Vec2& p : points) {
      if (!std::isfinite(p.x()) || !std::isfinite(p.y())) {
        throw std::invalid_argument("PointGrid: a point is not finite");
      }
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
    origin_ = lo;
    cell_m_ = min_cell_m;
    const auto limit = static_cast<std::int64_t>(4 * points.size() + 16);
    for (;;) {
      nx_ = static_cast<std::int64_t>((hi.x() - lo.x()) / cell_m_) + 1;
      ny_ = static_cast<std::int64_t>((hi.y() - lo.y()) / cell_m_) + 1;
      if (nx_ * ny_ <= limit) break;
      cell_m_ *= 2.0;
    }
    // Counting sort by cell: indices ascend within a cell.
    cell_start_.assign(static_cast<std::size_t>(nx_ * ny_) + 1, 0);
    for (std::size_t i = 0; i < points.size(); ++i) {
      const std::int64_t cx = std::clamp<std::int64_t>(CellX(points[i].x()), 0, nx_ - 1);
      const std::int64_t cy = std::clamp<std::int64_t>(CellY(points[i].y()), 0, ny_ - 1);
      cell_of_[i] = static_cast<std::uint32_t>(cy * nx_ + cx);
      ++cell_start_[cell_of_[i] + 1];
    }
    for (std::size_t c = 1; c < cell_start_.size(); ++c) cell_start_[c] += cell_start_[c - 1];
    fill_.assign(cell_start_.begin(), cell_start_.end() - 1);
    for (std::size_t i = 0; i < points.size(); ++i) {
      order_[fill_[cell_of_[i]]++] = static_cast<std::uint32_t>(i);
    }
  }

  /// Side of the cells actually used, ≥ the one asked for.
  [[nodiscard]] double cell_m() const { return cell_m_; }

  /// Calls visit(index) for every point in the cells that the square of
  /// half-side `radius_m` around `p` touches: every point within `radius_m`
  /// of `p`, and some further. Ascending indices within a cell.
  template <typename Visit>
  void ForEachCandidate(const Vec2& p, double radius_m, Visit&& visit) const {
    if (nx_ == 0) return;
    const double r = radius_m * (1.0 + 1e-9) + 1e-9 * cell_m_;
    const std::int64_t x0 = std::max<std::int64_t>(CellX(p.x() - r), 0);
    const std::int64_t x1 = std::min<std::int64_t>(CellX(p.x() + r), nx_ - 1);
    const std::int64_t y0 = std::max<std::int64_t>(CellY(p.y() - r), 0);
    const std::int64_t y1 = std::min<std::int64_t>(CellY(p.y() + r), ny_ - 1);
    for (std::int64_t cy = y0; cy <= y1; ++cy) {
      for (std::int64_t cx = x0; cx <= x1; ++cx) VisitCell(cy * nx_ + cx, visit);
    }
  }

  /// Calls visit(i, j) once for every pair of points in the same or
  /// adjacent cells (each unordered pair once, i and j in no set order):
  /// every pair closer than cell_m() (ask for cells a little wider than
  /// the distance that matters: cell indices are rounded), and some further.
  template <typename Visit>
  void ForEachNearPair(Visit&& visit) const {
    for (std::int64_t cy = 0; cy < ny_; ++cy) {
      for (std::int64_t cx = 0; cx < nx_; ++cx) {
        const auto c = static_cast<std::size_t>(cy * nx_ + cx);
        const std::uint32_t begin = cell_start_[c], end = cell_start_[c + 1];
        if (begin == end) continue;
        for (std::uint32_t a = begin; a < end; ++a) {
          for (std::uint32_t b = a + 1; b < end; ++b) visit(order_[a], order_[b]);
        }
        // The neighbours "after" this cell, so each pair of cells is seen
        // once: (x + 1, y), (x − 1, y + 1), (x, y + 1), (x + 1, y + 1).
        auto with = [&](std::int64_t nx, std::int64_t ny) {
          if (nx < 0 || nx >= nx_ || ny >= ny_) return;
          const auto n = static_cast<std::size_t>(ny * nx_ + nx);
          for (std::uint32_t b = cell_start_[n]; b < cell_start_[n + 1]; ++b) {
            for (std::uint32_t a = begin; a < end; ++a) visit(order_[a], order_[b]);
          }
        };
        with(cx + 1, cy);
        with(cx - 1, cy + 1);
        with(cx, cy + 1);
        with(cx + 1, cy + 1);
      }
    }
  }

  /// Visits the points ring by ring around the cell of `p`: ring k holds the
  /// cells k cells away (Chebyshev). Before each ring k ≥ 1 it calls
  /// stop(lower_bound_m), lower_bound_m being a distance from `p` that no
  /// point of ring k or beyond is closer than; it ends when that returns
  /// true or after the last ring that holds cells.
  template <typename Visit, typename Stop>
  void ForEachByRing(const Vec2& p, Visit&& visit, Stop&& stop) const {
    if (nx_ == 0) return;
    const double px = std::clamp((p.x() - origin_.x()) / cell_m_, -1e15, 1e15);
    const double py = std::clamp((p.y() - origin_.y()) / cell_m_, -1e15, 1e15);
    const std::int64_t cx = Floor(px);
    const std::int64_t cy = Floor(py);
    const std::int64_t last = std::max({cx, nx_ - 1 - cx, cy, ny_ - 1 - cy});
    for (std::int64_t k = 0; k <= last; ++k) {
      if (k > 0) {
        // A point k cells away is at least k − 1 whole cells away; the
        // margin covers the rounding of the cell indices.
        const double bound = (static_cast<double>(k - 1) - 1e-6) * cell_m_;
        if (stop(std::max(0.0, bound))) return;
      }
      for (std::int64_t y = std::max<std::int64_t>(cy - k, 0);
           y <= std::min<std::int64_t>(cy + k, ny_ - 1); ++y) {
        if (y == cy - k || y == cy + k) {
          for (std::int64_t x = std::max<std::int64_t>(cx - k, 0);
               x <= std::min<std::int64_t>(cx + k, nx_ - 1); ++x) {
            VisitCell(y * nx_ + x, visit);
          }
        } else {
          if (cx - k >= 0 && cx - k < nx_) VisitCell(y * nx_ + cx - k, visit);
          if (k > 0 && cx + k >= 0 && cx + k < nx_) VisitCell(y * nx_ + cx + k, visit);
        }
      }
    }
  }

 private:
  // ⌊v⌋ for |v| ≤ 1e15 without a call to floor (not inlined for plain x86-64).
  static std::int64_t Floor(double v) {
    const auto truncated = static_cast<std::int64_t>(v);
    return static_cast<double>(truncated) > v ? truncated - 1 : truncated;
  }
  [[nodiscard]] std::int64_t CellX(double x) const {
    return Floor(std::clamp((x - origin_.x()) / cell_m_, -1e15, 1e15));
  }
  [[nodiscard]] std::int64_t CellY(double y) const {
    return Floor(std::clamp((y - origin_.y()) / cell_m_, -1e15, 1e15));
  }
  // Inlined always: it is the inner loop of every search (out of line, a
  // ring walk costs a call per cell).
  template <typename Visit>
  [[gnu::always_inline]] void VisitCell(std::int64_t cell, Visit& visit) const {
    const auto c = static_cast<std::size_t>(cell);
    for (std::uint32_t k = cell_start_[c]; k < cell_start_[c + 1]; ++k) visit(order_[k]);
  }

  Vec2 origin_ = Vec2::Zero();
  double cell_m_ = 1.0;
  std::int64_t nx_ = 0;
  std::int64_t ny_ = 0;
  std::vector<std::uint32_t> cell_start_{0};  // cell → first entry of order_; one past the end
  std::vector<std::uint32_t> order_;          // point indices in cell order
  std::vector<std::uint32_t> cell_of_;        // build scratch
  std::vector<std::uint32_t> fill_;           // build scratch
};

}  // namespace wellclear
