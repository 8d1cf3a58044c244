#include "wellclear/tracking/gating.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>

#include "wellclear/tracking/kalman.hpp"

namespace wellclear::tracking {
namespace {

// Cells are addressed by (row, column) packed row-major into one integer so
// the cells of one box row are a contiguous key range of the sorted plots.
constexpr std::int64_t kCellLimit = (std::int64_t{1} << 30) - 1;

std::int64_t CellIndex(double coordinate, double cell_m) {
  const double c = std::floor(coordinate / cell_m);
  return static_cast<std::int64_t>(
      std::clamp(c, static_cast<double>(-kCellLimit), static_cast<double>(kCellLimit)));
}

std::int64_t CellKey(std::int64_t row, std::int64_t column) {
  return (row + kCellLimit) * (2 * kCellLimit + 1) + (column + kCellLimit);
}

struct BinnedPlot {
  std::int64_t key;
  int plot;
  bool operator<(const BinnedPlot& other) const {
    return key != other.key ? key < other.key : plot < other.plot;
  }
};

void TestPair(const GaussianPoint& track, int track_index, const GaussianPoint& plot,
              int plot_index, double gate, std::vector<GatedPair>& out) {
  const Vec2 nu = plot.position - track.position;
  const double d2 = MahalanobisSquared(nu, track.covariance + plot.covariance);
  if (d2 <= gate) out.push_back({track_index, plot_index, d2});
}

}  // namespace

std::vector<GatedPair> FindGatedPairs(std::span<const GaussianPoint> tracks,
                                      std::span<const GaussianPoint> plots, double gate,
                                      const GridOptions& options) {
  if (!(gate >= 0.0) || !(options.cell_m >= 0.0)) {
    throw std::invalid_argument("tracking::FindGatedPairs: needs gate >= 0 and cell_m >= 0");
  }
  std::vector<GatedPair> out;
  if (tracks.empty() || plots.empty()) return out;

  double max_rxx = 0.0;
  double max_ryy = 0.0;
  for (const GaussianPoint& p : plots) {
    max_rxx = std::max(max_rxx, p.covariance(0, 0));
    max_ryy = std::max(max_ryy, p.covariance(1, 1));
  }
  std::vector<Vec2> half_width(tracks.size());
  for (std::size_t i = 0; i < tracks.size(); ++i) {
    const Mat2& P = tracks[i].covariance;
    half_width[i] =
        Vec2(std::sqrt(gate * (P(0, 0) + max_rxx)), std::sqrt(gate * (P(1, 1) + max_ryy)));
  }

  double cell_m = options.cell_m;
  if (cell_m == 0.0) {
    std::vector<double> widths(tracks.size());
    for (std::size_t i = 0; i < tracks.size(); ++i) widths[i] = half_width[i].maxCoeff();
    auto middle = widths.begin() + static_cast<std::ptrdiff_t>(widths.size() / 2);
    std::nth_element(widths.begin(), middle, widths.end());
    cell_m = 2.0 * *middle;
  }
  cell_m = std::max(cell_m, 1e-3);

  std::vector<BinnedPlot> binned(plots.size());
  for (std::size_t j = 0; j < plots.size(); ++j) {
    const Vec2& p = plots[j].position;
    binned[j] = {CellKey(CellIndex(p.y(), cell_m), CellIndex(p.x(), cell_m)), static_cast<int>(j)};
  }
  std::sort(binned.begin(), binned.end());

  const auto n_plots = static_cast<double>(plots.size());
  for (std::size_t i = 0; i < tracks.size(); ++i) {
    const GaussianPoint& track = tracks[i];
    const auto track_index = static_cast<int>(i);
    const std::size_t begin = out.size();
    const Vec2 low = track.position - half_width[i];
    const Vec2 high = track.position + half_width[i];
    const std::int64_t col0 = CellIndex(low.x(), cell_m);
    const std::int64_t col1 = CellIndex(high.x(), cell_m);
    const std::int64_t row0 = CellIndex(low.y(), cell_m);
    const std::int64_t row1 = CellIndex(high.y(), cell_m);
    // A gate wider than the plots are many (a track just started, or coasting
    // long) is cheaper to test against every plot than cell by cell.
    const double cells =
        static_cast<double>(col1 - col0 + 1) * static_cast<double>(row1 - row0 + 1);
    if (cells > n_plots) {
      for (std::size_t j = 0; j < plots.size(); ++j) {
        TestPair(track, track_index, plots[j], static_cast<int>(j), gate, out);
      }
      continue;
    }
    for (std::int64_t row = row0; row <= row1; ++row) {
      const BinnedPlot first{CellKey(row, col0), -1};
      const std::int64_t last_key = CellKey(row, col1);
      for (auto it = std::lower_bound(binned.begin(), binned.end(), first);
           it != binned.end() && it->key <= last_key; ++it) {
        TestPair(track, track_index, plots[static_cast<std::size_t>(it->plot)], it->plot, gate,
                 out);
      }
    }
    std::sort(out.begin() + static_cast<std::ptrdiff_t>(begin), out.end(),
              [](const GatedPair& a, const GatedPair& b) { return a.plot < b.plot; });
  }
  return out;
}

}  // namespace wellclear::tracking
