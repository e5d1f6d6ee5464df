#pragma once
// Curvature tensor estimation after Rusinkiewicz, "Estimating Curvatures and Their
// Derivatives on Triangle Meshes" (3DPVT 2004): a second fundamental form per triangle
// fitted to the normal differences along its edges, rotated into each vertex's tangent
// frame and averaged with Voronoi-area weights; eigen-decomposed per vertex.
// Sign convention: a sphere with outward normals has k1 = k2 = +1/r.
// Precondition: mesh already split along feature edges (surface::split_patches), so no
// tensor is averaged across a sharp edge. O(#F). Deterministic for any thread count.
#include "curvature/vertex_curvature.hpp"
#include "surface/triangle_mesh.hpp"

namespace octometric::curvature {

struct Options {
  /// Rings of neighbours over which per-vertex tensors are averaged after the
  /// per-triangle estimate (0: the estimate of the paper, 1+: smoother on noisy meshes).
  int smoothing_rings = 0;
  void validate() const;
};

VertexCurvature estimate_curvatures(const surface::TriangleMesh& mesh,
                                    const Options& options = {});

}  // namespace octometric::curvature
