#pragma once
// A linear octree: its leaves in one Morton-sorted array (a complete, disjoint cover of
// the root), no pointers. Per-leaf fields live beside it in flat arrays in leaf order;
// operations that change the tree return a LeafRemap so those fields can follow.
#include <array>
#include <cstdint>
#include <utility>
#include <vector>

#include "core/types.hpp"
#include "octree/octant.hpp"

namespace octometric::octree {

/// How leaves moved. Operations here only refine, so each old leaf became a run of new
/// leaves: old leaf i → new leaves [old2new[i], old2new[i + 1]).
struct LeafRemap {
  std::vector<Index> old2new;  ///< #old + 1 offsets
  std::vector<Index> new2old;  ///< #new: the old leaf containing each new leaf
};

/// Field of the refined tree: each new leaf takes the value of its old leaf.
template <typename T>
std::vector<T> follow(const LeafRemap& remap, const std::vector<T>& old_values) {
  std::vector<T> out(remap.new2old.size());
  for (size_t i = 0; i < out.size(); ++i) out[i] = old_values[size_t(remap.new2old[i])];
  return out;
}

/// Optional scratch for LinearOctree::neighbours(): remembers the searches of the previous
/// calls, so that calls for consecutive leaves (siblings share their parent's neighbourhood)
/// skip most searches and the rest start near their answer. One per thread; the answers
/// are the same with or without it, and it notices when the tree changed.
class NeighbourCache {
 private:
  friend class LinearOctree;
  struct Block {
    Octant parent{kRootLength, 0, 0, 0};  ///< an impossible octant: empty
    std::array<Index, 27> found{};        ///< leaf holding the anchor of parent + d, or -1
  };
  std::uint64_t state_ = 0;      ///< LinearOctree::state_ the blocks were found in
  std::array<Block, 2> blocks_;  ///< around the current parent and the previous one
  int current_ = 0;
};

class LinearOctree {
 public:
  LinearOctree();  ///< the root alone
  /// Leaves must be Morton-sorted, disjoint and cover the root: throws InternalError if not.
  explicit LinearOctree(std::vector<Octant> leaves);

  const std::vector<Octant>& leaves() const { return leaves_; }
  const Octant& leaf(Index i) const { return leaves_[size_t(i)]; }
  Index size() const { return Index(leaves_.size()); }

  /// Leaf containing the index-space point (x, y, z in [0, kRootLength)): binary search of
  /// the point's Morton key among the leaves' anchor keys. O(log #leaves).
  Index find_leaf(std::uint32_t x, std::uint32_t y, std::uint32_t z) const;
  /// Same answer, by galloping search from leaf `hint` (clamped to [0, size())):
  /// O(log |answer - hint|). For queries near the previous answer (sorted or spatially
  /// coherent points).
  Index find_leaf_near(std::uint32_t x, std::uint32_t y, std::uint32_t z, Index hint) const;
  /// Leaf equal to or containing `o`; -1 when `o` is subdivided into smaller leaves.
  Index find_leaf_containing(const Octant& o) const;
  /// Leaves inside `o` (o itself if it is a leaf, or its descendants): [first, last), a
  /// contiguous range since a subtree is contiguous in Morton order. Empty (first == last,
  /// first = the containing leaf) when `o` lies strictly inside a coarser leaf. O(log #leaves).
  std::pair<Index, Index> leaves_inside(const Octant& o) const;

  /// Every leaf adjacent to leaf i under `c`, at any level, ascending and unique, i excluded.
  /// Clears `out` first. The neighbours lie in i's parent and its parent's neighbours on
  /// i's side (4, 7 or 8 parent-sized octants): one galloping search each, then the leaf
  /// holding the octant, or a descent into only those of its descendants that touch leaf
  /// i. O(k log #leaves) for k neighbours, typically far less; thread-safe (const).
  void neighbours(Index i, Connectivity c, std::vector<Index>& out) const;
  /// Same answer, sharing searches with the previous calls made with `cache` (siblings
  /// share their parent's neighbourhood, consecutive parents are close): over a loop on
  /// consecutive leaves about 1.6× faster for face, 1.3× face_edge, 1.15× face_edge_vertex
  /// (whose cost is mostly the 26 children visited, not the searches). One cache per thread.
  void neighbours(Index i, Connectivity c, std::vector<Index>& out, NeighbourCache& cache) const;

  /// Replaces every marked leaf (mark.size() == size()) by its 8 children in Morton order;
  /// leaves already at kMaxLevel stay as they are. O(#leaves). Throws ResourceLimit beyond
  /// 2^31 - 1 leaves (the Index range).
  LeafRemap refine(const std::vector<char>& mark);
  /// Refines until no two leaves adjacent under `c` differ by more than one level
  /// (the minimal such refinement; balancing twice changes nothing and returns the
  /// identity). Never coarsens. One sweep from the finest level to the coarsest, no
  /// rounds to a fixed point: O(#leaves log #leaves); see balance.cpp. ResourceLimit as
  /// refine().
  LeafRemap balance(Connectivity c = Connectivity::face);

  /// No two leaves adjacent under `c` differ by more than one level. O(n log n).
  bool is_balanced(Connectivity c) const;
  /// Sorted, disjoint, complete cover of the root (and every octant aligned, in range).
  bool is_valid() const;
  /// Digest of the leaf set: splitmix64 chained over the sorted leaves' anchor keys and
  /// levels, so equal trees give equal checksums whatever operations built them.
  std::uint64_t checksum() const;
  /// Leaf count per level, indices 0..deepest level used.
  std::vector<Index> level_histogram() const;

 private:
  std::vector<Octant> leaves_;
  std::uint64_t state_;  ///< unique per leaf set (fresh on construction and on change)
};

/// Composition: first `a`, then `b` (b applies to the tree a produced). The offsets of
/// `a` index b's old leaves, so old leaf i → [b.old2new[a.old2new[i]], b.old2new[a.old2new[i+1]]).
LeafRemap compose(const LeafRemap& a, const LeafRemap& b);

}  // namespace octometric::octree
