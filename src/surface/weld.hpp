#pragma once
// Vertex welding: vertices closer than `tolerance` (absolute, world units) become one.
// Deterministic: the result does not depend on thread count, and the representative of
// a cluster is its lowest-index vertex. O(#V) expected with a hash grid of cell = tolerance.
#include <vector>

#include "surface/triangle_mesh.hpp"

namespace octometric::surface {

struct WeldResult {
  TriangleMesh mesh;          ///< welded mesh (unreferenced vertices dropped)
  std::vector<Index> old2new;  ///< #V_in: index of each input vertex in mesh.V (-1: dropped)
  Index merged = 0;           ///< input vertices merged into another one
};

WeldResult weld_vertices(const TriangleMesh& mesh, double tolerance);

}  // namespace octometric::surface
