#pragma once
// The steps of build_octree (build_octree.hpp), each in the source file named after it:
// target-size queries (triangle_target_sizes.cpp), neighbour lists (leaf_neighbours.cpp),
// boundary flags and interior/exterior classification (classify.cpp), and the
// separation test (separation.cpp). Internal to the octree stage; exposed in a header
// so the tests can drive the steps one at a time.
//
// Every per-leaf loop writes into per-leaf arrays or into fixed-size blocks of leaves
// concatenated in block order, so the results do not depend on the thread count.
#include <cstdint>
#include <span>
#include <vector>

#include "octree/build_octree.hpp"

namespace octometric::octree::detail {

/// "Is this cell larger than the target of a triangle whose bounding box it interferes
/// with?" (Tchon §3.2): the BVH of the surface walked with, per node, the smallest target
/// of its triangles, so subtrees that ask for nothing finer are skipped whole.
/// Precondition: target_size.size() == #F of bvh.mesh(); both outlive the query.
class TargetSizeQuery {
 public:
  TargetSizeQuery(const spatial::TriangleBVH& bvh, const std::vector<double>& target_size);
  /// True if some triangle whose bounding box overlaps `box` has target < `size`.
  bool any_target_below(const Box3& box, double size) const;

 private:
  const spatial::TriangleBVH& bvh_;
  const std::vector<double>& target_;
  std::vector<double> node_min_;  ///< per BVH node: min target of its triangles
};

/// Neighbour lists in CSR form: the neighbours of the k-th queried leaf are
/// ids[offsets[k] .. offsets[k + 1]).
struct Adjacency {
  std::vector<std::int64_t> offsets;  ///< #queried + 1
  std::vector<Index> ids;
  std::span<const Index> of(size_t k) const {
    return {ids.data() + offsets[k], size_t(offsets[k + 1] - offsets[k])};
  }
};

/// tree.neighbours(leaves[k], c) for every k, computed in parallel. O(Σ k_i log #leaves).
Adjacency leaf_neighbours(const LinearOctree& tree, std::span<const Index> leaves, Connectivity c);

/// Boundary flags after `remap` (which produced `tree`): a new leaf inherits the flag of
/// its old leaf unless the old leaf was a boundary leaf that got refined; those children
/// are tested exactly (any_triangle_overlaps of the cell box). Children of non-boundary
/// leaves cannot meet the surface, so they are not tested.
std::vector<char> follow_boundary(const LinearOctree& tree, const Frame& frame,
                                  const spatial::TriangleBVH& bvh, const LeafRemap& remap,
                                  const std::vector<char>& old_boundary);

/// Interior / exterior / boundary class of every leaf. Non-boundary leaves are grouped
/// into face-connected components (union–find over face neighbours, O(n log n)); a
/// component is exterior if one of its leaves touches the root's faces; else it takes
/// the class recorded in `prior` for the first of its leaves (in leaf order) that has
/// one (prior: empty, or per leaf, `boundary` meaning "unknown"), so a refinement only
/// costs winding numbers for components made entirely of new leaves; else it is interior
/// if the mean winding number at the centres of up to kClassVotes of its leaves, spread
/// evenly over its leaf order, exceeds 0.5 — a vote, so that one cell centre sitting in a
/// hole of a dirty mesh does not flip a whole component.
/// When the surface is not watertight (`watertight` false: open or non-manifold edges),
/// a hole larger than a cell lets a component leak from inside to outside, so components
/// mean nothing: every non-boundary leaf without a prior class is then classified on its
/// own by the winding number at its centre (> 0.5: interior), which degrades gracefully
/// across holes (Jacobson et al. 2013).
constexpr int kClassVotes = 5;
std::vector<CellClass> classify_leaves(const LinearOctree& tree, const Frame& frame,
                                       const spatial::TriangleBVH& bvh,
                                       const std::vector<char>& boundary,
                                       const std::vector<CellClass>& prior, bool watertight);

/// The separation test of every leaf in `boundary_leaves` (ascending boundary leaf ids,
/// any subset of them), in parallel blocks of leaves that share their neighbour lists:
/// flag[k] = 1 if boundary_leaves[k] passes (the same answer as leaf_passes_separation).
std::vector<char> separation_flags(const LinearOctree& tree,
                                   const std::vector<CellClass>& cell_class,
                                   std::span<const Index> boundary_leaves);

/// Leaves whose separation result may have changed, given the leaves that changed
/// (new, or of another class). The test of i reads the leaves and classes of
/// {i} ∪ N_v(i) ∪ N_v(N_v^b(i)), so for changed leaves C the stale ones are
/// C ∪ N_v(C) ∪ N_v(N_v^b(C) \ C). O(|C| log n) neighbour searches.
std::vector<char> separation_stale(const LinearOctree& tree,
                                   const std::vector<CellClass>& cell_class,
                                   const std::vector<char>& changed);

/// Whether given cells E(i) (leaf ids, in any order, duplicates allowed; sorted and
/// made unique in place) split into exactly two vertex-connected components, one all
/// interior and one all exterior: the test of one E(i) gathered by the caller. `parent`
/// is scratch.
bool cells_split_in_two(const LinearOctree& tree, const std::vector<CellClass>& cell_class,
                        std::vector<Index>& e, std::vector<Index>& parent);

}  // namespace octometric::octree::detail
