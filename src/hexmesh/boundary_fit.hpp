#pragma once
// Projection of a hex mesh's boundary onto the input surface, with its sharp features
// captured (doc/hexmesh.md, "Body-fitted mesh"):
//  0. with the surface's patches (the regions between sharp curves), each boundary quad
//     takes the patch of the surface point closest to its centre, and a vertex all of
//     whose quads took one patch keeps to that patch (its own BVH), so that no face folds
//     over a sharp edge by a vertex projected onto the far side;
//  1. every boundary vertex moves to its closest surface point (its patch's, if it has
//     one) among the triangles facing the way its quads do (within 3 mean edge lengths;
//     the plain closest point if none): on a wall thinner than the mesh a vertex lands on
//     its own side, not on the far face; the optimiser's projector does the same;
//  2. each feature corner takes the nearest boundary vertex not yet taken, which is put
//     on it and fixed;
//  3. each feature curve takes a chain of boundary edges between its two corners' vertices
//     (a closed loop: from the vertex nearest its start, through the one nearest its
//     middle, and back), the shortest path in the boundary's edge graph whose edges cost
//     their length plus 4 × the distance of their far end from the curve, through
//     vertices that are neither corners nor on another curve and lie within 2 mean
//     boundary edge lengths of the curve, and never along a second side of the quad the
//     last step ran along (that face would get three vertices on the curve, a straight
//     angle, and flatten: validity before features); the chain's vertices move onto the
//     curve and keep to it. A curve without such a chain is not captured (counted, with
//     length).
// The roles and the projector are what the optimiser (hex_optimize.hpp) keeps the
// vertices to: interior free, surface on the surface, curve on its curve, corner fixed.
#include <memory>
#include <vector>

#include "hexmesh/feature_curves.hpp"
#include "hexmesh/hex_mesh.hpp"
#include "hexmesh/hex_optimize.hpp"
#include "spatial/triangle_bvh.hpp"

namespace octometric::hexmesh {

/// The surface cut into its patches, one BVH each (what a patch's vertices keep to).
struct PatchSurfaces {
  std::vector<Index> tri2patch;  ///< of the whole surface
  std::vector<std::unique_ptr<surface::TriangleMesh>> mesh;
  std::vector<std::unique_ptr<spatial::TriangleBVH>> bvh;
};
/// O(#F log #F).
PatchSurfaces patch_surfaces(const surface::TriangleMesh& surface, const surface::Patches& patches);

struct BoundaryFit {
  std::vector<VertexRole> role;     ///< #V
  std::vector<Index> curve;         ///< #V: the curve a curve vertex keeps to, else -1
  std::vector<Index> patch;         ///< #V: the patch a surface vertex keeps to, else -1
  std::vector<Vec3> normal;         ///< #V: a boundary vertex's outward normal (its quads')
  double reach = 0;                 ///< how far facing triangles are sought
  std::vector<Index> corner_of;     ///< #V: the feature corner a fixed vertex sits on, else -1
  std::vector<char> captured;       ///< per curve: a chain was found
  std::vector<char> dropped_curve;  ///< per curve: released after all (body_fit.hpp)
  Index released_vertices = 0;      ///< curve and corner vertices released (body_fit.hpp)
  Index freed_vertices = 0;         ///< boundary vertices set free, off the surface (body_fit.hpp)
  Index boundary_vertices = 0;
  Index corners = 0, corners_captured = 0;
  Index curves = 0, curves_captured = 0;
  double curves_length = 0, missed_length = 0;  ///< total and not captured
  double largest_move = 0;                      ///< the longest projection of a vertex, absolute
};

/// Projects `mesh`'s boundary (quads with one hex) onto the surface of `bvh` and captures
/// `features` as described above (`patches` may be null: no step 0). Deterministic.
BoundaryFit fit_boundary(HexMesh& mesh, const spatial::TriangleBVH& bvh, const FeatureSet& features,
                         const PatchSurfaces* patches);

/// Keeps vertices to what fit_boundary assigned: the surface by the BVH's closest point,
/// a curve by its polyline's. Thread-safe.
class SurfaceProjector final : public VertexProjector {
 public:
  SurfaceProjector(const spatial::TriangleBVH& bvh, const FeatureSet& features,
                   const BoundaryFit& fit, const PatchSurfaces* patches)
      : bvh_(bvh), features_(features), fit_(fit), patches_(patches) {}
  Vec3 project(Index vertex, const Vec3& p) const override;
  /// For a surface vertex, the plane of the triangle its projection lands on (one
  /// projection); for a curve vertex, VertexProjector's differences.
  Mat3 tangents(Index vertex, const Vec3& p, int dims, double step) const override;

 private:
  const spatial::TriangleBVH& surface_tree(Index vertex) const;
  spatial::MeshPoint surface_point(Index vertex, const Vec3& p) const;
  const spatial::TriangleBVH& bvh_;
  const FeatureSet& features_;
  const BoundaryFit& fit_;
  const PatchSurfaces* patches_;
};

}  // namespace octometric::hexmesh
