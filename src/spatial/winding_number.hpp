#pragma once
// Generalized winding number (Jacobson, Kavan, Sorkine-Hornung 2013, "Robust
// inside-outside segmentation using generalized winding numbers"):
// w(p) = Σ_t Ω_t(p) / 4π, with the signed solid angle Ω_t of each triangle by the formula
// of Van Oosterom & Strackee (1983). 1 inside a closed outward (counter-clockwise seen
// from outside) surface, 0 outside, fractional near holes. The hierarchical O(log F)
// evaluation is TriangleBVH::winding_number; these are the exact per-triangle term and
// the O(F) reference sum.
#include "core/solid_angle.hpp"
#include "core/types.hpp"
#include "surface/triangle_mesh.hpp"

namespace octometric::spatial {

/// Exact winding number of `mesh` at p, O(#F): the reference the BVH is tested against.
double winding_number_exact(const surface::TriangleMesh& mesh, const Vec3& p);

}  // namespace octometric::spatial
