#pragma once
// Index space ↔ world space. The root cube is the surface's bounding box made cubic
// (its largest extent) and padded on every side, so the surface never touches the root's
// faces: world = origin + index · unit, unit = root_size / 2^kMaxLevel.
#include "core/types.hpp"
#include "octree/octant.hpp"

namespace octometric::octree {

struct Frame {
  Vec3 origin = Vec3::Zero();  ///< world position of index (0, 0, 0)
  double root_size = 1.0;      ///< world edge of the root cube

  /// Cube centred on `box`, edge = largest extent × (1 + 2 padding). Throws BadInput for
  /// an empty, zero-size or non-finite box, BadOption for a negative or non-finite padding.
  static Frame around(const Box3& box, double padding);

  double unit() const { return root_size / double(kRootLength); }
  double cell_size(int level) const { return root_size / double(1u << level); }
  Box3 cell_box(const Octant& o) const;
  Vec3 cell_centre(const Octant& o) const;
  /// Index-space coordinates of a world point, floored; false outside the half-open root
  /// [origin, origin + root_size)³ (or for NaN), then x, y, z are untouched.
  bool to_index(const Vec3& p, std::uint32_t& x, std::uint32_t& y, std::uint32_t& z) const;
  /// Deepest level whose cells are not smaller than `size` (clamped to [0, kMaxLevel]:
  /// kMaxLevel for size <= 0, 0 for sizes above the root or NaN).
  int level_for_size(double size) const;
};

}  // namespace octometric::octree
