#pragma once
// The points the size functions are evaluated at: the octree's leaf centres (Zhu's
// background grid, Quadros's lattice nodes), with each leaf's edge and class, and the
// face-neighbour pairs the Lipschitz filter and its check run over.
#include <utility>
#include <vector>

#include "core/types.hpp"
#include "octree/build_octree.hpp"

namespace octometric::sizing {

struct Lattice {
  std::vector<Vec3> point;                     ///< leaf centres (world)
  std::vector<double> cell;                    ///< leaf edge length (world)
  std::vector<char> solid;                     ///< 1 for boundary and interior leaves
  std::vector<std::pair<Index, Index>> pairs;  ///< face neighbours, i < j, sorted
};

/// The lattice of `octree`'s leaves. O(n log n), deterministic.
Lattice make_lattice(const octree::Octree& octree);

}  // namespace octometric::sizing
