#pragma once

// Optimal assignment on a sparse cost matrix, and global nearest neighbour
// (GNN) association built on it.
//
// The problem: rows (tracks) and columns (plots); only some row–column pairs
// are allowed (the gated ones), each with a cost. Choose a set of pairs, each
// row and column used at most once, minimising
//
//   Σ cost(chosen pairs) + miss_cost × (rows left without a column).
//
// It is solved exactly as a rectangular linear assignment problem in which
// every row also owns a private "miss" column of cost miss_cost (so a
// complete row assignment always exists), by successive shortest augmenting
// paths with dual potentials — the Hungarian method in the form of Jonker &
// Volgenant (1987) and Crouse (2016, IEEE TAES 52(4)) — with Dijkstra's search
// over the allowed pairs only (a binary heap instead of a scan of all
// columns). An augmentation costs O(E log V) over the part of the graph it
// reaches; the whole solve is O(R · E log V) at worst.
//
// GNN splits the gating graph into connected components first (union–find);
// the components are independent problems, mostly one track and one plot.
//
// Ambiguity: where two tracks are too close to tell apart (two targets
// crossing), the optimal assignment is a coin toss, and a wrong one pulls both
// tracks toward the other target — the start of an identity swap. With a
// margin m > 0, a chosen pair (t, p) whose plot also gates with another track
// is tested: the component is solved again with (t, p) forbidden, and if that
// best alternative gives p to another track at a total cost less than m
// above the optimum, the pair is ambiguous — the optimum is less than e^(m/2)
// times more likely than a hypothesis in which another track has the plot
// (the cost d² is −2 ln of the Gaussian likelihood up to a constant).

#include <span>
#include <vector>

#include "wellclear/tracking/gating.hpp"

namespace wellclear::tracking {

/// One allowed pair: row, column, cost (any finite real).
struct AssignmentEdge {
  int row = 0;
  int col = 0;
  double cost = 0.0;
};

/// The column chosen for each row, −1 for a miss. Preconditions
/// (std::invalid_argument): indices in range, finite costs and miss_cost.
/// Duplicate edges are allowed (the cheaper one counts).
std::vector<int> SolveSparseAssignment(int rows, int cols, std::span<const AssignmentEdge> edges,
                                       double miss_cost);

/// Total cost of an assignment as defined above, O(edges + rows).
double AssignmentCost(std::span<const int> col_of_row, std::span<const AssignmentEdge> edges,
                      double miss_cost);

/// The outcome of GNN association.
struct Association {
  std::vector<int> plot_of_track;  ///< −1: the track got no plot
  std::vector<int> track_of_plot;  ///< −1: the plot is free (may start a track)
  /// 1 where the plot's pair is ambiguous (see above): the plot is explained
  /// by a track but should update none.
  std::vector<char> ambiguous_plot;
  int clusters = 0;         ///< connected components with at least one pair
  int largest_cluster = 0;  ///< tracks + plots of the largest component
};

/// GNN over gated pairs, cost d² per pair; a track without a plot costs
/// miss_cost (use the gate: any gated pair is then worth taking). Each
/// connected component of the gating graph is solved optimally on its own.
/// ambiguity_margin > 0 flags ambiguous pairs (see above); 0 does not test.
Association AssociateGlobalNearestNeighbour(int tracks, int plots, std::span<const GatedPair> pairs,
                                            double miss_cost, double ambiguity_margin = 0.0);

}  // namespace wellclear::tracking
