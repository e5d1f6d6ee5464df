#include "octree/linear_octree.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <functional>
#include <limits>
#include <string>

#include "core/assert.hpp"
#include "core/error.hpp"
#include "octree/leaf_search.hpp"

namespace octometric::octree {

LinearOctree::LinearOctree() : leaves_{Octant{}}, state_(leaf_search::fresh_tree_state()) {}

LinearOctree::LinearOctree(std::vector<Octant> leaves)
    : leaves_(std::move(leaves)), state_(leaf_search::fresh_tree_state()) {
  OM_ASSERT(is_valid(), "linear octree leaves must be Morton-sorted, disjoint and cover the root");
}

Index LinearOctree::find_leaf(std::uint32_t x, std::uint32_t y, std::uint32_t z) const {
  return leaf_search::last_leaf_at_or_before(leaves_, leaf_search::Point{x, y, z});
}

Index LinearOctree::find_leaf_near(std::uint32_t x, std::uint32_t y, std::uint32_t z,
                                   Index hint) const {
  hint = std::clamp(hint, Index(0), size() - 1);
  return leaf_search::gallop_last_leaf_at_or_before(leaves_, leaf_search::Point{x, y, z}, hint);
}

Index LinearOctree::find_leaf_containing(const Octant& o) const {
  const Index j = leaf_search::last_leaf_at_or_before(leaves_, leaf_search::anchor_of(o));
  return leaves_[size_t(j)].level <= o.level ? j : -1;
}

std::pair<Index, Index> LinearOctree::leaves_inside(const Octant& o) const {
  const Index first = leaf_search::last_leaf_at_or_before(leaves_, leaf_search::anchor_of(o));
  const Octant& f = leaves_[size_t(first)];
  if (f.level <= o.level) {
    // `o` is a leaf, or lies strictly inside one: no leaf is inside it.
    return f.level == o.level ? std::pair{first, first + 1} : std::pair{first, first};
  }
  // Leaf `first` holds o's anchor and is finer, so it is the first leaf inside o; the last
  // one is the last leaf whose anchor key is before the end of o's key range.
  const std::uint32_t e = o.length() - 1;  // o's far corner: the last key inside o
  const Index last = leaf_search::gallop_last_leaf_at_or_before(
      leaves_, leaf_search::Point{o.x + e, o.y + e, o.z + e}, first);
  return {first, last + 1};
}

namespace {

using leaf_search::anchor_of;
using leaf_search::gallop_last_leaf_at_or_before;

// Child mask (bit k: child k) of the children of a neighbour N that touch the leaf across
// direction d: where d goes +1 along an axis N lies above the leaf, so only children in
// N's lower half touch it; -1 the upper half; 0 both. Indexed by (dx+1) + 3(dy+1) + 9(dz+1).
constexpr std::array<std::uint8_t, 27> make_contact_children() {
  std::array<std::uint8_t, 27> table{};
  for (int dz = -1; dz <= 1; ++dz)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        const int d[3] = {dx, dy, dz};
        std::uint8_t mask = 0;
        for (int k = 0; k < 8; ++k) {
          bool ok = true;
          for (int a = 0; a < 3; ++a) {
            const int b = (k >> a) & 1;
            ok = ok && !(d[a] == 1 && b == 1) && !(d[a] == -1 && b == 0);
          }
          if (ok) mask = std::uint8_t(mask | (1u << k));
        }
        table[size_t((dx + 1) + 3 * (dy + 1) + 9 * (dz + 1))] = mask;
      }
  return table;
}
constexpr std::array<std::uint8_t, 27> kContactChildren = make_contact_children();

// Appends the leaves inside the subdivided octant `n` that touch the contact region given
// by `mask` (kContactChildren of the direction from the leaf to n), ascending. `pos` is the
// first leaf inside n, and is left somewhere inside n (a search hint). Children are
// visited in Morton order: those in between that are leaves are stepped over, otherwise a
// short forward gallop finds the next one. Recurses only into children that touch the
// contact region, so the cost follows the number of touching leaves, not of leaves in n.
void collect_touching(const std::vector<Octant>& leaves, const Octant& n, std::uint8_t mask,
                      Index& pos, std::vector<Index>& out) {
  const std::uint32_t h = n.length() >> 1;
  const std::int8_t level = std::int8_t(n.level + 1);
  Index j = pos;
  int at = 0;  // j is the first leaf of child `at`, while `valid`
  bool valid = true;
  for (unsigned m = mask; m; m &= m - 1) {
    const int k = std::countr_zero(m);
    while (valid && at < k) {
      if (leaves[size_t(j)].level != level) valid = false;
      ++j;
      ++at;
    }
    const Octant c{n.x + ((k & 1) ? h : 0u), n.y + ((k & 2) ? h : 0u), n.z + ((k & 4) ? h : 0u),
                   level};
    if (!valid) j = gallop_last_leaf_at_or_before(leaves, anchor_of(c), j);
    if (leaves[size_t(j)].level == level) {
      out.push_back(j++);  // the child is a leaf (n is subdivided: nothing coarser holds it)
      at = k + 1;
      valid = true;
    } else {
      collect_touching(leaves, c, mask, j, out);
      valid = false;
    }
  }
  pos = j;
}

// Which children of a block octant q touch leaf o (o has q's children's size) with a
// contact a connectivity admits. Indexed by [need - 1][offset of q's child 0 from o in
// lengths, each axis in -2..1, as (bx+2) + 4(by+2) + 16(bz+2)]: bit k set for child k.
constexpr std::array<std::array<std::uint8_t, 64>, 3> make_admitted_children() {
  std::array<std::array<std::uint8_t, 64>, 3> table{};
  for (int need = 1; need <= 3; ++need)
    for (int b = 0; b < 64; ++b) {
      const int base[3] = {(b & 3) - 2, ((b >> 2) & 3) - 2, ((b >> 4) & 3) - 2};
      std::uint8_t mask = 0;
      for (int k = 0; k < 8; ++k) {
        int nonzero = 0;
        bool near = true;
        for (int a = 0; a < 3; ++a) {
          const int d = base[a] + ((k >> a) & 1);
          near = near && d >= -1 && d <= 1;
          nonzero += d != 0;
        }
        if (near && nonzero > 0 && 4 - nonzero >= need) mask = std::uint8_t(mask | (1u << k));
      }
      table[size_t(need - 1)][size_t(b)] = mask;
    }
  return table;
}
constexpr std::array<std::array<std::uint8_t, 64>, 3> kAdmittedChildren = make_admitted_children();

// Appends the leaves inside the subdivided octant q (q = the parent of leaf o, or one of
// the parent's neighbours, so o has the size of q's children) adjacent to o with contact
// >= need, ascending. `first` is the first leaf inside q. Visits only the children of q
// that are admitted neighbours of o (26 over the whole block for face_edge_vertex): each
// is found by a short forward gallop (usually the next leaf) and is either a leaf or
// descended into towards o; subtrees away from o are never walked.
void collect_inside(const std::vector<Octant>& leaves, const Octant& q, Index first,
                    const Octant& o, int need, std::vector<Index>& out) {
  const std::uint32_t len = o.length();
  const int shift = kMaxLevel - o.level;  // len = 2^shift
  const int base[3] = {int((std::int64_t(q.x) - std::int64_t(o.x)) >> shift),
                       int((std::int64_t(q.y) - std::int64_t(o.y)) >> shift),
                       int((std::int64_t(q.z) - std::int64_t(o.z)) >> shift)};
  unsigned mask = kAdmittedChildren[size_t(need - 1)]
                                   [size_t((base[0] + 2) + 4 * (base[1] + 2) + 16 * (base[2] + 2))];
  Index j = first;
  int at = 0;  // j is the first leaf of child `at`, while `valid`
  bool valid = true;
  while (mask) {
    const int k = std::countr_zero(mask);
    mask &= mask - 1;
    // children between that are leaves are stepped over; a subdivided one needs a search
    while (valid && at < k) {
      if (leaves[size_t(j)].level != o.level) valid = false;
      ++j;
      ++at;
    }
    const Octant c{q.x + ((k & 1) ? len : 0u), q.y + ((k & 2) ? len : 0u),
                   q.z + ((k & 4) ? len : 0u), o.level};
    if (!valid) j = gallop_last_leaf_at_or_before(leaves, anchor_of(c), j);
    if (leaves[size_t(j)].level == c.level) {
      out.push_back(j++);  // the child is a leaf
      at = k + 1;
      valid = true;
    } else {
      const int d[3] = {base[0] + (k & 1), base[1] + ((k >> 1) & 1), base[2] + ((k >> 2) & 1)};
      collect_touching(leaves, c,
                       kContactChildren[size_t((d[0] + 1) + 3 * (d[1] + 1) + 9 * (d[2] + 1))], j,
                       out);
      valid = false;  // j is somewhere inside c
    }
  }
}

}  // namespace

void LinearOctree::neighbours(Index i, Connectivity c, std::vector<Index>& out) const {
  NeighbourCache cache;
  neighbours(i, c, out, cache);
}

void LinearOctree::neighbours(Index i, Connectivity c, std::vector<Index>& out,
                              NeighbourCache& cache) const {
  // The c-neighbours of o lie in its parent p and in p's neighbours outwards from o: a
  // 2x2x2 block of p-sized octants around o, 4 (face), 7 (face_edge) or 8 of them inside
  // the root. Each block octant is found by one galloping search (its first leaf, or the
  // leaf holding it) started near the answer, and siblings share p so the cache makes
  // their searches once. A block octant inside a leaf (coarser than o) gives that leaf,
  // adjacent to o with an admitted contact; a subdivided one gives its leaves touching o
  // (collect_inside).
  out.clear();
  const Octant o = leaves_[size_t(i)];
  if (o.level == 0) return;
  const int need = leaf_search::min_contact(c);
  const Octant p = leaf_search::parent_fast(o);

  const Octant none{kRootLength, 0, 0, 0};
  if (cache.state_ != state_) {
    cache.blocks_[0].parent = cache.blocks_[1].parent = none;
    cache.state_ = state_;
  }
  if (cache.blocks_[size_t(cache.current_)].parent != p) {
    cache.current_ ^= 1;
    cache.blocks_[size_t(cache.current_)].parent = p;
    cache.blocks_[size_t(cache.current_)].found.fill(-1);
  }
  NeighbourCache::Block& current = cache.blocks_[size_t(cache.current_)];
  const NeighbourCache::Block& previous = cache.blocks_[size_t(cache.current_ ^ 1)];
  const bool have_previous = previous.parent != none;

  // The block, in the order of outward_directions (faces, edges, the vertex): each octant
  // beyond p is searched from the answer for the same direction around the previous
  // parent if the cache has one (consecutive parents are close, so are their blocks), else
  // from the answer for its direction less one step (an adjacent octant of the block,
  // found just before: octants beyond the same coarse boundary are close to each other in
  // the leaf array even when far from i).
  struct Item {
    Octant q;
    int d;  // (dx+1) + 3(dy+1) + 9(dz+1)
    Index found;
  };
  Item block[8];
  int count = 0;
  auto find = [&](const Octant& q, int d, Index fallback) {
    Index& f = current.found[size_t(d)];
    if (f < 0) {
      const Index before = have_previous ? previous.found[size_t(d)] : -1;
      f = gallop_last_leaf_at_or_before(leaves_, anchor_of(q), before >= 0 ? before : fallback);
    }
    return f;
  };
  block[count++] = {p, 13, find(p, 13, i)};
  for (const leaf_search::Offset& d :
       leaf_search::outward_directions(c)[size_t(leaf_search::child_position(o))]) {
    Octant q;
    if (!leaf_search::neighbour_fast(p, d.dx, d.dy, d.dz, q)) continue;
    // the direction less its first nonzero step (p itself for a face, a face for an edge,
    // an edge for the vertex): also outward and inside the root, so already searched
    int r[3] = {d.dx, d.dy, d.dz};
    for (int a = 0; a < 3; ++a)
      if (r[a] != 0) {
        r[a] = 0;
        break;
      }
    const Index near = current.found[size_t((r[0] + 1) + 3 * (r[1] + 1) + 9 * (r[2] + 1))];
    const int dir = (d.dx + 1) + 3 * (d.dy + 1) + 9 * (d.dz + 1);
    block[count++] = {q, dir, find(q, dir, near)};
  }
  // Sorted by answer, which is Morton order: the block octants are disjoint, so their first
  // leaves are ordered as they are, and ones inside the same coarse leaf tie.
  for (int k = 1; k < count; ++k)  // insertion sort of at most 8
    for (int m = k; m > 0 && block[m].found < block[m - 1].found; --m)
      std::swap(block[m], block[m - 1]);

  // In Morton order, so the output comes out ascending (a coarse leaf holding several block
  // octants holds consecutive ones: its key range is an interval).
  for (int k = 0; k < count; ++k) {
    const Index j = block[k].found;
    if (leaves_[size_t(j)].level <= block[k].q.level) {
      if (out.empty() || out.back() != j) out.push_back(j);
    } else {
      collect_inside(leaves_, block[k].q, j, o, need, out);
    }
  }
  OM_ASSERT(std::adjacent_find(out.begin(), out.end(), std::greater_equal<Index>()) == out.end(),
            "neighbours: output not strictly ascending");
}

LeafRemap LinearOctree::refine(const std::vector<char>& mark) {
  OM_ASSERT(mark.size() == leaves_.size(), "refine: one mark per leaf");
  size_t count = 0;
  for (size_t i = 0; i < leaves_.size(); ++i)
    count += (mark[i] && leaves_[i].level < kMaxLevel) ? 8 : 1;
  if (count > size_t(std::numeric_limits<Index>::max()))
    throw ResourceLimit("octree refine: " + std::to_string(count) +
                        " leaves exceed the index range");
  LeafRemap remap;
  remap.old2new.resize(leaves_.size() + 1);
  remap.new2old.resize(count);
  std::vector<Octant> out;
  out.reserve(count);
  for (size_t i = 0; i < leaves_.size(); ++i) {
    remap.old2new[i] = Index(out.size());
    const Octant& o = leaves_[i];
    if (mark[i] && o.level < kMaxLevel) {
      for (int k = 0; k < 8; ++k) {
        remap.new2old[out.size()] = Index(i);
        out.push_back(child(o, k));
      }
    } else {
      remap.new2old[out.size()] = Index(i);
      out.push_back(o);
    }
  }
  remap.old2new.back() = Index(out.size());
  if (out.size() != leaves_.size()) state_ = leaf_search::fresh_tree_state();
  leaves_ = std::move(out);
  return remap;
}

bool LinearOctree::is_balanced(Connectivity c) const {
  // A leaf o is adjacent to a leaf more than one level coarser exactly when that leaf holds
  // a c-neighbour of o's parent p (it lies beside p, aligned to a coarser grid). So check
  // the neighbours of each distinct parent of leaves once: up to |directions| searches per
  // sibling group, in z, y, x order so that each gallops from the previous answer.
  const int max_nonzero = 4 - leaf_search::min_contact(c);
  Octant last_parent{kRootLength, 0, 0, 0};  // no octant's anchor
  for (size_t i = 0; i < leaves_.size(); ++i) {
    if (leaves_[i].level < 2) continue;
    const Octant p = leaf_search::parent_fast(leaves_[i]);
    if (p == last_parent) continue;  // siblings are consecutive unless subdivided
    last_parent = p;
    Index hint = Index(i);
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const int nonzero = (dx != 0) + (dy != 0) + (dz != 0);
          Octant q;
          if (nonzero == 0 || nonzero > max_nonzero ||
              !leaf_search::neighbour_fast(p, dx, dy, dz, q))
            continue;
          hint = gallop_last_leaf_at_or_before(leaves_, anchor_of(q), hint);
          if (leaves_[size_t(hint)].level < p.level) return false;
        }
  }
  return true;
}

bool LinearOctree::is_valid() const {
  // Aligned octants whose key ranges follow each other without gap from 0 to the root's
  // end are sorted, disjoint and a complete cover.
  if (leaves_.empty()) return false;
  std::uint64_t expected = 0;
  for (const Octant& o : leaves_) {
    if (o.level < 0 || o.level > kMaxLevel) return false;
    const std::uint32_t len = o.length();
    if (o.x >= kRootLength || o.y >= kRootLength || o.z >= kRootLength) return false;
    if ((o.x | o.y | o.z) & (len - 1)) return false;
    if (morton_key(o) != expected) return false;
    expected += morton_span(o);
  }
  return expected == morton_span(Octant{});
}

namespace {

std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

}  // namespace

std::uint64_t LinearOctree::checksum() const {
  std::uint64_t h = splitmix64(leaves_.size());
  for (const Octant& o : leaves_) {
    h = splitmix64(h ^ morton_key(o));
    h = splitmix64(h ^ std::uint64_t(o.level));
  }
  return h;
}

std::vector<Index> LinearOctree::level_histogram() const {
  std::vector<Index> h;
  for (const Octant& o : leaves_) {
    if (size_t(o.level) >= h.size()) h.resize(size_t(o.level) + 1, 0);
    ++h[size_t(o.level)];
  }
  return h;
}

LeafRemap compose(const LeafRemap& a, const LeafRemap& b) {
  OM_ASSERT(a.new2old.size() + 1 == b.old2new.size(),
            "compose: the second remap must start from the tree the first produced");
  LeafRemap r;
  r.old2new.resize(a.old2new.size());
  for (size_t i = 0; i < a.old2new.size(); ++i) r.old2new[i] = b.old2new[size_t(a.old2new[i])];
  r.new2old.resize(b.new2old.size());
  for (size_t i = 0; i < b.new2old.size(); ++i) r.new2old[i] = a.new2old[size_t(b.new2old[i])];
  return r;
}

}  // namespace octometric::octree
