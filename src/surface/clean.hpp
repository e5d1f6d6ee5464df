#pragma once
// Removal of triangles that carry no surface: degenerate ones (two equal vertex indices,
// or zero area: area below area_tolerance, or below the rounding level 8 eps × longest
// edge² where collinear corners land) and duplicates (same vertex set as an earlier
// triangle, whatever the orientation). Unreferenced vertices are dropped too. The first
// of a set of duplicates is kept, so results do not depend on anything but the input
// order of triangles, and the kept set not even on that.
// O(#V + #F): triangles are bucketed by their lowest vertex, no hashing, no tree.
#include <vector>

#include "surface/triangle_mesh.hpp"

namespace octometric::surface {

struct CleanReport {
  Index removed_degenerate = 0;  ///< collapsed (repeated index) or zero-area triangles
  Index removed_duplicate = 0;   ///< triangles with the vertex set of an earlier one
  Index removed_unreferenced_vertices = 0;
  std::vector<Index> tri_old2new;  ///< #F_in: new index of each input triangle (-1: removed)
};

/// Cleans `mesh` in place. `area_tolerance` is absolute (world units squared).
CleanReport remove_degenerate_triangles(TriangleMesh& mesh, double area_tolerance);

}  // namespace octometric::surface
