// The separation criterion of Tchon et al. §3.2: around each boundary leaf i, the
// extended neighbourhood E(i) = ∪_{j ∈ N_v^b(i) ∪ {i}} N_v^w(j) must split into exactly
// two vertex-connected components, an interior and an exterior one.
//
// i itself counts among the j: N_v^b(i) read as the closed neighbourhood. Without it a
// boundary leaf with no boundary vertex-neighbour would have E(i) = ∅ and always fail,
// and on a flat wall one cell thick E(i) would miss the cells right above and below i.
#include <algorithm>
#include <array>
#include <cstddef>
#include <numeric>

#include "core/assert.hpp"
#include "octree/build_steps.hpp"

namespace octometric::octree {
namespace {

// Integer closed box of a leaf: [lo, hi] per axis, in index units.
struct IntBox {
  std::uint32_t lo[3], hi[3];
};

IntBox int_box(const Octant& o) {
  const std::uint32_t l = o.length();
  return {{o.x, o.y, o.z}, {o.x + l, o.y + l, o.z + l}};
}

struct Scratch {
  std::vector<Index> parent;
  std::vector<std::uint64_t> keys;  ///< (box lo x << 32) | position in E, sorted
  std::vector<IntBox> boxes;        ///< in key order
  std::vector<CellClass> classes;   ///< in key order
  std::vector<Index> around, around_j;
};

Index find(std::vector<Index>& parent, Index a) {
  while (parent[size_t(a)] != a) {
    parent[size_t(a)] = parent[size_t(parent[size_t(a)])];
    a = parent[size_t(a)];
  }
  return a;
}

// The test of cells_split_in_two for an E without duplicates (the precondition the
// callers establish, by sorting or by stamps): components of E under vertex adjacency,
// by a sweep along x over the closed integer boxes (disjoint leaves share a vertex iff
// their closed boxes intersect).
bool distinct_cells_split_in_two(const LinearOctree& tree, const std::vector<CellClass>& cls,
                                 const std::vector<Index>& e, Scratch& s) {
  const Index k = Index(e.size());
  bool any_in = false, any_out = false;
  for (const Index c : e) {
    any_in = any_in || cls[size_t(c)] == CellClass::interior;
    any_out = any_out || cls[size_t(c)] == CellClass::exterior;
  }
  if (!any_in || !any_out) return false;
  s.keys.resize(size_t(k));
  for (Index a = 0; a < k; ++a)
    s.keys[size_t(a)] = (std::uint64_t(tree.leaf(e[size_t(a)]).x) << 32) | std::uint64_t(a);
  std::sort(s.keys.begin(), s.keys.end());
  s.boxes.resize(size_t(k));
  s.classes.resize(size_t(k));
  s.parent.resize(size_t(k));
  for (Index p = 0; p < k; ++p) {
    const Index c = e[size_t(s.keys[size_t(p)] & 0xffffffffu)];
    s.boxes[size_t(p)] = int_box(tree.leaf(c));
    s.classes[size_t(p)] = cls[size_t(c)];
    s.parent[size_t(p)] = p;
  }
  Index components = k;
  for (Index p = 0; p < k; ++p) {
    const IntBox& a = s.boxes[size_t(p)];
    for (Index q = p + 1; q < k; ++q) {
      const IntBox& b = s.boxes[size_t(q)];
      if (b.lo[0] > a.hi[0]) break;
      if (b.lo[1] > a.hi[1] || a.lo[1] > b.hi[1] || b.lo[2] > a.hi[2] || a.lo[2] > b.hi[2])
        continue;
      // An interior cell touching an exterior one: their component is not one side.
      if (s.classes[size_t(p)] != s.classes[size_t(q)]) return false;
      const Index ra = find(s.parent, p), rb = find(s.parent, q);
      if (ra != rb) {
        s.parent[size_t(std::max(ra, rb))] = std::min(ra, rb);
        --components;
      }
    }
  }
  // Every component is of one class and both classes occur: two components means one
  // interior and one exterior.
  return components == 2;
}

void add_open(const std::vector<CellClass>& cls, std::span<const Index> cells,
              std::vector<Index>& e) {
  for (const Index c : cells)
    if (cls[size_t(c)] != CellClass::boundary) e.push_back(c);
}

void sort_unique(std::vector<Index>& v) {
  std::sort(v.begin(), v.end());
  v.erase(std::unique(v.begin(), v.end()), v.end());
}

}  // namespace

bool leaf_passes_separation(const LinearOctree& tree, const std::vector<CellClass>& cell_class,
                            Index boundary_leaf, std::vector<Index>& scratch) {
  OM_ASSERT(cell_class.size() == size_t(tree.size()), "leaf_passes_separation: classes mismatch");
  OM_ASSERT(cell_class[size_t(boundary_leaf)] == CellClass::boundary,
            "leaf_passes_separation: not a boundary leaf");
  Scratch s;
  std::vector<Index>& e = scratch;
  e.clear();
  tree.neighbours(boundary_leaf, Connectivity::face_edge_vertex, s.around);
  add_open(cell_class, s.around, e);
  for (const Index j : s.around) {
    if (cell_class[size_t(j)] != CellClass::boundary) continue;
    tree.neighbours(j, Connectivity::face_edge_vertex, s.around_j);
    add_open(cell_class, s.around_j, e);
  }
  sort_unique(e);
  return distinct_cells_split_in_two(tree, cell_class, e, s);
}

namespace detail {

bool cells_split_in_two(const LinearOctree& tree, const std::vector<CellClass>& cell_class,
                        std::vector<Index>& e, std::vector<Index>& parent) {
  Scratch s;
  s.parent.swap(parent);
  sort_unique(e);
  const bool ok = distinct_cells_split_in_two(tree, cell_class, e, s);
  s.parent.swap(parent);
  return ok;
}

std::vector<char> separation_flags(const LinearOctree& tree,
                                   const std::vector<CellClass>& cell_class,
                                   std::span<const Index> boundary_leaves) {
  OM_ASSERT(cell_class.size() == size_t(tree.size()), "separation_flags: classes mismatch");
  // Blocks of consecutive boundary leaves (Morton order: close in space), each with the
  // neighbour lists of its leaves and of their boundary neighbours outside the block,
  // so a list is computed about once instead of once per boundary leaf that reads it.
  constexpr std::ptrdiff_t kBlock = 2048;
  const std::ptrdiff_t n = std::ptrdiff_t(boundary_leaves.size());
  const std::ptrdiff_t blocks = (n + kBlock - 1) / kBlock;
  std::vector<char> pass(size_t(n), 0);
#pragma omp parallel if (blocks > 1)
  {
    Scratch s;
    std::vector<Index> e, extra, around;
    // stamp[c] = the boundary leaf whose E last took c: removes duplicates without sorting.
    std::vector<Index> stamp(size_t(tree.size()), -1);
    auto add = [&](std::span<const Index> cells, Index i) {
      for (const Index c : cells)
        if (cell_class[size_t(c)] != CellClass::boundary && stamp[size_t(c)] != i) {
          stamp[size_t(c)] = i;
          e.push_back(c);
        }
    };
    Adjacency own, other;
    auto lists = [&](std::span<const Index> leaves, Adjacency& adj) {
      adj.offsets.assign(1, 0);
      adj.ids.clear();
      for (const Index i : leaves) {
        tree.neighbours(i, Connectivity::face_edge_vertex, around);
        adj.ids.insert(adj.ids.end(), around.begin(), around.end());
        adj.offsets.push_back(std::int64_t(adj.ids.size()));
      }
    };
#pragma omp for schedule(dynamic, 1)
    for (std::ptrdiff_t b = 0; b < blocks; ++b) {
      const std::ptrdiff_t first = b * kBlock, last = std::min(n, first + kBlock);
      const std::span<const Index> block =
          boundary_leaves.subspan(size_t(first), size_t(last - first));
      lists(block, own);
      extra.clear();
      for (size_t k = 0; k < block.size(); ++k)
        for (const Index j : own.of(k))
          if (cell_class[size_t(j)] == CellClass::boundary &&
              !std::binary_search(block.begin(), block.end(), j))
            extra.push_back(j);
      sort_unique(extra);
      lists(extra, other);
      auto neighbours_of = [&](Index j) {
        const auto it = std::lower_bound(block.begin(), block.end(), j);
        if (it != block.end() && *it == j) return own.of(size_t(it - block.begin()));
        return other.of(size_t(std::lower_bound(extra.begin(), extra.end(), j) - extra.begin()));
      };
      for (size_t k = 0; k < block.size(); ++k) {
        const Index i = block[k];
        e.clear();
        add(own.of(k), i);
        for (const Index j : own.of(k))
          if (cell_class[size_t(j)] == CellClass::boundary) add(neighbours_of(j), i);
        pass[size_t(first) + k] = char(distinct_cells_split_in_two(tree, cell_class, e, s));
      }
    }
  }
  return pass;
}

std::vector<char> separation_stale(const LinearOctree& tree,
                                   const std::vector<CellClass>& cell_class,
                                   const std::vector<char>& changed) {
  OM_ASSERT(changed.size() == size_t(tree.size()), "separation_stale: flags mismatch");
  std::vector<char> stale = changed;
  std::vector<Index> from;
  for (Index i = 0; i < tree.size(); ++i)
    if (changed[size_t(i)]) from.push_back(i);
  // Round 1: N_v(C); round 2: N_v of the boundary leaves met in round 1 outside C.
  for (int round = 0; round < 2 && !from.empty(); ++round) {
    const Adjacency adj = leaf_neighbours(tree, from, Connectivity::face_edge_vertex);
    std::vector<Index> next;
    for (const Index j : adj.ids) {
      if (stale[size_t(j)]) continue;
      stale[size_t(j)] = 1;
      if (cell_class[size_t(j)] == CellClass::boundary) next.push_back(j);
    }
    sort_unique(next);
    from.swap(next);
  }
  return stale;
}

}  // namespace detail
}  // namespace octometric::octree
