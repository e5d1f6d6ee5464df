#include "sizing/lattice.hpp"

#include "octree/build_steps.hpp"

namespace octometric::sizing {

Lattice make_lattice(const octree::Octree& octree) {
  const auto& tree = octree.tree;
  const Index n = tree.size();
  Lattice lattice;
  lattice.point.resize(size_t(n));
  lattice.cell.resize(size_t(n));
  lattice.solid.resize(size_t(n));
  std::vector<Index> all(static_cast<size_t>(n));
  for (Index i = 0; i < n; ++i) {
    const auto& leaf = tree.leaf(i);
    lattice.point[size_t(i)] = octree.frame.cell_centre(leaf);
    lattice.cell[size_t(i)] = octree.frame.cell_size(leaf.level);
    lattice.solid[size_t(i)] = octree.cell_class[size_t(i)] != octree::CellClass::exterior;
    all[size_t(i)] = i;
  }
  const auto adjacency = octree::detail::leaf_neighbours(tree, all, octree::Connectivity::face);
  for (Index i = 0; i < n; ++i)
    for (const Index j : adjacency.of(size_t(i)))
      if (i < j) lattice.pairs.emplace_back(i, j);
  return lattice;
}

}  // namespace octometric::sizing
