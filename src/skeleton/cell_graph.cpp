#include "skeleton/cell_graph.hpp"

#include <algorithm>
#include <cstddef>

#include "octree/build_steps.hpp"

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
  const Index n = g.size();
  g.touches_exterior.assign(size_t(n), 0);
  // All vertex neighbours (in parallel, thread-count independent), then the exterior ones
  // dropped in place and the rest renumbered as nodes.
  auto adj = octree::detail::leaf_neighbours(tree, g.leaf, octree::Connectivity::face_edge_vertex);
  g.offsets.assign(size_t(n) + 1, 0);
  std::int64_t kept = 0;
  for (Index k = 0; k < n; ++k) {
    for (std::int64_t e = adj.offsets[size_t(k)]; e < adj.offsets[size_t(k) + 1]; ++e) {
      const Index m = g.node[size_t(adj.ids[size_t(e)])];
      if (m < 0)
        g.touches_exterior[size_t(k)] = 1;
      else
        adj.ids[size_t(kept++)] = m;
    }
    g.offsets[size_t(k) + 1] = kept;
  }
  adj.ids.resize(size_t(kept));
  adj.ids.shrink_to_fit();
  g.neighbour = std::move(adj.ids);
  return g;
}

}  // namespace octometric::skeleton
