#pragma once
// How well a body-fitted hex mesh fits its input surface: exact volumes (trilinear hexes,
// the surface's enclosed volume), a sampled two-sided Hausdorff distance between the
// mesh's boundary and the surface, and the shares of poor elements. Every figure is
// reduced over fixed chunks in a fixed order: bit-identical for any thread count.
#include <array>
#include <span>

#include "hexmesh/hex_mesh.hpp"
#include "spatial/triangle_bvh.hpp"
#include "surface/triangle_mesh.hpp"

namespace octometric::hexmesh {

/// The quads of the mesh's boundary (one hex only), #B by 4, each counter-clockwise seen
/// from outside the mesh (outward normal by the right-hand rule) and starting at its
/// smallest vertex id, in build_faces order: deterministic, O(#H log #H).
Quads boundary_quads(const HexMesh& mesh);

/// (1/3)∫ x·n dA over the bilinear patch x(u, v) = (1−u)(1−v)p0 + u(1−v)p1 + uv p2 +
/// (1−u)v p3 on [0, 1]²: the signed volume of the cone from the origin to the patch.
/// With a = p0, b = p1 − p0, c = p3 − p0, d = p0 − p1 + p2 − p3 it is
/// ([a,b,c] + ([a,b,d] + [a,d,c])/2 − [b,c,d]/4) / 3 ([·,·,·] the triple product), exact.
/// Summed over a closed surface of such patches: its enclosed volume.
double bilinear_cone_volume(const Vec3& p0, const Vec3& p1, const Vec3& p2, const Vec3& p3);

/// The exact volume ∫ det J of hex h's trilinear map from the unit cube (the divergence
/// theorem over its 6 bilinear faces, bilinear_cone_volume about corner 0); negative for
/// an inverted hex. 6 patch evaluations.
double hex_volume(const HexMesh& mesh, Index h);

/// Σ_h hex_volume, in parallel over fixed chunks added in order. O(#H).
double mesh_volume(const HexMesh& mesh);

/// The volume enclosed by a closed, outward triangle surface: Σ_f a·(b×c)/6 (the
/// divergence theorem), with a, b, c relative to the bounding box centre (the same value
/// for a closed surface, with less cancellation). O(#F), parallel, deterministic.
double enclosed_volume(const surface::TriangleMesh& surface);

/// The two directed distances between the mesh's boundary and a surface, sampled.
struct HausdorffReport {
  double mesh_to_surface_max = 0;   ///< max over boundary samples of their distance
  double mesh_to_surface_mean = 0;  ///< area-weighted mean (each quad's samples' mean × area)
  double surface_to_mesh_max = 0;   ///< max over surface samples
  double surface_to_mesh_mean = 0;  ///< area-weighted mean (each triangle's × area)
  double hausdorff = 0;             ///< max of the two maxima
  Vec3 worst_point = Vec3::Zero();  ///< the sample where `hausdorff` is attained
  bool worst_on_mesh = true;        ///< worst_point is on the mesh's boundary (else the surface)
};

/// The sampled two-sided Hausdorff distance between the mesh's boundary quads and
/// `surface` (surface_bvh must be built over it).
///  - mesh → surface: each boundary quad sampled on the s × s grid u, v = i/(s−1) of its
///    bilinear parametrisation (corners included), distance by surface_bvh.closest_point;
///  - surface → mesh: each input triangle sampled on the barycentric lattice with n + 1
///    points per edge (corners, edge and interior points: (n+1)(n+2)/2), n = ⌈its longest
///    edge / the quad sampling's spacing⌉ (the quads' mean edge length / (s − 1)) within
///    [1, s − 1], so a triangle much smaller than the quads is sampled at its corners
///    only, and each surface vertex is queried once; distance to the boundary quads split
///    into two triangles each along the diagonal from their first vertex.
///    That triangulation departs from the bilinear patch by at most |p0 − p1 + p2 − p3|/4
///    per quad (as point sets they coincide for planar convex quads): an approximation
///    accepted for this direction.
/// Ties: the first sample in element order, then sample order, keeps the maximum; the
/// mesh side wins an exact tie. s = samples_per_edge ≥ 2 (BadOption otherwise); BadInput
/// for a mesh without boundary or an empty surface.
/// Cost: #B·s² + #V_surface + at most #F·(s(s+1)/2 − 3) closest-point queries, O(log)
/// each, plus building a BVH over 2#B triangles.
HausdorffReport hausdorff(const HexMesh& mesh, const spatial::TriangleBVH& surface_bvh,
                          const surface::TriangleMesh& surface, int samples_per_edge = 4);

/// The share of `values` strictly below each of `thresholds` (e.g. the hexes' smallest
/// scaled Jacobians below 0.2, 0.3, 0.5); zeros for no values. O(n).
std::array<double, 3> share_below(std::span<const double> values,
                                  const std::array<double, 3>& thresholds = {0.2, 0.3, 0.5});

}  // namespace octometric::hexmesh
