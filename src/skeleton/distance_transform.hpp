#pragma once
// The chessboard distance transform on the octree (Tchon §2.3):
//   δ⁰_i = half the cell size for interior and boundary cells, 0 for exterior cells,
//   δ_i  = δ⁰_i + min_{j ∈ N_v(i)} (δ⁰_j + δ_j),
// with exterior cells held at δ = 0 (they are outside: their own update would only
// matter for an exterior cell walled in by the solid). That is a shortest-path problem
// on the vertex-adjacency graph with edge weight δ⁰_i + δ⁰_j and the exterior as source,
// solved here in one Dijkstra sweep: O(E log n). The paper's fixed-point iteration is
// kept beside it for tests and the benchmark.
//
// Distances are integers in half-units (half the finest cell, unit / 2): every δ⁰ is a
// power of two there, so both algorithms compute exact integers and agree bit for bit;
// world distance = value × unit / 2.
#include <cstdint>
#include <vector>

#include "octree/build_octree.hpp"
#include "skeleton/cell_graph.hpp"

namespace octometric::skeleton {

/// δ⁰ of a leaf at `level` in half-units: 2^(kMaxLevel − level).
inline std::int64_t half_size(int level) {
  return std::int64_t(1) << (octree::kMaxLevel - level);
}

/// δ per node of `graph` (half-units), by one Dijkstra sweep from the exterior. Nodes no
/// path reaches (impossible in a tree built by build_octree: the root's faces are
/// exterior) get INT64_MAX. Serial; ties popped in node order, so deterministic.
std::vector<std::int64_t> chessboard_distance(const octree::Octree& octree, const CellGraph& graph);

/// The same δ by the paper's iteration (Jacobi sweeps of the update above, in parallel,
/// from δ = δ⁰ until nothing changes). `sweeps` receives the number of sweeps.
/// O(n · sweeps); for tests and the benchmark.
std::vector<std::int64_t> chessboard_distance_iterative(const octree::Octree& octree,
                                                        const CellGraph& graph, int& sweeps);

}  // namespace octometric::skeleton
