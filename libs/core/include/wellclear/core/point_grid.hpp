#pragma once

// A uniform grid over points of the plane for neighbour searches that must
// give the same answers as brute force: fixed-radius candidates (a superset
// of the points within the radius, the caller checks the distance) and
// nearest-first rings (the caller stops once a lower bound on the distance
// of everything not yet seen cannot beat what it has). The grid is dense
// over the points' bounding box, its cells grown so that there are at most
// about four per point: memory O(n) whatever the spread. The points are kept
// in cell order (a row of cells is one contiguous run), so a search reads
// them without touching the caller's arrays.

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
    sorted_.resize(points.size());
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
    // Counting sort by cell: counts, their running sums (the end of each
    // cell), then the points placed from the last, so that indices ascend
    // within a cell and each end becomes its cell's start. A point is inside
    // the box from `lo`: its offsets are ≥ 0 and truncate to its cell.
    const auto cells = static_cast<std::size_t>(nx_ * ny_);
    cell_start_.assign(cells + 1, 0);
    for (std::size_t i = 0; i < points.size(); ++i) {
      const auto cx =
          std::min(static_cast<std::int64_t>((points[i].x() - lo.x()) / cell_m_), nx_ - 1);
      const auto cy =
          std::min(static_cast<std::int64_t>((points[i].y() - lo.y()) / cell_m_), ny_ - 1);
      cell_of_[i] = static_cast<std::uint32_t>(cy * nx_ + cx);
      ++cell_start_[cell_of_[i]];
    }
    for (std::size_t c = 1; c < cells; ++c) cell_start_[c] += cell_start_[c - 1];
    cell_start_[cells] = static_cast<std::uint32_t>(points.size());
    for (std::size_t i = points.size(); i-- > 0;) {
      const std::uint32_t at = --cell_start_[cell_of_[i]];
      order_[at] = static_cast<std::uint32_t>(i);
      sorted_[at] = points[i];
    }
  }

  /// Side of the cells actually used, ≥ the one asked for.
  [[nodiscard]] double cell_m() const { return cell_m_; }

  /// Calls visit(index) for every point in the cells that the square of
  /// half-side `radius_m` around `p` touches: every point within `radius_m`
  /// of `p`, and some further. Ascending indices within a cell.
  template <typename Visit>
  void ForEachCandidate(const Vec2& p, double radius_m, Visit&& visit) const {
    ForEachRowRun(p, radius_m * (1.0 + 1e-9) + 1e-9 * cell_m_,
                  [&](std::uint32_t begin, std::uint32_t end) {
                    for (std::uint32_t k = begin; k < end; ++k) visit(order_[k]);
                  });
  }

  /// Calls visit(i, j) once for every pair of points in the same or
  /// adjacent cells (each unordered pair once, i and j in no set order):
  /// every pair closer than cell_m() (ask for cells a little wider than
  /// the distance that matters: cell indices are rounded), and some further.
  /// Point by point in cell order, so empty cells cost nothing: a point
  /// meets the points after it in its cell and the next one of its row (one
  /// run), and the three cells of the next row around its column (one run):
  /// of the eight neighbours, the four "after" it.
  template <typename Visit>
  void ForEachNearPair(Visit&& visit) const {
    ForEachNearRuns([&](std::uint32_t a, const Runs3& runs) {
      const std::uint32_t i = order_[a];
      VisitRuns(runs, [&](std::uint32_t k) { visit(i, order_[k]); });
      return true;
    });
  }

  /// ForEachNearPair as long as the pairs stay within `budget`: before the
  /// partners of a point would take the pairs visited past it, it returns
  /// false (the pairs visited until then were visited once each); true
  /// when it visited them all.
  template <typename Visit>
  bool ForEachNearPairWithin(std::size_t budget, Visit&& visit) const {
    std::size_t visited = 0;
    return ForEachNearRuns([&](std::uint32_t a, const Runs3& runs) {
      visited += runs.total;
      if (visited > budget) return false;
      const std::uint32_t i = order_[a];
      VisitRuns(runs, [&](std::uint32_t k) { visit(i, order_[k]); });
      return true;
    });
  }

  /// How many pairs ForEachNearPair visits, counted in O(n).
  [[nodiscard]] std::size_t NearPairCount() const {
    std::size_t count = 0;
    ForEachNearRuns([&](std::uint32_t, const Runs3& runs) {
      count += runs.total;
      return true;
    });
    return count;
  }

  /// Visits the points ring by ring around the cell of `p`: ring k holds the
  /// cells k cells away (Chebyshev); visit(index, point) gets the point as
  /// indexed. Rings 0 and 1 come first, together (the 3 × 3 cells around,
  /// three runs of a row each: the nearest point is there in most searches
  /// of a grid whose cells are about the spacing of the points). Before each
  /// ring k ≥ 2 it calls stop(lower_bound_m), lower_bound_m being a distance
  /// from `p` that no point of ring k or beyond is closer than (k − 1 cells
  /// plus the way from `p` to the nearest side of its own cell); it ends when
  /// that returns true or after the last ring that holds cells.
  template <typename Visit, typename Stop>
  void ForEachByRing(const Vec2& p, Visit&& visit, Stop&& stop) const {
    if (nx_ == 0) return;
    const double px = std::clamp((p.x() - origin_.x()) / cell_m_, -1e15, 1e15);
    const double py = std::clamp((p.y() - origin_.y()) / cell_m_, -1e15, 1e15);
    const std::int64_t cx = Floor(px);
    const std::int64_t cy = Floor(py);
    const double fx = px - static_cast<double>(cx), fy = py - static_cast<double>(cy);
    // The margin covers the rounding of the cell indices.
    const double inside = std::min({fx, 1.0 - fx, fy, 1.0 - fy}) - 1e-6;
    const std::int64_t last = std::max({cx, nx_ - 1 - cx, cy, ny_ - 1 - cy});
    auto run = [&](std::int64_t y, std::int64_t x0, std::int64_t x1) {
      const std::uint32_t end = cell_start_[static_cast<std::size_t>(y * nx_ + x1) + 1];
      for (std::uint32_t k = cell_start_[static_cast<std::size_t>(y * nx_ + x0)]; k < end; ++k) {
        visit(order_[k], sorted_[k]);
      }
    };
    Runs3 runs;
    RowRuns(cx - 1, cx + 1, cy - 1, cy + 1, runs);
    VisitRuns(runs, [&](std::uint32_t k) { visit(order_[k], sorted_[k]); });
    for (std::int64_t k = 2; k <= last; ++k) {
      if (stop(std::max(0.0, (static_cast<double>(k - 1) + inside) * cell_m_))) return;
      const std::int64_t x0 = std::max<std::int64_t>(cx - k, 0);
      const std::int64_t x1 = std::min<std::int64_t>(cx + k, nx_ - 1);
      const std::int64_t y0 = std::max<std::int64_t>(cy - k, 0);
      const std::int64_t y1 = std::min<std::int64_t>(cy + k, ny_ - 1);
      if (x0 > x1 || y0 > y1) continue;
      // The bottom and top rows whole (one run each), the sides a cell each.
      if (cy - k >= 0 && cy - k < ny_) run(cy - k, x0, x1);
      if (cy + k >= 0 && cy + k < ny_) run(cy + k, x0, x1);
      const bool left = cx - k >= 0 && cx - k < nx_;
      const bool right = cx + k >= 0 && cx + k < nx_;
      for (std::int64_t y = std::max(y0, cy - k + 1); y <= std::min(y1, cy + k - 1); ++y) {
        if (left) run(y, cx - k, cx - k);
        if (right) run(y, cx + k, cx + k);
      }
    }
  }

  /// Writes the indices of the points within `radius_m` of `p` (and, by a
  /// relative 1e-9 of rounding margin, none much further; in the grid's
  /// order) to `out`, which has room for size() of them, and returns how
  /// many it wrote: the candidates with their distance checked on the grid's
  /// own copy of the points, without a branch on it.
  std::size_t CollectWithin(const Vec2& p, double radius_m, std::uint32_t* out) const {
    const double r = radius_m * (1.0 + 1e-9) + 1e-9 * cell_m_;
    const double r2 = r * r;
    const double px = p.x(), py = p.y();
    std::size_t n = 0;
    auto within = [&](std::uint32_t k) {
      const double dx = sorted_[k].x() - px, dy = sorted_[k].y() - py;
      out[n] = order_[k];
      n += dx * dx + dy * dy <= r2 ? 1 : 0;
    };
    if (nx_ == 0) return 0;
    const std::int64_t x0 = CellX(px - r), x1 = CellX(px + r);
    const std::int64_t y0 = CellY(py - r), y1 = CellY(py + r);
    if (y1 - y0 < 3) {
      // At most three rows (the search of one area): one loop for all.
      Runs3 runs;
      RowRuns(x0, x1, y0, y1, runs);
      VisitRuns(runs, within);
    } else {
      ForEachRowRun(p, r, [&](std::uint32_t begin, std::uint32_t end) {
        for (std::uint32_t k = begin; k < end; ++k) within(k);
      });
    }
    return n;
  }

  /// Number of points indexed.
  [[nodiscard]] std::size_t size() const { return order_.size(); }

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
  // The non-empty runs of order_ of up to three rows, with a sentinel.
  struct Runs3 {
    std::uint32_t begin[4] = {0, 0, 0, 0};
    std::uint32_t end[4] = {0, 0, 0, 0};
    std::uint32_t total = 0;  // entries in all runs
    int count = 0;
    // Keeps [b, e) when it is not empty, without a branch; the slot after
    // the last run stays the sentinel.
    void Add(std::uint32_t b, std::uint32_t e) {
      begin[count] = b;
      end[count] = e;
      total += e - b;
      count += static_cast<int>(e > b);
      begin[count] = end[count] = 0;
    }
  };
  // The runs of rows y0..y1 (at most three), columns x0..x1, clipped to the
  // grid, added to `runs` (empty).
  void RowRuns(std::int64_t x0, std::int64_t x1, std::int64_t y0, std::int64_t y1,
               Runs3& runs) const {
    x0 = std::max<std::int64_t>(x0, 0);
    x1 = std::min<std::int64_t>(x1, nx_ - 1);
    y0 = std::max<std::int64_t>(y0, 0);
    y1 = std::min<std::int64_t>(y1, ny_ - 1);
    if (x0 > x1) return;
    for (std::int64_t y = y0; y <= y1; ++y) {
      runs.Add(cell_start_[static_cast<std::size_t>(y * nx_ + x0)],
               cell_start_[static_cast<std::size_t>(y * nx_ + x1) + 1]);
    }
  }
  // Calls f(a, runs) for each entry a of order_ in turn, `runs` being the
  // partners of its point in ForEachNearPair: the rest of its cell and the
  // next of its row; three cells of the next row. Stops when f returns
  // false (and returns false). (Carrying the column and row from one entry
  // to the next instead of dividing them out was measured: more
  // instructions and mispredicted branches, not fewer.)
  template <typename F>
  bool ForEachNearRuns(F&& f) const {
    const auto nx = static_cast<std::uint32_t>(nx_), ny = static_cast<std::uint32_t>(ny_);
    for (std::uint32_t a = 0; a < order_.size(); ++a) {
      const std::uint32_t c = cell_of_[order_[a]];
      const std::uint32_t cx = c % nx, cy = c / nx;
      Runs3 runs;
      runs.Add(a + 1, cell_start_[cx + 1 < nx ? c + 2 : c + 1]);
      if (cy + 1 < ny) {
        const std::uint32_t row = (cy + 1) * nx;
        runs.Add(cell_start_[row + (cx > 0 ? cx - 1 : 0)],
                 cell_start_[row + (cx + 1 < nx ? cx + 2 : cx + 1)]);
      }
      if (!f(a, runs)) return false;
    }
    return true;
  }

  // Calls visit(k) for every entry of the runs in one loop whose only
  // branch is its end: moving on to the next run is a select, not a branch
  // (a search sees a few points in each of three rows; a loop per row
  // mispredicts its exit each time).
  template <typename Visit>
  static void VisitRuns(const Runs3& runs, Visit&& visit) {
    std::uint32_t k = runs.begin[0];
    int r = 0;
    for (std::uint32_t t = 0; t < runs.total; ++t) {
      visit(k);
      ++k;
      // Masks rather than ?: so that the compiler keeps it free of branches.
      const auto next = static_cast<std::uint32_t>(k == runs.end[r]);
      r += static_cast<int>(next);
      const std::uint32_t mask = 0U - next;
      k = (runs.begin[r] & mask) | (k & ~mask);
    }
  }

  // Calls run(begin, end) for the entries of order_ in each row of cells
  // that the square of half-side r around p touches (a row is contiguous).
  template <typename Run>
  void ForEachRowRun(const Vec2& p, double r, Run&& run) const {
    if (nx_ == 0) return;
    const std::int64_t x0 = std::max<std::int64_t>(CellX(p.x() - r), 0);
    const std::int64_t x1 = std::min<std::int64_t>(CellX(p.x() + r), nx_ - 1);
    const std::int64_t y0 = std::max<std::int64_t>(CellY(p.y() - r), 0);
    const std::int64_t y1 = std::min<std::int64_t>(CellY(p.y() + r), ny_ - 1);
    if (x0 > x1) return;
    for (std::int64_t cy = y0; cy <= y1; ++cy) {
      run(cell_start_[static_cast<std::size_t>(cy * nx_ + x0)],
          cell_start_[static_cast<std::size_t>(cy * nx_ + x1) + 1]);
    }
  }

  Vec2 origin_ = Vec2::Zero();
  double cell_m_ = 1.0;
  std::int64_t nx_ = 0;
  std::int64_t ny_ = 0;
  std::vector<std::uint32_t> cell_start_{0};  // cell → first entry of order_; one past the end
  std::vector<std::uint32_t> order_;          // point indices in cell order
  std::vector<Vec2> sorted_;                  // the points in cell order
  std::vector<std::uint32_t> cell_of_;        // point index → its cell
};

}  // namespace wellclear
