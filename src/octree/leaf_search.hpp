#pragma once
// Internal to the octree module: searches in a Morton-sorted leaf array, and the small
// octant kernels of the hot loops (neighbours, balance), inline. Keys are computed from
// the anchors on the fly: no key array beside the leaves, so a leaf stays 16 bytes.
#include <array>
#include <atomic>
#include <cstdint>
#include <vector>

#include "core/types.hpp"
#include "octree/octant.hpp"

namespace octometric::octree::leaf_search {

/// Identifies a leaf set for NeighbourCache: never 0, never reused within a process.
inline std::uint64_t fresh_tree_state() {
  static std::atomic<std::uint64_t> counter{0};
  return ++counter;
}

inline std::uint64_t point_key(std::uint32_t x, std::uint32_t y, std::uint32_t z) {
  return detail::spread_bits(x) | detail::spread_bits(y) << 1 | detail::spread_bits(z) << 2;
}

inline bool contains_fast(const Octant& a, const Octant& b) {
  if (a.level > b.level) return false;
  const std::uint32_t mask = ~(a.length() - 1);
  return ((b.x & mask) == a.x) & ((b.y & mask) == a.y) & ((b.z & mask) == a.z);
}

/// contact_dimension (octant.hpp), inline.
inline int contact_fast(const Octant& a, const Octant& b) {
  const std::uint32_t la = a.length(), lb = b.length();
  int positive = 0;
  const std::uint32_t ac[3] = {a.x, a.y, a.z}, bc[3] = {b.x, b.y, b.z};
  for (int k = 0; k < 3; ++k) {
    const std::uint32_t lo = ac[k] > bc[k] ? ac[k] : bc[k];
    const std::uint32_t ea = ac[k] + la, eb = bc[k] + lb;
    const std::uint32_t hi = ea < eb ? ea : eb;
    if (lo > hi) return 0;
    positive += hi > lo;
  }
  return positive == 3 ? 0 : positive + 1;
}

/// Smallest contact_dimension a connectivity admits.
inline int min_contact(Connectivity c) {
  return c == Connectivity::face ? 3 : (c == Connectivity::face_edge ? 2 : 1);
}

inline Octant parent_fast(const Octant& o) {
  const std::uint32_t mask = ~((o.length() << 1) - 1);
  return Octant{o.x & mask, o.y & mask, o.z & mask, std::int8_t(o.level - 1)};
}

/// Position k of o (level >= 1) among its parent's children (bit 0: +x half, ...).
inline int child_position(const Octant& o) {
  const std::uint32_t len = o.length();
  return ((o.x & len) ? 1 : 0) | ((o.y & len) ? 2 : 0) | ((o.z & len) ? 4 : 0);
}

/// Same-size neighbour displaced by (dx, dy, dz); false outside the root.
inline bool neighbour_fast(const Octant& o, int dx, int dy, int dz, Octant& out) {
  const std::int64_t len = o.length();
  const std::int64_t last = std::int64_t(kRootLength) - len;
  const std::int64_t x = std::int64_t(o.x) + dx * len;
  const std::int64_t y = std::int64_t(o.y) + dy * len;
  const std::int64_t z = std::int64_t(o.z) + dz * len;
  if (x < 0 || y < 0 || z < 0 || x > last || y > last || z > last) return false;
  out = Octant{std::uint32_t(x), std::uint32_t(y), std::uint32_t(z), o.level};
  return true;
}

struct Offset {
  int dx, dy, dz;
};

/// For a child in position k of its parent: the directions of c pointing outwards from
/// the parent on the child's side (each nonzero component +1 where the child is in the
/// upper half, -1 where in the lower): 3 (face), 6 (face_edge) or 7 (face_edge_vertex).
/// Their union over k is directions(c). The c-neighbours of the child lie in its parent
/// and in the parent's neighbours along these directions.
inline const std::array<std::vector<Offset>, 8>& outward_directions(Connectivity c) {
  auto make = [](Connectivity cc) {
    std::array<std::vector<Offset>, 8> out;
    for (int k = 0; k < 8; ++k) {
      const int sign[3] = {(k & 1) ? 1 : -1, (k & 2) ? 1 : -1, (k & 4) ? 1 : -1};
      for (const auto& d : directions(cc)) {
        bool outward = true;
        for (int a = 0; a < 3; ++a) outward = outward && (d[a] == 0 || d[a] == sign[a]);
        if (outward) out[size_t(k)].push_back({d[0], d[1], d[2]});
      }
    }
    return out;
  };
  static const auto face = make(Connectivity::face);
  static const auto face_edge = make(Connectivity::face_edge);
  static const auto all = make(Connectivity::face_edge_vertex);
  return c == Connectivity::face ? face : (c == Connectivity::face_edge ? face_edge : all);
}

/// A point (index coordinates) to search for: comparisons with leaf anchors in Morton order
/// by the most significant differing bit (Chan's trick), without interleaving anything.
struct Point {
  std::uint32_t x, y, z;
};
inline Point anchor_of(const Octant& o) {
  return Point{o.x, o.y, o.z};
}

/// Whether the highest set bit of a is below that of b.
inline bool msb_less(std::uint32_t a, std::uint32_t b) {
  return a < b && a < (a ^ b);
}

/// morton_key(anchor of a) <= point_key(p). At the same bit z is above y above x.
inline bool key_at_or_before(const Octant& a, const Point& p) {
  const std::uint32_t dx = a.x ^ p.x, dy = a.y ^ p.y, dz = a.z ^ p.z;
  std::uint32_t m = dz, av = a.z, pv = p.z;
  if (msb_less(m, dy)) {
    m = dy;
    av = a.y;
    pv = p.y;
  }
  if (msb_less(m, dx)) {
    av = a.x;
    pv = p.x;
  }
  return av <= pv;  // equal everywhere: true
}

/// The leaf whose anchor is the last at or before p in Morton order, among leaves
/// [lo, lo + len) given that the answer is in that range: branch-free halving.
inline Index last_at_or_before_in(const Octant* leaves, Index lo, Index len, const Point& p) {
  while (len > 1) {
    const Index half = len / 2;
    // both possible next probes, so that the load of the next step overlaps this one's
    __builtin_prefetch(leaves + lo + half / 2);
    __builtin_prefetch(leaves + lo + half + half / 2);
    lo = key_at_or_before(leaves[lo + half], p) ? lo + half : lo;
    len -= half;
  }
  return lo;
}

/// The leaf containing point p (the last leaf whose anchor is at or before p).
/// Precondition: leaves form a linear octree (leaf 0 has key 0). O(log #leaves).
inline Index last_leaf_at_or_before(const std::vector<Octant>& leaves, const Point& p) {
  return last_at_or_before_in(leaves.data(), 0, Index(leaves.size()), p);
}

/// Same result, by galloping from `hint`: O(log |result - hint|), so searches near the
/// previous answer (neighbours, sorted queries) stay in cache and take a few steps.
inline Index gallop_last_leaf_at_or_before(const std::vector<Octant>& leaves, const Point& p,
                                           Index hint) {
  const Octant* L = leaves.data();
  const std::int64_t n = std::int64_t(leaves.size());
  std::int64_t lo, hi;  // the answer is in [lo, hi)
  if (key_at_or_before(L[hint], p)) {
    lo = hint;
    std::int64_t step = 1;  // 64 bits: lo + step must not overflow near 2^31 leaves
    for (;;) {
      const std::int64_t probe = lo + step;
      if (probe >= n) {
        hi = n;
        break;
      }
      if (!key_at_or_before(L[probe], p)) {
        hi = probe;
        break;
      }
      lo = probe;
      step *= 2;
    }
  } else {
    hi = hint;
    std::int64_t step = 1;
    for (;;) {
      const std::int64_t probe = hi - step;
      if (probe <= 0) {
        lo = 0;  // leaf 0 has key 0
        break;
      }
      if (key_at_or_before(L[probe], p)) {
        lo = probe;
        break;
      }
      hi = probe;
      step *= 2;
    }
  }
  return last_at_or_before_in(L, Index(lo), Index(hi - lo), p);
}

}  // namespace octometric::octree::leaf_search
