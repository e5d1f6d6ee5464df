#pragma once
// Curvature tensor estimation after Rusinkiewicz, "Estimating Curvatures and Their
// Derivatives on Triangle Meshes" (3DPVT 2004): a second fundamental form per triangle
// fitted to the normal differences along its edges, rotated into each vertex's tangent
// frame and averaged with mixed Voronoi-area weights (Meyer et al. 2003); eigen-decomposed
// per vertex. Vertex normals use Max's weights (JGT 1999), as in the paper.
// Sign convention: a sphere with outward normals has k1 = k2 = +1/r.
// Precondition: mesh already split along feature edges (surface::split_patches), so no
// tensor is averaged across a sharp edge. Open edges are fine: the one-sided normal of a
// boundary vertex is corrected for its tilt (predicted from the vertex's osculating
// paraboloid, a few fixed-point passes), which removes the O(1) error of κ across the
// boundary. Vertices of no (non-degenerate) triangle get normal 0, k 0 and t 0.
// O(#F) time and memory. Deterministic, bit for bit, for any thread count.
#include "curvature/vertex_curvature.hpp"
#include "surface/triangle_mesh.hpp"

namespace octometric::curvature {

struct Options {
  /// Rings of neighbours over which per-vertex tensors are averaged after the
  /// per-triangle estimate (0: the estimate of the paper, 1+: smoother on noisy meshes):
  /// that many passes of area-weighted 1-ring averaging, each neighbour's tensor carried
  /// into the vertex's tangent frame first.
  int smoothing_rings = 0;
  void validate() const;
};

VertexCurvature estimate_curvatures(const surface::TriangleMesh& mesh, const Options& options = {});

}  // namespace octometric::curvature
