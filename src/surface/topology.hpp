#pragma once
// Topology report of a triangle mesh: the defects a meshing user needs to know about.
#include <vector>

#include "surface/triangle_mesh.hpp"

namespace octometric::surface {

struct ComponentReport {
  Index triangles = 0;
  Index vertices = 0;
  Index open_edges = 0;
  bool closed = false;       ///< no open edge, no non-manifold edge
  bool orientable = true;    ///< a consistent orientation exists (manifold part)
  int genus = -1;            ///< (2 - χ) / 2 for closed orientable components, else -1
  double signed_volume = 0;  ///< positive when oriented outward (closed components)
};

struct TopologyReport {
  Index components = 0;           ///< edge-connected components of triangles
  Index open_edges = 0;           ///< edges used by exactly one triangle
  Index nonmanifold_edges = 0;    ///< edges used by more than two triangles
  Index nonmanifold_vertices = 0; ///< vertices whose triangle fan is not one disk/half-disk
  Index inconsistent_edges = 0;   ///< manifold edges whose two triangles disagree
  Index unreferenced_vertices = 0;
  std::vector<ComponentReport> component;  ///< one per component, ordered by lowest triangle
  std::vector<Index> tri2component;        ///< #F
};

TopologyReport analyze_topology(const TriangleMesh& mesh);

/// Flips triangles so that each manifold, orientable component is consistently
/// oriented, and closed components enclose positive volume (nested shells are oriented
/// by their own volume, each outward). Returns the number of triangles flipped.
Index orient_consistently(TriangleMesh& mesh);

}  // namespace octometric::surface
