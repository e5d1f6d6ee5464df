#pragma once
// Topology report of a triangle mesh: the defects a meshing user needs to know about.
// Definitions (the ones doc/surface.md reports against): an open edge is used by exactly one
// triangle, a non-manifold edge by more than two, an inconsistent edge is a manifold
// edge whose two triangles traverse it in the same direction.
// Precondition of everything here: indices in [0, #V); triangles with a repeated index
// are tolerated but meaningless (run remove_degenerate_triangles first).
// Complexity O(#V + #F): edges are bucketed by their lowest vertex, never hashed in a map.
#include <vector>

#include "surface/triangle_mesh.hpp"

namespace octometric::surface {

/// Undirected edges of a mesh and the triangles using each, in CSR form. A half-edge
/// h = 3 f + c runs from F(f, c) to F(f, (c + 1) % 3).
struct MeshEdges {
  Edges edges;                   ///< #E by 2 (v0 < v1), sorted lexicographically
  std::vector<Index> offsets;    ///< #E + 1
  std::vector<Index> halfedges;  ///< half-edges of edge e: [offsets[e], offsets[e+1]), ascending
  std::vector<Index> halfedge2edge;  ///< 3 #F: edge of each half-edge
  std::vector<Index> mate;           ///< 3 #F: other half-edge of a manifold edge (2 uses), else -1

  Index num_edges() const { return static_cast<Index>(edges.rows()); }
  Index valence(Index e) const { return offsets[e + 1] - offsets[e]; }
};

MeshEdges mesh_edges(const TriangleMesh& mesh);

struct ComponentReport {
  Index triangles = 0;
  Index vertices = 0;
  Index open_edges = 0;
  bool closed = false;     ///< no open edge, no non-manifold edge
  bool orientable = true;  ///< a consistent orientation exists (manifold part)
  /// (2 - χ) / 2 for closed orientable components, else -1. χ = V - E + F with V counted
  /// as vertex fans, so a component pinched at a vertex gets the genus of the surface
  /// unpinched there (the count is an integer either way).
  int genus = -1;
  double signed_volume = 0;  ///< positive when oriented outward (meaningful when closed)
};

struct TopologyReport {
  Index components = 0;         ///< edge-connected components of triangles
  Index open_edges = 0;         ///< edges used by exactly one triangle
  Index nonmanifold_edges = 0;  ///< edges used by more than two triangles
  /// Vertices whose triangles, joined across the manifold edges around the vertex, form
  /// more than one fan (two cones touching at a tip; also the ends of non-manifold edges).
  Index nonmanifold_vertices = 0;
  Index inconsistent_edges = 0;  ///< manifold edges whose two triangles disagree
  Index unreferenced_vertices = 0;
  std::vector<ComponentReport> component;  ///< one per component, ordered by lowest triangle
  std::vector<Index> tri2component;        ///< #F
};

TopologyReport analyze_topology(const TriangleMesh& mesh);

/// Flips triangles so that each manifold, orientable component is consistently
/// oriented and every closed component faces away from the material: outward when it is
/// nested in an even number of other closed components (0: an outer skin), inward when
/// odd (a cavity wall). Nested means entirely inside (every sampled vertex, by exact
/// winding numbers); a part that crosses another (an overlapping assembly part) is not
/// nested. So a sphere inside a hollow shell comes out as skin +, cavity −, sphere +.
/// Orientation propagates across manifold edges only, from the lowest triangle of each
/// region; an open region keeps the orientation of the majority of its triangles (ties:
/// of its lowest triangle). Deterministic.
/// Returns the number of triangles flipped.
Index orient_consistently(TriangleMesh& mesh);

}  // namespace octometric::surface
