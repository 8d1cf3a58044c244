#include "wellclear/tracking/assignment.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <numeric>
#include <queue>
#include <stdexcept>
#include <utility>

namespace wellclear::tracking {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

struct Arc {
  int col;
  double cost;
};

// Union–find with path halving, over tracks then plots.
class DisjointSets {
 public:
  explicit DisjointSets(int n) : parent_(static_cast<std::size_t>(n)) {
    std::iota(parent_.begin(), parent_.end(), 0);
  }
  int Find(int a) {
    while (parent_[static_cast<std::size_t>(a)] != a) {
      auto& p = parent_[static_cast<std::size_t>(a)];
      p = parent_[static_cast<std::size_t>(p)];
      a = p;
    }
    return a;
  }
  void Join(int a, int b) {
    a = Find(a);
    b = Find(b);
    if (a != b) parent_[static_cast<std::size_t>(std::max(a, b))] = std::min(a, b);
  }

 private:
  std::vector<int> parent_;
};

// For each chosen pair (r, c) whose column has another row: the optimum
// with (r, c) forbidden; if it gives c to another row within `margin` of
// the optimum, column c is ambiguous.
void FlagAmbiguousPairs(int rows, int cols, const std::vector<AssignmentEdge>& edges,
                        const std::vector<int>& chosen, double miss_cost, double margin,
                        std::vector<AssignmentEdge>& alternative_edges,
                        std::vector<char>& ambiguous_col) {
  ambiguous_col.assign(static_cast<std::size_t>(cols), 0);
  std::vector<int> rows_of_col(static_cast<std::size_t>(cols), 0);
  for (const AssignmentEdge& e : edges) ++rows_of_col[static_cast<std::size_t>(e.col)];
  const double best = AssignmentCost(chosen, edges, miss_cost);
  for (int r = 0; r < rows; ++r) {
    const int c = chosen[static_cast<std::size_t>(r)];
    if (c < 0 || rows_of_col[static_cast<std::size_t>(c)] < 2) continue;
    alternative_edges.clear();
    for (const AssignmentEdge& e : edges) {
      if (e.row != r || e.col != c) alternative_edges.push_back(e);
    }
    const std::vector<int> alternative =
        SolveSparseAssignment(rows, cols, alternative_edges, miss_cost);
    const bool given_to_another =
        std::find(alternative.begin(), alternative.end(), c) != alternative.end();
    if (given_to_another &&
        AssignmentCost(alternative, alternative_edges, miss_cost) - best < margin) {
      ambiguous_col[static_cast<std::size_t>(c)] = 1;
    }
  }
}

}  // namespace

std::vector<int> SolveSparseAssignment(int rows, int cols, std::span<const AssignmentEdge> edges,
                                       double miss_cost) {
  if (rows < 0 || cols < 0 || !std::isfinite(miss_cost)) {
    throw std::invalid_argument(
        "SolveSparseAssignment: needs rows, cols >= 0 and finite miss_cost");
  }
  const auto R = static_cast<std::size_t>(rows);
  // Columns 0..cols−1 are real; cols + r is row r's private miss column.
  const std::size_t C = static_cast<std::size_t>(cols) + R;

  // Adjacency in compressed rows, the miss arc last.
  std::vector<std::size_t> start(R + 1, 0);
  for (const AssignmentEdge& e : edges) {
    if (e.row < 0 || e.row >= rows || e.col < 0 || e.col >= cols || !std::isfinite(e.cost)) {
      throw std::invalid_argument("SolveSparseAssignment: edge out of range or cost not finite");
    }
    ++start[static_cast<std::size_t>(e.row) + 1];
  }
  for (std::size_t r = 0; r < R; ++r) start[r + 1] += start[r] + 1;
  std::vector<Arc> arcs(start[R]);
  {
    std::vector<std::size_t> fill(start.begin(), start.end() - 1);
    for (const AssignmentEdge& e : edges)
      arcs[fill[static_cast<std::size_t>(e.row)]++] = {e.col, e.cost};
    for (std::size_t r = 0; r < R; ++r) arcs[fill[r]] = {cols + static_cast<int>(r), miss_cost};
  }

  std::vector<double> u(R, 0.0);
  std::vector<double> v(C, 0.0);
  std::vector<int> col_of_row(R, -1);
  std::vector<int> row_of_col(C, -1);
  std::vector<double> dist(C, kInf);
  std::vector<int> pred(C, -1);
  std::vector<char> scanned(C, 0);
  std::vector<int> touched;
  std::vector<int> scanned_cols;
  std::vector<int> visited_rows;
  using Entry = std::pair<double, int>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> heap;

  for (std::size_t current = 0; current < R; ++current) {
    // Dijkstra on reduced costs c(i,j) − u_i − v_j ≥ 0 from the free row
    // `current` to the nearest free column (Crouse 2016, Algorithm 1).
    int i = static_cast<int>(current);
    double min_value = 0.0;
    int sink = -1;
    while (sink < 0) {
      visited_rows.push_back(i);
      const auto row = static_cast<std::size_t>(i);
      for (std::size_t a = start[row]; a < start[row + 1]; ++a) {
        const auto j = static_cast<std::size_t>(arcs[a].col);
        if (scanned[j]) continue;
        const double reduced = min_value + arcs[a].cost - u[row] - v[j];
        if (reduced < dist[j]) {
          if (dist[j] == kInf) touched.push_back(static_cast<int>(j));
          dist[j] = reduced;
          pred[j] = i;
          heap.emplace(reduced, static_cast<int>(j));
        }
      }
      int j = -1;
      while (!heap.empty()) {
        const auto [d, col] = heap.top();
        heap.pop();
        if (!scanned[static_cast<std::size_t>(col)] && d <= dist[static_cast<std::size_t>(col)]) {
          j = col;
          break;
        }
      }
      if (j < 0) throw std::logic_error("SolveSparseAssignment: no augmenting path");
      const auto col = static_cast<std::size_t>(j);
      min_value = dist[col];
      scanned[col] = 1;
      scanned_cols.push_back(j);
      if (row_of_col[col] < 0) {
        sink = j;
      } else {
        i = row_of_col[col];
      }
    }
    // Dual update keeps every reduced cost ≥ 0 and the matched ones 0.
    u[current] += min_value;
    for (const int r : visited_rows) {
      const auto row = static_cast<std::size_t>(r);
      if (row == current) continue;
      u[row] += min_value - dist[static_cast<std::size_t>(col_of_row[row])];
    }
    for (const int c : scanned_cols) {
      v[static_cast<std::size_t>(c)] -= min_value - dist[static_cast<std::size_t>(c)];
    }
    // Flip the path.
    for (int j = sink;;) {
      const int r = pred[static_cast<std::size_t>(j)];
      row_of_col[static_cast<std::size_t>(j)] = r;
      std::swap(col_of_row[static_cast<std::size_t>(r)], j);
      if (static_cast<std::size_t>(r) == current) break;
    }
    for (const int c : touched) {
      dist[static_cast<std::size_t>(c)] = kInf;
      scanned[static_cast<std::size_t>(c)] = 0;
    }
    touched.clear();
    scanned_cols.clear();
    visited_rows.clear();
    heap = {};
  }
  for (int& c : col_of_row) {
    if (c >= cols) c = -1;
  }
  return col_of_row;
}

double AssignmentCost(std::span<const int> col_of_row, std::span<const AssignmentEdge> edges,
                      double miss_cost) {
  std::vector<double> cost(col_of_row.size(), kInf);
  for (const AssignmentEdge& e : edges) {
    const auto r = static_cast<std::size_t>(e.row);
    if (r < col_of_row.size() && e.col == col_of_row[r]) cost[r] = std::min(cost[r], e.cost);
  }
  double total = 0.0;
  for (std::size_t r = 0; r < col_of_row.size(); ++r)
    total += col_of_row[r] < 0 ? miss_cost : cost[r];
  return total;
}

Association AssociateGlobalNearestNeighbour(int tracks, int plots, std::span<const GatedPair> pairs,
                                            double miss_cost, double ambiguity_margin) {
  Association result;
  result.plot_of_track.assign(static_cast<std::size_t>(tracks), -1);
  result.track_of_plot.assign(static_cast<std::size_t>(plots), -1);
  result.ambiguous_plot.assign(static_cast<std::size_t>(plots), 0);
  if (pairs.empty()) return result;

  DisjointSets sets(tracks + plots);
  for (const GatedPair& p : pairs) sets.Join(p.track, tracks + p.plot);

  // Group the pairs by component root; number tracks and plots within each.
  std::vector<std::size_t> order(pairs.size());
  std::vector<int> root_of_pair(pairs.size());
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    order[k] = k;
    root_of_pair[k] = sets.Find(pairs[k].track);
  }
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return root_of_pair[a] != root_of_pair[b] ? root_of_pair[a] < root_of_pair[b] : a < b;
  });

  std::vector<int> local_row(static_cast<std::size_t>(tracks), -1);
  std::vector<int> local_col(static_cast<std::size_t>(plots), -1);
  std::vector<int> row_track;
  std::vector<int> col_plot;
  std::vector<AssignmentEdge> edges;
  std::vector<AssignmentEdge> alternative_edges;
  std::vector<char> ambiguous_col;
  for (std::size_t begin = 0; begin < order.size();) {
    std::size_t end = begin;
    while (end < order.size() && root_of_pair[order[end]] == root_of_pair[order[begin]]) ++end;
    ++result.clusters;
    if (end - begin == 1) {
      // A lone pair: taking it (d² ≤ gate) is never worse than two misses.
      const GatedPair& p = pairs[order[begin]];
      if (p.distance2 < miss_cost) {
        result.plot_of_track[static_cast<std::size_t>(p.track)] = p.plot;
        result.track_of_plot[static_cast<std::size_t>(p.plot)] = p.track;
      }
      result.largest_cluster = std::max(result.largest_cluster, 2);
      begin = end;
      continue;
    }
    row_track.clear();
    col_plot.clear();
    edges.clear();
    for (std::size_t k = begin; k < end; ++k) {
      const GatedPair& p = pairs[order[k]];
      int& row = local_row[static_cast<std::size_t>(p.track)];
      if (row < 0) {
        row = static_cast<int>(row_track.size());
        row_track.push_back(p.track);
      }
      int& col = local_col[static_cast<std::size_t>(p.plot)];
      if (col < 0) {
        col = static_cast<int>(col_plot.size());
        col_plot.push_back(p.plot);
      }
      edges.push_back({row, col, p.distance2});
    }
    const auto rows = static_cast<int>(row_track.size());
    const auto cols = static_cast<int>(col_plot.size());
    const std::vector<int> chosen = SolveSparseAssignment(rows, cols, edges, miss_cost);
    for (std::size_t r = 0; r < chosen.size(); ++r) {
      if (chosen[r] < 0) continue;
      const int track = row_track[r];
      const int plot = col_plot[static_cast<std::size_t>(chosen[r])];
      result.plot_of_track[static_cast<std::size_t>(track)] = plot;
      result.track_of_plot[static_cast<std::size_t>(plot)] = track;
    }
    if (ambiguity_margin > 0.0 && rows >= 2) {
      FlagAmbiguousPairs(rows, cols, edges, chosen, miss_cost, ambiguity_margin, alternative_edges,
                         ambiguous_col);
      for (int c = 0; c < cols; ++c) {
        if (ambiguous_col[static_cast<std::size_t>(c)]) {
          result.ambiguous_plot[static_cast<std::size_t>(col_plot[static_cast<std::size_t>(c)])] =
              1;
        }
      }
    }
    result.largest_cluster =
        std::max(result.largest_cluster, static_cast<int>(row_track.size() + col_plot.size()));
    for (const int t : row_track) local_row[static_cast<std::size_t>(t)] = -1;
    for (const int p : col_plot) local_col[static_cast<std::size_t>(p)] = -1;
    begin = end;
  }
  return result;
}

}  // namespace wellclear::tracking
