#pragma once
// Bounding-volume hierarchy over the triangles of a mesh: flat node array, built by
// median split on the longest axis of centroid bounds (deterministic). Queries are
// const and thread-safe.
//  - triangles_overlapping(box): exact triangle–box overlap (SAT), not only bounds;
//  - closest_point(p): nearest triangle, distance, barycentric coordinates; ties broken
//    by the lowest triangle id so results do not depend on build order;
//  - winding_number(p) / is_inside(p): generalized winding number (Jacobson et al.
//    2013) evaluated hierarchically (Barill et al. 2018: far clusters by their dipole
//    expansion, near ones exactly), so it is ~integer on closed meshes and degrades
//    gracefully (≈ fractional) across small holes.
#include <vector>

#include "core/types.hpp"
#include "spatial/closest_point.hpp"
#include "surface/triangle_mesh.hpp"

namespace octometric::spatial {

struct MeshPoint {
  Index triangle = -1;  ///< -1 when the mesh is empty
  Vec3 point = Vec3::Zero();
  Vec3 barycentric = Vec3::Zero();
  double distance = 0.0;
};

class TriangleBVH {
 public:
  TriangleBVH() = default;
  /// Builds over `mesh`, which must outlive the BVH (it is referenced, not copied).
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

  /// Generalized winding number at p (1 inside a closed outward surface, 0 outside).
  /// `accuracy` is Barill's β: clusters farther than β times their radius are expanded.
  double winding_number(const Vec3& p, double accuracy = 2.0) const;
  bool is_inside(const Vec3& p) const { return winding_number(p) > 0.5; }

  struct Node {
    Box3 box;
    Index first = 0;  ///< leaves: first entry in order_; inner: index of left child
    Index count = 0;  ///< leaves: triangle count (> 0); inner: 0 (right child = first + 1)
    // Dipole data for the winding number: area-weighted normal sum and centre.
    Vec3 area_normal = Vec3::Zero();
    Vec3 centre = Vec3::Zero();
    double radius = 0.0;
  };

 private:
  const surface::TriangleMesh* mesh_ = nullptr;
  std::vector<Node> nodes_;
  std::vector<Index> order_;  ///< triangle ids in leaf order
};

}  // namespace octometric::spatial
