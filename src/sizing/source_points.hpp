#pragma once
// Source points of Quadros's sizing (Quadros et al., IMR 2004, §7, Fig. 11): a
// centre c, a size s at c, a scope (radius of influence) and a local sizing function f
// giving the size at distance d ≤ scope from c. Three types, each its own sizing function
// in Eq. 12:
//  - skeleton: the kept (unpruned) medial cells of the skeleton stage, at their leaf
//    centres, s = τ / cells_across with τ the cell's own thickness estimate
//    (Skeleton::cell_thickness), scope = skeleton_scope · τ/2. The paper's skeleton is a
//    surface one (s = scope = the medial radius); the volume reading is ours: τ/2 is the
//    medial ball's radius, and cells_across elements across the thickness as in Tchon;
//  - curvature (Eq. 11): at every vertex of the patch-split mesh, h = 2 R_min sin(θ/2),
//    R_min = 1 / |κ1|, scope = curvature_scope · h. The paper places samples only where
//    the facets' normals turn; here a vertex whose h is not below d_max (flat or nearly
//    so) gives no source — its truncated size would be d_max and would only pull the
//    curvature function up near real curvature;
//  - curve length (§5.4, §7): the feature curves (chains of feature edges between corners,
//    or closed loops, as surface::count_feature_curves counts them), s = L / divisions
//    (the paper: L/2), at max(divisions, ⌈L / s⌉) points equally spaced in arc length
//    (midpoints of equal pieces) so that neighbouring points are never more than s apart,
//    scope = curve_scope · s.
// Every size is truncated to [d_min, d_max] (end of §7); scopes of curvature and curve
// sources follow the truncated size (so no scope exceeds the factor times d_max), the
// skeleton scope follows the geometry (τ). f is linear (Fig. 11):
// f(d) = s (1 − end_factor · d / scope).
// The paper's fourth type (curve curvature) is not implemented.
// Every function returns its sources sorted by sort_sources, so the result depends on the
// positions only, not on vertex, triangle or leaf order.
#include <cstdint>
#include <vector>

#include "core/types.hpp"
#include "curvature/vertex_curvature.hpp"
#include "octree/build_octree.hpp"
#include "sizing/quadros_options.hpp"
#include "skeleton/build_skeleton.hpp"
#include "surface/features.hpp"
#include "surface/triangle_mesh.hpp"

namespace octometric::sizing {

enum class SourceType : std::uint8_t { skeleton = 0, curvature = 1, curve = 2 };
inline constexpr int kSourceTypes = 3;
const char* to_string(SourceType t);  ///< "skeleton", "curvature", "curve"

struct SourcePoint {
  Vec3 centre = Vec3::Zero();
  double size = 0;   ///< s at the centre, in [d_min, d_max]
  double scope = 0;  ///< radius of influence (world), > 0
  SourceType type = SourceType::skeleton;
};

/// The local sizing function of Fig. 11 at distance d from the centre (d ≤ scope).
inline double local_size(const SourcePoint& p, double distance, double end_factor) {
  return p.size * (1 - end_factor * distance / p.scope);
}

/// d_min and d_max in force (world units).
struct SizeBounds {
  double d_min = 0, d_max = 0;
};
/// options.d_min / d_max, or the octree's h_min / h_max where 0. Throws BadOption if the
/// resolved d_min exceeds d_max.
SizeBounds resolve_bounds(const QuadrosOptions& options, const octree::Octree& octree);

/// Orders by (type, centre x, y, z, size, scope): a fixed order for Eq. 12's sums.
void sort_sources(std::vector<SourcePoint>& sources);

/// Skeleton sources of the kept maximal cells of `skeleton` (built on `octree`).
std::vector<SourcePoint> skeleton_sources(const octree::Octree& octree,
                                          const skeleton::Skeleton& skeleton,
                                          const QuadrosOptions& options, SizeBounds bounds);

/// Curvature sources at the vertices of `split` (the patch-split mesh; `curvature` per
/// split vertex). Vertices with a non-finite curvature are skipped.
std::vector<SourcePoint> curvature_sources(const surface::TriangleMesh& split,
                                           const curvature::VertexCurvature& curvature,
                                           const QuadrosOptions& options, SizeBounds bounds);

/// Curve-length sources along the feature curves of `features` (edges of `mesh`, the
/// prepared surface). `curves`, if given, receives the number of curves. O(#E log #E).
std::vector<SourcePoint> curve_sources(const surface::TriangleMesh& mesh,
                                       const surface::FeatureEdges& features,
                                       const QuadrosOptions& options, SizeBounds bounds,
                                       Index* curves = nullptr);

}  // namespace octometric::sizing
