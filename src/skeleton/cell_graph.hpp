#pragma once
// The graph the skeleton stage works on: the solid's leaves (interior and boundary, the
// "nodes") and, for each, its vertex neighbours (N_v, 26-connectivity at any level) that
// are nodes too, in CSR form. Exterior neighbours are not listed; a flag per node says
// whether it has one (the sources of the distance transform). Face neighbours (N_f, for
// the thickness Laplacian) are the listed neighbours for which shares_face() holds.
#include <cstdint>
#include <span>
#include <vector>

#include "octree/build_octree.hpp"

namespace octometric::skeleton {

struct CellGraph {
  std::vector<Index> leaf;             ///< leaf id of each node, ascending
  std::vector<Index> node;             ///< per leaf: its node id, or -1 (exterior)
  std::vector<std::int64_t> offsets;   ///< #nodes + 1
  std::vector<Index> neighbour;        ///< node ids, ascending per node
  std::vector<char> touches_exterior;  ///< per node: some vertex neighbour is exterior

  Index size() const { return Index(leaf.size()); }
  std::span<const Index> of(Index n) const {
    return {neighbour.data() + offsets[size_t(n)],
            size_t(offsets[size_t(n) + 1] - offsets[size_t(n)])};
  }
};

/// Builds the graph of `octree`'s interior and boundary leaves. Neighbour searches run in
/// parallel over fixed blocks of leaves: the result does not depend on the thread count.
CellGraph build_cell_graph(const octree::Octree& octree);

/// Closed boxes of two disjoint leaves share a face (a 2D patch), not just an edge or a
/// corner.
bool shares_face(const octree::Octant& a, const octree::Octant& b);

}  // namespace octometric::skeleton
