#pragma once
// Zhu's three size functions (Zhu, Blacker & Smith, IMR 2002; doc/design.md
// §6) on the octree's leaves, Zhu's background grid: the sizes on the sources
// (§3, "initialisation") radiated to every solid leaf centre (§4.2, radiate.hpp).
//  - fixed (§2.1.1, §3.1): a constant size on patches, inside a box or at points;
//  - curvature (§2.2.2, §3.2): S = 2 sin(θ/2) / ρ_max per triangle, ρ_max the largest
//    principal |κ| over its corners (the size of a chord turning by θ on a circle of
//    radius 1/ρ); flat triangles and sizes above the limit take the limit;
//  - proximity (§2.2.3, §3.3): S = d_gap / N.
//    Face–face: the gap of a facet is the distance from its centroid along its normal
//    (−n through the solid for side = inside, +n through the void for outside, the
//    smaller for both) to the first triangle hit that shares no vertex with it (a
//    neighbour across a crease is no gap), the paper's "visible facet" read as a ray. A
//    facet longer than kFacetRatio times its gap (and than the octree's h_min) is split at
//    the midpoint of its longest edge and each half measured again, up to kFacetDepth
//    levels (§3.3's refinement, so a slender facet does not spread a gap found at its
//    centroid over its whole length). A facet whose ray hits nothing is compared instead
//    with its distance to the nearest triangle ahead of it that faces it (so a big facet
//    under a small plate is split until its parts under the plate see it); facets whose
//    ray hits nothing in the end are no source.
//    Edge–edge within a patch (Zhu's face): the patch's boundary edges (edges it owns
//    once) are its "edge segments"; the gap of one is the distance from its midpoint m to
//    the closest point q of another boundary edge of the same patch, over the edges that
//    are mutually visible: q − m within 30° of the inward direction of the first edge
//    (in its triangle's plane, towards the triangle) and m − q within 30° of the second's
//    (so edges meeting at a right corner do not count as opposite).
//    The source is the segment with size gap / N. (Euclidean, so across a curved patch
//    it is the chord, not the geodesic width.)
// Every field is min(limit, lower envelope of the radiated source sizes) at solid leaves,
// +infinity at exterior leaves; a function with no source entity at all (no fixed size
// given) is +infinity everywhere.
// Deterministic: no result depends on the thread count or the triangle order.
#include <limits>
#include <vector>

#include "curvature/vertex_curvature.hpp"
#include "sizing/lattice.hpp"
#include "sizing/radiate.hpp"
#include "sizing/zhu_options.hpp"
#include "spatial/triangle_bvh.hpp"
#include "surface/triangle_mesh.hpp"

namespace octometric::sizing {

/// Proximity facets longer than this times their gap are split (§3.3: "several times").
inline constexpr double kFacetRatio = 2;
/// At most this many halvings of one triangle (2^kFacetDepth facets).
inline constexpr int kFacetDepth = 12;

/// The surface the size functions read: outward-oriented triangles (the patch-split mesh
/// of the surface stage), their patch ids and the curvature per vertex of `mesh`.
struct ZhuInputs {
  const surface::TriangleMesh& mesh;
  const std::vector<Index>& tri2patch;          ///< #F
  const curvature::VertexCurvature& curvature;  ///< per vertex of `mesh`
  double h_max = 0;  ///< the octree's h_max: the limit of a size function whose limit is 0
  /// A BVH over the same triangles (any vertex numbering) for the proximity rays; null:
  /// built from `mesh` when needed.
  const spatial::TriangleBVH* bvh = nullptr;
  /// The octree's h_min: proximity facets are not split below it (the lattice does not
  /// resolve a finer pattern of gaps); 0: no floor.
  double h_min = 0;
};

/// Figures of one size function, for the summary.
struct ZhuSourceReport {
  Index entities = 0;  ///< source entities below the limit (radiating)
  Index points = 0;    ///< lattice points evaluated (solid leaves)
  double limit = 0;    ///< the resolved limit
  double min_size = std::numeric_limits<double>::infinity();  ///< smallest source size
  Index rays = 0;                                             ///< proximity: rays cast
  Index facets = 0;        ///< proximity: facets after §3.3's splitting
  Index hits = 0;          ///< proximity: facets that found a gap (face–face sources)
  Index edge_sources = 0;  ///< proximity: boundary edges with a visible opposite edge
  double sources_s = 0, radiate_s = 0;
};

struct ZhuReport {
  ZhuSourceReport fixed, curvature, proximity;
};

/// The source entities of one fixed size (§3.1): the triangles of its patches, its box,
/// or its points (read from the file). Throws BadOption (sizing.fixed) for a patch id that
/// does not exist, BadInput for a bad points file.
std::vector<SourceEntity> fixed_size_sources(const ZhuInputs& inputs, const FixedSize& fixed);

/// One triangle per mesh triangle with S = 2 sin(θ/2) / ρ_max (§3.2).
std::vector<SourceEntity> curvature_sources(const ZhuInputs& inputs, double angle);

/// Face–face proximity sources (§3.3): facets with size gap / cells.
std::vector<SourceEntity> face_proximity_sources(const ZhuInputs& inputs, double cells,
                                                 ProximitySide side,
                                                 ZhuSourceReport* report = nullptr);

/// Edge–edge proximity sources within each patch (§3.3): boundary segments with size
/// gap / cells.
std::vector<SourceEntity> edge_proximity_sources(const ZhuInputs& inputs, double cells);

/// The first hit of the ray o + t d (t > 0, d unit) on the triangles of `bvh` other than
/// `skip` and the triangles sharing a vertex with it in `bvh`'s mesh (at a crease a
/// neighbour is hit at once: no gap): its t, +infinity if none. The minimum over
/// triangles, exact (order-free).
double first_hit(const spatial::TriangleBVH& bvh, const Vec3& o, const Vec3& d, Index skip);

/// The size fields per leaf of `lattice` (see the header comment). Each is computed
/// whatever its on/off option; `report` (optional) receives its figures.
std::vector<double> fixed_size_field(const Lattice& lattice, const ZhuInputs& inputs,
                                     const ZhuOptions& options, ZhuSourceReport* report = nullptr);
std::vector<double> curvature_size_field(const Lattice& lattice, const ZhuInputs& inputs,
                                         const ZhuOptions& options,
                                         ZhuSourceReport* report = nullptr);
std::vector<double> proximity_size_field(const Lattice& lattice, const ZhuInputs& inputs,
                                         const ZhuOptions& options,
                                         ZhuSourceReport* report = nullptr);

/// The minimum of the size functions that are on (+infinity everywhere if none is).
std::vector<double> zhu_size_field(const Lattice& lattice, const ZhuInputs& inputs,
                                   const ZhuOptions& options, ZhuReport* report = nullptr);

/// The radiation of each size function, its limit resolved against inputs.h_max.
Radiation fixed_radiation(const ZhuInputs& inputs, const ZhuOptions& options);
Radiation curvature_radiation(const ZhuInputs& inputs, const ZhuOptions& options);
Radiation proximity_radiation(const ZhuInputs& inputs, const ZhuOptions& options);

}  // namespace octometric::sizing
