// LinearOctree::balance: minimal 2:1 refinement in one sweep from the finest level to the
// coarsest, no fixed-point rounds.
//
// A tree is balanced under connectivity c iff every internal node P (level >= 1) has all
// its c-neighbours N = neighbour(P, d) present as nodes, i.e. parent(N) internal: the
// leaves of P that touch P's d-side are at least one level finer than P, and must not meet
// a leaf coarser than P. So the internal nodes of the minimal balanced refinement are the
// closure of the old internal nodes under
//   (a) P internal => parent(P) internal,
//   (b) P internal => parent(neighbour(P, d)) internal, for every d of c,
// and both rules map level l to level l - 1. parent(neighbour(P, d)) is parent(P) unless
// the step leaves the parent, and then it is neighbour(parent(P), d') with d' the part of
// d pointing outwards from P's position in its parent: 3 (face), 6 (face_edge) or
// 7 (face_edge_vertex) octants besides the parent.
//
// Sweep, level m from the deepest - 2 up to 0: the candidates at level m are the images
// under (b) of the old parents-of-leaves at level m + 1 (seeds; an old internal node
// without leaf children needs no seed: its deeper leaves' seeds imply its constraints
// through (a)) and the images under (a) and (b) of the new internal nodes found at
// level m + 1. A candidate already internal in the old tree is dropped (its consequences
// come from the seeds); the others are new internal nodes. Each level sorts its
// candidates' keys once and finds them in the leaf array by a forward galloping sweep,
// so the whole is O(n log n) and touches the leaf array ~ (#levels) times. The result is
// the unique minimal refinement (every node added is forced), which is what the
// brute-force "refine the coarser of a violating pair until none" reaches too.
#include <algorithm>
#include <array>
#include <limits>
#include <string>

#include "core/assert.hpp"
#include "core/error.hpp"
#include "octree/leaf_search.hpp"
#include "octree/linear_octree.hpp"

namespace octometric::octree {
namespace {

using leaf_search::child_position;
using leaf_search::Offset;
using leaf_search::outward_directions;
using leaf_search::parent_fast;

// Appends the keys of g's same-size neighbours along `outward` that lie inside the root.
void push_outward_neighbours(const Octant& g, const std::vector<Offset>& outward,
                             std::vector<std::uint64_t>& keys) {
  for (const Offset& d : outward) {
    Octant q;
    if (leaf_search::neighbour_fast(g, d.dx, d.dy, d.dz, q)) keys.push_back(morton_key(q));
  }
}

// Emits the leaves of the balanced tree inside `o` in Morton order. `created[l]` holds the
// sorted keys of the new internal nodes at level l and `next[l]` the first not yet
// visited: a preorder walk meets each level's nodes in key order.
void emit(const Octant& o, const std::vector<std::vector<std::uint64_t>>& created,
          std::array<size_t, kMaxLevel + 1>& next, std::vector<Octant>& out) {
  const size_t l = size_t(o.level);
  if (next[l] < created[l].size() && created[l][next[l]] == morton_key(o)) {
    ++next[l];
    const std::uint32_t h = o.length() >> 1;
    const std::int8_t level = std::int8_t(o.level + 1);
    for (int k = 0; k < 8; ++k)
      emit(Octant{o.x + ((k & 1) ? h : 0u), o.y + ((k & 2) ? h : 0u), o.z + ((k & 4) ? h : 0u),
                  level},
           created, next, out);
  } else {
    out.push_back(o);
  }
}

LeafRemap identity_remap(size_t n) {
  LeafRemap r;
  r.old2new.resize(n + 1);
  r.new2old.resize(n);
  for (size_t i = 0; i < n; ++i) r.old2new[i] = r.new2old[i] = Index(i);
  r.old2new[n] = Index(n);
  return r;
}

}  // namespace

LeafRemap LinearOctree::balance(Connectivity c) {
  const size_t n = leaves_.size();
  const auto& outward = outward_directions(c);

  // Leaves grouped by level, each group in Morton order (counting sort).
  std::array<Index, kMaxLevel + 2> start{};
  for (const Octant& o : leaves_) ++start[size_t(o.level) + 1];
  int deepest = 0;
  for (int l = 0; l <= kMaxLevel; ++l)
    if (start[size_t(l) + 1] > 0) deepest = l;
  if (deepest < 2) return identity_remap(n);
  for (int l = 0; l <= kMaxLevel; ++l) start[size_t(l) + 1] += start[size_t(l)];
  std::vector<Index> by_level(n);
  {
    std::array<Index, kMaxLevel + 2> fill = start;
    for (size_t i = 0; i < n; ++i) by_level[size_t(fill[size_t(leaves_[i].level)]++)] = Index(i);
  }

  std::vector<std::vector<std::uint64_t>> created(kMaxLevel + 1);
  std::vector<std::uint64_t> candidates, from_finer;
  size_t num_created = 0;
  for (int m = deepest - 2; m >= 0; --m) {
    candidates.swap(from_finer);
    from_finer.clear();
    // Seeds: the parents P (level m + 1) of the leaves at level m + 2 need their
    // neighbours present, i.e. the neighbours of G = parent(P) outwards from P internal.
    Octant last_parent{kRootLength, 0, 0, 0};  // no octant's anchor
    for (Index s = start[size_t(m) + 2]; s < start[size_t(m) + 3]; ++s) {
      const Octant p = parent_fast(leaves_[size_t(by_level[size_t(s)])]);
      if (p == last_parent) continue;  // leaf siblings are consecutive within a level
      last_parent = p;
      push_outward_neighbours(parent_fast(p), outward[size_t(child_position(p))], candidates);
    }
    std::sort(candidates.begin(), candidates.end());
    candidates.erase(std::unique(candidates.begin(), candidates.end()), candidates.end());

    Index pos = 0;
    for (const std::uint64_t key : candidates) {
      const Octant y = from_morton_key(key, m);
      pos = leaf_search::gallop_last_leaf_at_or_before(leaves_, leaf_search::anchor_of(y), pos);
      if (leaves_[size_t(pos)].level > m) continue;  // subdivided in the old tree already
      created[size_t(m)].push_back(key);
      if (m == 0) continue;
      const Octant py = parent_fast(y);
      from_finer.push_back(morton_key(py));
      push_outward_neighbours(py, outward[size_t(child_position(y))], from_finer);
    }
    num_created += created[size_t(m)].size();
  }
  if (num_created == 0) return identity_remap(n);
  if (n + 7 * num_created > size_t(std::numeric_limits<Index>::max()))
    throw ResourceLimit("octree balance: " + std::to_string(n + 7 * num_created) +
                        " leaves exceed the index range");

  LeafRemap remap;
  remap.old2new.resize(n + 1);
  remap.new2old.reserve(n + 7 * num_created);
  std::vector<Octant> out;
  out.reserve(n + 7 * num_created);
  std::array<size_t, kMaxLevel + 1> next{};
  for (size_t i = 0; i < n; ++i) {
    remap.old2new[i] = Index(out.size());
    emit(leaves_[i], created, next, out);
    remap.new2old.resize(out.size(), Index(i));
  }
  remap.old2new[n] = Index(out.size());
  for (int l = 0; l <= kMaxLevel; ++l)
    OM_ASSERT(next[size_t(l)] == created[size_t(l)].size(),
              "balance: a new internal node lies outside every old leaf");
  leaves_ = std::move(out);
  state_ = leaf_search::fresh_tree_state();
  return remap;
}

}  // namespace octometric::octree
