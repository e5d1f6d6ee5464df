#pragma once
// α-Lipschitz smoothing of a size field on the lattice (Quadros et al., IMR 2004,
// §3 and §9): afterwards |s_i − s_j| ≤ α |p_i − p_j| on every face pair (i, j) of the
// solid's leaves. The paper's digital filters first, a round at a time:
//  - a median filter (round 1 only, `median_passes` sweeps): s_n ← the lower median of
//    s_n and its face neighbours' sizes — removes isolated outliers, small ones too;
//  - `mean_sweeps` mean sweeps: s_n ← min(s_n, mean of its neighbours) — the paper's
//    constraint that a mean above s_n leaves s_n alone, so only lowers;
// until no pair violates (checked after each round) or `max_rounds` rounds. The filters
// converge slowly where a small size sits in a large field (the cone a small size needs
// grows with (S − s) / α), so if pairs still violate, a final exact step: the min-plus
// front s_j ← min(s_j, s_i + α l_ij) from the smallest sizes out (Dijkstra), which only
// lowers sizes and guarantees the bound. Sweeps are Jacobi (each reads the previous one),
// so results do not depend on the thread count.
// Solid leaves only take part; other entries of `size` are left untouched.
#include <cstdint>
#include <utility>
#include <vector>

#include "core/types.hpp"
#include "sizing/lattice.hpp"

namespace octometric::sizing {

/// The face pairs of the lattice between two solid leaves, as adjacency lists (CSR).
struct LatticeGraph {
  std::vector<std::pair<Index, Index>> pairs;  ///< solid–solid pairs of the lattice, i < j
  std::vector<double> length;                  ///< per pair: |p_i − p_j|
  std::vector<Index> offset;                   ///< #leaves + 1
  std::vector<Index> neighbour;                ///< neighbours of leaf n in [offset[n], offset[n+1])
  std::vector<Index> pair_of;                  ///< the pair of each neighbour entry

  Index size() const { return Index(offset.size()) - 1; }
};
LatticeGraph solid_graph(const Lattice& lattice);

struct FilterSchedule {
  int median_passes = 1;  ///< median sweeps in round 1
  int mean_sweeps = 2;    ///< mean sweeps per round
  int max_rounds = 20;    ///< 0: the exact step alone
};

struct LipschitzReport {
  Index pairs = 0;                     ///< solid face pairs checked
  Index violations_before = 0;         ///< pairs above the bound on input
  double worst_ratio_before = 0;       ///< max |s_i − s_j| / (α l_ij) on input
  int rounds = 0;                      ///< filter rounds run
  int sweeps = 0;                      ///< median + mean sweeps run
  Index violations_after_filters = 0;  ///< pairs above the bound after the filters
  bool exact_step = false;             ///< the min-plus front was needed
  Index exact_lowered = 0;             ///< sizes it lowered
  Index violations_after = 0;          ///< 0 by construction (checked)
  double mean_drop = 0;                ///< mean of (input − output) / input over solid leaves
  double largest_drop = 0;             ///< largest (input − output) / input
  double seconds = 0;
};

/// Pairs with max(s_i, s_j) > min(s_i, s_j) + α l_ij; `worst_ratio` (if given) receives the
/// largest |s_i − s_j| / (α l_ij). O(#pairs), parallel.
Index count_lipschitz_violations(const LatticeGraph& graph, const std::vector<double>& size,
                                 double alpha, double* worst_ratio = nullptr);

/// The exact step alone: s_j ← min over paths of s_i + α · (path length), by a Dijkstra
/// front. Returns the number of sizes lowered. O(n log n).
Index lipschitz_front(const LatticeGraph& graph, std::vector<double>& size, double alpha);

/// Smooths `size` (per leaf of `lattice`; finite and > 0 at solid leaves) in place until
/// it is α-Lipschitz on every solid face pair. An input with no violation is returned
/// unchanged. Never raises a size above the input's largest solid size. `graph`, the
/// solid_graph of `lattice`, saves building it (null: built).
LipschitzReport make_lipschitz(const Lattice& lattice, std::vector<double>& size, double alpha,
                               const FilterSchedule& schedule = {},
                               const LatticeGraph* graph = nullptr);

}  // namespace octometric::sizing
