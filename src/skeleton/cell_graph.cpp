#include "skeleton/cell_graph.hpp"

#include <algorithm>
#include <cstddef>

namespace octometric::skeleton {

bool shares_face(const octree::Octant& a, const octree::Octant& b) {
  const std::int64_t la = a.length(), lb = b.length();
  const std::int64_t lo[3] = {a.x, a.y, a.z}, lo_b[3] = {b.x, b.y, b.z};
  int touching = 0, overlapping = 0;
  for (int k = 0; k < 3; ++k) {
    const std::int64_t overlap = std::min(lo[k] + la, lo_b[k] + lb) - std::max(lo[k], lo_b[k]);
    if (overlap == 0)
      ++touching;
    else if (overlap > 0)
      ++overlapping;
  }
  return touching == 1 && overlapping == 2;
}

CellGraph build_cell_graph(const octree::Octree& octree) {
  const auto& tree = octree.tree;
  const auto& cls = octree.cell_class;
  CellGraph g;
  g.node.assign(size_t(tree.size()), -1);
  for (Index i = 0; i < tree.size(); ++i)
    if (cls[size_t(i)] != octree::CellClass::exterior) {
      g.node[size_t(i)] = Index(g.leaf.size());
      g.leaf.push_back(i);
    }
  const std::ptrdiff_t n = std::ptrdiff_t(g.leaf.size());
  g.touches_exterior.assign(size_t(n), 0);

  // Fixed-size blocks, filled in parallel and concatenated in block order.
  constexpr std::ptrdiff_t kBlock = 1024;
  const std::ptrdiff_t blocks = (n + kBlock - 1) / kBlock;
  std::vector<std::vector<Index>> ids(static_cast<size_t>(blocks));
  std::vector<std::vector<Index>> counts(ids.size());
#pragma omp parallel if (blocks > 1)
  {
    std::vector<Index> around;
    octree::NeighbourCache cache;
#pragma omp for schedule(dynamic, 1)
    for (std::ptrdiff_t b = 0; b < blocks; ++b) {
      auto& block_ids = ids[size_t(b)];
      auto& block_counts = counts[size_t(b)];
      for (std::ptrdiff_t k = b * kBlock; k < std::min(n, (b + 1) * kBlock); ++k) {
        tree.neighbours(g.leaf[size_t(k)], octree::Connectivity::face_edge_vertex, around, cache);
        Index count = 0;
        for (const Index j : around) {
          const Index m = g.node[size_t(j)];
          if (m < 0) {
            g.touches_exterior[size_t(k)] = 1;
          } else {
            block_ids.push_back(m);
            ++count;
          }
        }
        block_counts.push_back(count);
      }
    }
  }
  g.offsets.reserve(size_t(n) + 1);
  g.offsets.push_back(0);
  size_t total = 0;
  for (const auto& b : ids) total += b.size();
  g.neighbour.reserve(total);
  for (std::ptrdiff_t b = 0; b < blocks; ++b) {
    for (const Index c : counts[size_t(b)]) g.offsets.push_back(g.offsets.back() + c);
    g.neighbour.insert(g.neighbour.end(), ids[size_t(b)].begin(), ids[size_t(b)].end());
    std::vector<Index>().swap(ids[size_t(b)]);
  }
  return g;
}

}  // namespace octometric::skeleton
