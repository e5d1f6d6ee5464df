#pragma once
// Closed triangle meshes built in code, with analytic truth, for tests, cases and
// benchmarks. All are outward oriented and watertight (shared vertices).
#include "surface/triangle_mesh.hpp"

namespace octometric::shapes {

/// Icosahedron subdivided `subdivisions` times, projected on the sphere:
/// 20 * 4^s triangles.
surface::TriangleMesh icosphere(double radius, int subdivisions, const Vec3& centre = Vec3::Zero());

/// Closed cylinder along z from z = 0 to z = length, `n_around` segments around,
/// `n_along` along; caps fanned to their centres.
surface::TriangleMesh cylinder(double radius, double length, int n_around, int n_along);

/// Torus around z with major radius R and minor radius r; n_u around the axis, n_v
/// around the tube; 2 n_u n_v triangles.
surface::TriangleMesh torus(double major_radius, double minor_radius, int n_u, int n_v);

/// Axis-aligned box [lo, hi], each face an n×n grid of quads split into triangles.
surface::TriangleMesh box(const Vec3& lo, const Vec3& hi, int n);

/// Triangular prism ("wedge"): the 2D wedge of opening `angle_deg` with legs of length
/// `leg` in the xy plane (apex at origin, bisector along +x), extruded along z by `depth`.
surface::TriangleMesh wedge(double angle_deg, double leg, double depth, int n);

/// Square plate [−side/2, side/2]² × [0, thickness] with a cylindrical hole of `radius`
/// along z through its centre (Zhu et al. Figure 1, extruded). `n_around` (a multiple of
/// 8, so the square's corners are vertices) segments around the hole, `n_radial` rings
/// from the hole to the square's sides, `n_thick` layers through the thickness. A vertex of
/// the hole lies on the +x axis.
surface::TriangleMesh plate_with_hole(double side, double thickness, double radius, int n_around,
                                      int n_radial, int n_thick);

/// Concatenation of meshes (vertices not welded).
surface::TriangleMesh concatenate(const surface::TriangleMesh& a, const surface::TriangleMesh& b);

}  // namespace octometric::shapes
