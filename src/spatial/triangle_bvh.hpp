#pragma once
// Bounding-volume hierarchy over the triangles of a mesh: flat node array, built by
// median split on the longest axis of centroid bounds (deterministic: ties broken by
// triangle id; leaves of 4..8 triangles in ascending id). Build O(F log F); queries are
// const and thread-safe (no shared scratch state).
//  - triangles_overlapping(box): exact triangle–box overlap (SAT), not only bounds;
//  - closest_point(p): nearest triangle, distance, barycentric coordinates; the
//    lexicographic minimum of (squared distance, closest point x, y, z, triangle id), so
//    the point found does not depend on build or triangle order even where several
//    walls are equally close (points on a medial surface) — the result is identical to a
//    brute-force loop over closest_point_on_triangle;
//  - winding_number(p) / is_inside(p): generalized winding number (Jacobson et al.
//    2013) evaluated hierarchically (Barill et al. 2018: far clusters by their Taylor
//    expansion to order 2, near ones exactly), so it is ~integer on closed meshes and
//    degrades gracefully (≈ fractional) across small holes.
// Memory: ~400 bytes per node, #nodes ≈ F / 4 (1M triangles: ~105 MB).
#include <array>
#include <span>
#include <vector>

#include "core/types.hpp"
#include "spatial/closest_point.hpp"
#include "surface/triangle_mesh.hpp"

namespace octometric::spatial {

/// The tie-break of closest_point among equally distant candidates: the smaller point
/// (x, then y, then z), then the lower triangle id.
inline bool closer_tie(const Vec3& p, Index f, const Vec3& best_p, Index best_f) {
  for (int k = 0; k < 3; ++k)
    if (p[k] != best_p[k]) return p[k] < best_p[k];
  return f < best_f;
}

struct MeshPoint {
  Index triangle = -1;  ///< -1 when the mesh is empty
  Vec3 point = Vec3::Zero();
  Vec3 barycentric = Vec3::Zero();
  double distance = 0.0;  ///< +infinity when the mesh is empty
};

class TriangleBVH {
 public:
  TriangleBVH() = default;
  /// Builds over `mesh`, which must outlive the BVH (it is referenced, not copied).
  /// Throws BadInput on non-finite coordinates or out-of-range vertex indices.
  explicit TriangleBVH(const surface::TriangleMesh& mesh);

  const surface::TriangleMesh& mesh() const { return *mesh_; }
  Box3 bounds() const;

  /// Ids (ascending) of the triangles that overlap `box` (touching included).
  std::vector<Index> triangles_overlapping(const Box3& box) const;
  /// True if any triangle overlaps `box` (early exit).
  bool any_triangle_overlaps(const Box3& box) const;
  /// Ids (ascending) of the triangles whose bounding box overlaps `box`.
  std::vector<Index> triangles_with_bounds_overlapping(const Box3& box) const;

  MeshPoint closest_point(const Vec3& p) const;
  /// The closest point of p among the triangles whose area normal has a positive dot
  /// product with n, within distance `reach` of p; triangle −1 (distance +∞) when none.
  MeshPoint closest_point_facing(const Vec3& p, const Vec3& n, double reach) const;

  /// Generalized winding number at p (1 inside a closed outward surface, 0 outside).
  /// `accuracy` is Barill's β: clusters farther than β times their radius are expanded.
  /// Measured |w − exact| (tests/spatial/test_winding_number.cpp): β = 2 max ~5e-3,
  /// mean ~5e-4; β = 3 max ~8e-4; β = 4 max ~2e-4; β = 8 max ~1e-5.
  double winding_number(const Vec3& p, double accuracy = 2.0) const;
  bool is_inside(const Vec3& p) const { return winding_number(p) > 0.5; }

  struct Node {
    Box3 box;
    Index first = 0;  ///< leaves: first entry in order_; inner: index of left child
    Index count = 0;  ///< leaves: triangle count (> 0); inner: 0 (right child = first + 1)
    // Dipole data for the winding number: area-weighted normal sum (Σ A n), area-weighted
    // centre of the triangles, and a radius bounding their distance to that centre.
    Vec3 area_normal = Vec3::Zero();
    Vec3 centre = Vec3::Zero();
    double radius = 0.0;
  };

  /// The flat node array (root at 0) and the triangle ids in leaf order, read-only: for
  /// invariant checks and for callers that walk the hierarchy themselves.
  std::span<const Node> nodes() const { return nodes_; }
  std::span<const Index> leaf_order() const { return order_; }

 private:
  template <typename Accept>
  MeshPoint closest_point_if(const Vec3& p, Accept accept, double limit_d2) const;
  // Orders 1 and 2 of the far-field expansion (Barill et al. 2018), moments about
  // Node::centre, parallel to nodes_; order 0 is Node::area_normal. Kept apart from Node
  // so the box queries walk compact nodes.
  struct Expansion {
    Mat3 first = Mat3::Zero();  ///< Σ ∫ n ⊗ (x − c) dA
    /// second[i](j, k) = Σ ∫ n_i (x − c)_j (x − c)_k dA (symmetric in j, k)
    std::array<Mat3, 3> second = {Mat3::Zero(), Mat3::Zero(), Mat3::Zero()};
  };
  friend class TriangleBVHBuilder;

  const surface::TriangleMesh* mesh_ = nullptr;
  std::vector<Node> nodes_;
  std::vector<Expansion> expansions_;
  std::vector<Index> order_;  ///< triangle ids in leaf order
};

}  // namespace octometric::spatial
