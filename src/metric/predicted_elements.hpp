#pragma once
// The hex count a field predicts (issue 14; doc/hexmesh.md, "Predicted hex count and a
// budget"): a unit hex in the metric M has volume 1 / sqrt(det M), so the field asks for
// N* = ∫_solid sqrt(det M) dV hexes, here Σ over the leaves of inside(leaf) · volume(leaf)
// · sqrt(det M(leaf)) (M constant per leaf, Tchon's cell-constant field).
//
// inside(leaf), the fraction of the leaf's volume inside the solid:
//  - 0 for a leaf whose provenance is exterior (build_metric labels exactly the
//    octree's exterior class so, and exterior leaves meet no triangle);
//  - 1 for any other leaf that overlaps no triangle (exact triangle–box test), except
//    that a leaf whose provenance is unknown (a version-1 file) is decided by the
//    winding number at its centre;
//  - for a leaf cut by the surface, the leaf is split into samples³ sub-cubes and each
//    sub-cube takes the fraction of its volume on the inside of the plane through the
//    closest surface point, normal to the direction to it (the signed distance's tangent
//    plane; sign from the triangle's side, or the winding number where the closest
//    point is on an edge or a vertex), computed exactly (cube_fraction_below). Exact
//    wherever the surface is planar across the sub-cube (a box's faces, whatever their
//    position in the leaf); a sub-cube that a feature crosses (triangles turned by more
//    than 30°: a box's edges and corners) is halved, up to 3 times, first. Measured
//    (tests/metric/test_predicted_elements.cpp): a 2 × 3 × 4 box in leaves of 0.55
//    within 7e-5 of its volume; on curved parts second order in the sub-cube size, and
//    biased outward on convex ones (the tangent plane lies outside): +0.25 % on a unit
//    sphere, +0.19 % on a torus (r = 0.6).
// Deterministic: per-leaf terms computed in parallel, summed in leaf order.
#include "metric/field.hpp"
#include "spatial/triangle_bvh.hpp"

namespace octometric::metric {

struct PredictedElements {
  double count = 0;      ///< N* = ∫ sqrt(det M) dV over the solid
  double volume = 0;     ///< ∫ dV over the solid: the solid's volume as the leaves see it
  Index cut_leaves = 0;  ///< leaves that overlap a triangle (split into sub-cubes)
  double seconds = 0;
};

/// N* of `field` over the solid bounded by `bvh`'s closed surface (which must lie in the
/// field's root). `samples` ≥ 1 sub-cubes per axis of a cut leaf (2: 8 sub-cubes).
PredictedElements predicted_elements(const MetricField& field, const spatial::TriangleBVH& bvh,
                                     int samples = 2);

/// ∫ sqrt(det M) dV over `box` (every leaf, the exterior ones too, by its overlap with
/// the box; I / h_inf² beyond the root): the hexes a grid over `box` holds at unit metric
/// volume each. Deterministic; O(leaves).
double metric_volume(const MetricField& field, const Box3& box);

/// Fraction of the unit cube [0, 1]³ where n·u ≤ t, exact (n ≠ 0; the piecewise cubic
/// Σ_v (−1)^|v| max(t − n·v, 0)³ / (6 n_x n_y n_z) over the cube's corners v, reduced to
/// fewer dimensions where a component of n is below 1e-4 of the largest).
double cube_fraction_below(Vec3 n, double t);

}  // namespace octometric::metric
