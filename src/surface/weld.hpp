#pragma once
// Vertex welding: vertices closer than `tolerance` (absolute, world units; distance <=
// tolerance) become one; the relation is closed transitively (a chain of close vertices
// is one cluster). Tolerance 0 welds exactly equal positions only (-0 == +0).
// Deterministic: clusters do not depend on vertex or triangle order, and the
// representative of a cluster (whose position it keeps) is its lowest-index vertex;
// welded vertices keep the order of their representatives. Only vertices used by a
// triangle take part; unused and non-finite ones are never merged, unused ones dropped.
// Triangles are re-indexed, not removed (collapsed ones are remove_degenerate_triangles'
// job). O(#V) expected: exact duplicates first (hash of the coordinates), then a hash
// grid of cell = 8 × tolerance on the distinct positions, looking into a neighbour cell
// only from within the tolerance of its boundary. Expected means tolerance well below
// the edge lengths (the intended use): k distinct vertices crowded within 8 tolerances
// cost O(k²).
#include <vector>

#include "surface/triangle_mesh.hpp"

namespace octometric::surface {

struct WeldResult {
  TriangleMesh mesh;           ///< welded mesh (unreferenced vertices dropped)
  std::vector<Index> old2new;  ///< #V_in: index of each input vertex in mesh.V (-1: dropped)
  Index merged = 0;            ///< used input vertices merged into another one
};

WeldResult weld_vertices(const TriangleMesh& mesh, double tolerance);

}  // namespace octometric::surface
