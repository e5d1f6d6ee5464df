#include <algorithm>
#include <cstddef>

#include "octree/build_steps.hpp"

namespace octometric::octree::detail {

Adjacency leaf_neighbours(const LinearOctree& tree, std::span<const Index> leaves, Connectivity c) {
  // Fixed-size blocks, filled in parallel and concatenated in block order: the layout
  // is the same for any thread count.
  constexpr std::ptrdiff_t kBlock = 1024;
  const std::ptrdiff_t n = std::ptrdiff_t(leaves.size());
  const std::ptrdiff_t blocks = (n + kBlock - 1) / kBlock;
  std::vector<std::vector<Index>> ids(static_cast<size_t>(blocks)), counts(ids.size());
#pragma omp parallel if (blocks > 1)
  {
    std::vector<Index> around;
    NeighbourCache cache;  // consecutive leaves share most searches
#pragma omp for schedule(dynamic, 1)
    for (std::ptrdiff_t b = 0; b < blocks; ++b) {
      auto& block_ids = ids[size_t(b)];
      auto& block_counts = counts[size_t(b)];
      for (std::ptrdiff_t k = b * kBlock; k < std::min(n, (b + 1) * kBlock); ++k) {
        tree.neighbours(leaves[size_t(k)], c, around, cache);
        block_counts.push_back(Index(around.size()));
        block_ids.insert(block_ids.end(), around.begin(), around.end());
      }
    }
  }
  Adjacency adj;
  adj.offsets.reserve(leaves.size() + 1);
  adj.offsets.push_back(0);
  size_t total = 0;
  for (const auto& b : ids) total += b.size();
  adj.ids.reserve(total);
  for (std::ptrdiff_t b = 0; b < blocks; ++b) {
    for (const Index k : counts[size_t(b)]) adj.offsets.push_back(adj.offsets.back() + k);
    adj.ids.insert(adj.ids.end(), ids[size_t(b)].begin(), ids[size_t(b)].end());
    std::vector<Index>().swap(ids[size_t(b)]);
  }
  return adj;
}

}  // namespace octometric::octree::detail
