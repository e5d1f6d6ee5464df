#pragma once
// Options of the octree stage; keys `octree.<name>` (dashes for underscores).
#include <cstdint>

#include "core/angles.hpp"

namespace octometric::octree {

struct Options {
  /// Smallest cell size (world units); 0: the bounding-box diagonal / 512. No cell is
  /// refined below it: the finest level is the deepest whose cells are >= h_min.
  double h_min = 0;
  /// Largest cell size (world units); 0: the diagonal / 8. Every cell is refined to it.
  double h_max = 0;
  /// θ of the curvature target h_κ = θ / max|κ| (radians; 22.5°).
  double curvature_angle = to_radians(22.5);
  /// Cap on the level (0: none beyond h_min and kMaxLevel).
  int max_level = 0;
  /// Refine by the separation criterion of Tchon §3.2 (false: curvature only).
  bool separation = true;
  /// Leaf budget checked before each refinement pass; 0: derived from physical memory.
  std::int64_t max_leaves = 0;
  /// Root padding on each side, as a fraction of the largest extent.
  double padding = 0.05;

  /// Throws BadOption naming the key of an out-of-range value.
  void validate() const;
};

}  // namespace octometric::octree
