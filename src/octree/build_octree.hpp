#pragma once
// The octree stage (Tchon §3.2; doc/design.md §3):
//  1. curvature refinement: each triangle has a target h_κ = θ / max|κ| over its corners,
//     clamped to [h_min, h_max]; a leaf is marked while it is larger than the target of a
//     triangle whose bounding box it interferes with; the marked set is grown by the
//     boundary vertex-neighbours of marked leaves; refine; 2:1 balance across faces;
//     repeat until nothing is marked;
//  2. classification: boundary leaves overlap a triangle (exact SAT); the other leaves are
//     split into face-connected components, each interior or exterior by the winding
//     number at one of its cell centres (components touching the root's faces are
//     exterior);
//  3. separation criterion: for each boundary leaf i, E(i) = ∪_{j ∈ N_v^b(i)} N_v^w(j)
//     must form exactly two vertex-connected components, one interior and one exterior;
//     failing leaves and their boundary vertex-neighbours are refined, the tree
//     rebalanced and reclassified, until every boundary leaf passes or is at h_min.
// The leaf budget is checked before each refinement pass (ResourceLimit if exceeded).
// Deterministic: the result does not depend on thread count or triangle order.
// Readings of the paper made here (build_steps.hpp, separation.cpp):
//  - the curvature growth adds only neighbours not finer than the marked leaf (refining
//    a finer one smooths nothing); the separation growth adds every boundary neighbour;
//  - N_v^b(i) includes i itself, so E(i) holds the free cells around i too;
//  - a component of E(i) must be all interior or all exterior (a vertex contact between
//    an interior and an exterior cell fails the test);
//  - after a refinement, components holding a leaf classified before keep its class;
//    only new components pay for winding numbers (a mean over up to 5 cells: a vote).
// Cost per pass: O(n log n) for n leaves (neighbour searches in the sorted leaf array).
#include <cstdint>
#include <vector>

#include "curvature/vertex_curvature.hpp"
#include "octree/frame.hpp"
#include "octree/linear_octree.hpp"
#include "octree/options.hpp"
#include "spatial/triangle_bvh.hpp"
#include "surface/triangle_mesh.hpp"

namespace octometric::octree {

enum class CellClass : std::uint8_t { exterior = 0, interior = 1, boundary = 2 };

struct Octree {
  Frame frame;
  LinearOctree tree;
  std::vector<CellClass> cell_class;             ///< per leaf
  std::vector<std::uint8_t> separation_refined;  ///< per leaf: 1 if refined by the criterion
  double h_min = 0;                              ///< resolved options (world units)
  double h_max = 0;
  int finest_level = 0;    ///< level of h_min cells
  int coarsest_level = 0;  ///< level of h_max cells
};

struct OctreeReport {
  int curvature_passes = 0;
  int separation_iterations = 0;
  std::vector<Index> separation_refined_per_iteration;  ///< leaves marked per iteration
  Index separation_refined = 0;     ///< leaves flagged separation_refined at the end
  Index separation_unresolved = 0;  ///< boundary leaves failing at h_min
  double curvature_s = 0, classify_s = 0, separation_s = 0, balance_s = 0;
  std::int64_t max_leaves = 0;  ///< the budget in force
};

/// Bytes per leaf assumed by the default leaf budget: the whole pipeline's per-leaf
/// storage (octant 16 B, classes and flags, δ, τ, the 6-component metric, the cell graph
/// and the diffusion systems with their incomplete Cholesky factors), with headroom for
/// the metric stage over the skeleton stage's measured peak (doc/benchmarks.md, "Figures
/// moved from headers").
constexpr double kBytesPerLeaf = 512;

/// The leaf budget in force: options.max_leaves, or, when 0, half the physical memory
/// divided by kBytesPerLeaf (2^24 leaves if the memory is unknown); at most 2^31 − 1
/// (leaf ids are Index).
std::int64_t leaf_budget(const Options& options);

/// Target size per triangle: θ / max|κ| over its three corners, clamped to [h_min, h_max].
/// `mesh` and `curvature` are per patch-split vertex (curvature::estimate_curvatures).
std::vector<double> triangle_target_sizes(const surface::TriangleMesh& mesh,
                                          const curvature::VertexCurvature& curvature,
                                          double curvature_angle, double h_min, double h_max);

/// Builds the octree of the surface `bvh.mesh()`, whose triangles have `target_size`.
Octree build_octree(const spatial::TriangleBVH& bvh, const std::vector<double>& target_size,
                    const Options& options, OctreeReport& report);

/// Whether one boundary leaf passes the separation criterion (step 3 above): its E(i),
/// gathered here by the leaf's own neighbour searches (left in `scratch`, sorted and
/// unique), splits into exactly two vertex-connected components, one interior and one
/// exterior. For tests; build_octree tests many leaves at once, sharing the neighbour
/// lists (detail::separation_flags), with the same results.
bool leaf_passes_separation(const LinearOctree& tree, const std::vector<CellClass>& cell_class,
                            Index boundary_leaf, std::vector<Index>& scratch);

}  // namespace octometric::octree
