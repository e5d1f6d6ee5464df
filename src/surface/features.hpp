#pragma once
// Sharp feature edges and the patches they bound (doc/design.md §1): an interior
// edge is sharp when the angle between its two triangles' normals exceeds the threshold;
// open and non-manifold edges are always feature edges. Patches are the classes of
// triangles connected across non-feature edges. Everything here is O(#V + #F).
#include <vector>

#include "surface/triangle_mesh.hpp"

namespace octometric::surface {

struct FeatureEdges {
  Edges edges;                    ///< #E by 2 vertex indices (v0 < v1), sorted
  std::vector<double> angle_deg;  ///< #E dihedral (normal) angle, 180 for open/non-manifold
};

/// The edges whose dihedral angle exceeds `angle_threshold` (radians; the angles returned
/// are degrees). The angle of an inconsistently oriented pair is measured as if it were
/// consistent (one normal reversed), so orientation defects do not show up as creases.
FeatureEdges find_feature_edges(const TriangleMesh& mesh, double angle_threshold);

/// Number of feature curves: maximal chains of feature edges between corners (vertices
/// whose feature-edge degree is not 2), plus closed loops without a corner. A box has
/// 12 whatever its tessellation.
Index count_feature_curves(const TriangleMesh& mesh, const FeatureEdges& features);

struct Patches {
  Index count = 0;
  std::vector<Index> tri2patch;  ///< #F, patches numbered in order of their lowest triangle
};

/// Flood fill across manifold edges that are not in `features` (any sorted-or-not list
/// of edges with v0 < v1 or v0 > v1). Non-manifold edges never join patches.
Patches segment_patches(const TriangleMesh& mesh, const FeatureEdges& features);

/// The mesh cut open along patch boundaries: a vertex shared by k patches becomes k
/// vertices, so per-vertex quantities never mix patches. Triangles keep their order;
/// split vertices are ordered by (original vertex, patch), so a vertex in one patch keeps
/// its relative order; unreferenced vertices (k = 0) are dropped.
struct PatchSplit {
  TriangleMesh mesh;                ///< same #F, split vertices
  std::vector<Index> split2vertex;  ///< #V_split: original vertex of each split vertex
};

PatchSplit split_patches(const TriangleMesh& mesh, const Patches& patches);

}  // namespace octometric::surface
