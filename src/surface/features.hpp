#pragma once
// Sharp feature edges and the patches they bound (DESIGN.md stage 1): an interior
// edge is sharp when the angle between its two triangles' normals exceeds the threshold;
// open and non-manifold edges are always feature edges. Patches are the classes of
// triangles connected across non-feature edges.
#include <vector>

#include "surface/triangle_mesh.hpp"

namespace octometric::surface {

struct FeatureEdges {
  Edges edges;                 ///< #E by 2 vertex indices (v0 < v1), sorted
  std::vector<double> angle_deg;  ///< #E dihedral (normal) angle, 180 for open/non-manifold
};

FeatureEdges find_feature_edges(const TriangleMesh& mesh, double angle_threshold_deg);

struct Patches {
  Index count = 0;
  std::vector<Index> tri2patch;  ///< #F, patches numbered in order of their lowest triangle
};

Patches segment_patches(const TriangleMesh& mesh, const FeatureEdges& features);

/// The mesh cut open along patch boundaries: a vertex shared by k patches becomes k
/// vertices, so per-vertex quantities never mix patches. Triangles keep their order.
struct PatchSplit {
  TriangleMesh mesh;               ///< same #F, split vertices
  std::vector<Index> split2vertex;  ///< #V_split: original vertex of each split vertex
};

PatchSplit split_patches(const TriangleMesh& mesh, const Patches& patches);

}  // namespace octometric::surface
