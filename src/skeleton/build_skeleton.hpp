#pragma once
// The skeleton stage (Tchon §2.3, §3.3, §4.2; doc/design.md §4): chessboard distance
// transform, maximal cells, separation-angle pruning, thickness τ diffused from the
// kept cells. See distance_transform.hpp, medial_cells.hpp and thickness.hpp for each
// step and doc/skeleton.md for the readings of the paper made here.
// Deterministic: the result does not depend on thread count or triangle order.
#include <cstdint>
#include <vector>

#include "octree/build_octree.hpp"
#include "skeleton/cell_graph.hpp"
#include "skeleton/options.hpp"
#include "skeleton/thickness.hpp"
#include "spatial/triangle_bvh.hpp"

namespace octometric::skeleton {

enum class SkeletonFlag : std::uint8_t { none = 0, pruned = 1, kept = 2 };

struct Skeleton {
  std::vector<double> delta;           ///< per leaf: δ (world units; 0 for exterior leaves)
  std::vector<SkeletonFlag> flag;      ///< per leaf
  std::vector<double> thickness;       ///< per leaf: τ (world units; 0 for exterior leaves)
  std::vector<Index> cells;            ///< maximal cells (leaf ids, ascending)
  std::vector<double> angle;           ///< per maximal cell: separation angle (radians)
  std::vector<double> cell_thickness;  ///< per maximal cell: its τ estimate (options' source)
  CellGraph graph;                     ///< the solid's leaves and their vertex neighbours,
                                       ///< handed on to the metric stage's diffusion
};

struct SkeletonReport {
  Index nodes = 0;       ///< interior + boundary leaves
  Index cells = 0;       ///< maximal cells
  Index pruned = 0;      ///< of which pruned
  Index components = 0;  ///< face-connected components of the solid's leaves
  Index reinstated_components = 0;
  Index uniform_components = 0;
  Index unknowns = 0;  ///< rows of the thickness system
  SolveReport solve;
  double graph_s = 0, distance_s = 0, skeleton_s = 0, thickness_s = 0;
  double witness_s = 0;  ///< closest points at the maximal cells' corners (in skeleton_s)
  double assemble_s = 0, solve_s = 0;  ///< the two parts of thickness_s
};

Skeleton build_skeleton(const octree::Octree& octree, const spatial::TriangleBVH& bvh,
                        const Options& options, SkeletonReport& report);

}  // namespace octometric::skeleton
