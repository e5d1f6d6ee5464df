#pragma once
// Point location in a linear octree through a coarse uniform index (doc/design.md §7):
// the root is cut into 2^L cells per axis and each cell keeps the range of leaves that
// overlap it, so find() reads one range and halves inside it — a few steps within a few
// cache lines instead of log2(#leaves) steps over the whole leaf array. L is chosen so
// that there are at most #leaves / 2 cells, at most 2^21 cells (16 MB).
// Same answer as LinearOctree::find_leaf; const and thread-safe.
#include <cstdint>
#include <vector>

#include "octree/linear_octree.hpp"

namespace octometric::octree {

class LeafLocator {
 public:
  LeafLocator() = default;
  /// O(8^L log #leaves) to build; `level` < 0 picks L from the tree's size.
  explicit LeafLocator(const LinearOctree& tree, int level = -1);

  /// The leaf of `tree` (the one the locator was built for) holding index point (x, y, z).
  Index find(const LinearOctree& tree, std::uint32_t x, std::uint32_t y, std::uint32_t z) const;

  int level() const { return level_; }
  std::size_t cells() const { return first_.size(); }

 private:
  int level_ = 0;
  int shift_ = kMaxLevel;
  std::vector<Index> first_,
      count_;  ///< per coarse cell (x fastest): leaves [first, first + count)
};

}  // namespace octometric::octree
