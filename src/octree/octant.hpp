#pragma once
// Octant algebra (p4est style): an octant is a small value — integer anchor (x, y, z) in
// units of the finest level, and its level. The root is level 0 with length 2^kMaxLevel.
// Everything here is a pure function; no octant knows its tree.
#include <array>
#include <cstdint>
#include <vector>

namespace octometric::octree {

constexpr int kMaxLevel = 21;                           ///< 3 × 21 bits fit one Morton key
constexpr std::uint32_t kRootLength = 1u << kMaxLevel;  ///< root edge in index units

struct Octant {
  std::uint32_t x = 0, y = 0, z = 0;  ///< anchor (minimum corner), multiples of length()
  std::int8_t level = 0;              ///< 0 = root, kMaxLevel = finest

  std::uint32_t length() const { return kRootLength >> level; }
  bool operator==(const Octant&) const = default;
};
static_assert(sizeof(Octant) == 16, "a leaf is 16 bytes: the leaf array is the tree");

namespace detail {
// Bit i of v to bit 3i (v < 2^21), by the usual shift-and-mask cascade (no pdep).
constexpr std::uint64_t spread_bits(std::uint64_t v) {
  v &= 0x1fffff;
  v = (v | v << 32) & 0x1f00000000ffffULL;
  v = (v | v << 16) & 0x1f0000ff0000ffULL;
  v = (v | v << 8) & 0x100f00f00f00f00fULL;
  v = (v | v << 4) & 0x10c30c30c30c30c3ULL;
  v = (v | v << 2) & 0x1249249249249249ULL;
  return v;
}
// Inverse of spread_bits: bits 3i of v to bit i.
constexpr std::uint32_t compact_bits(std::uint64_t v) {
  v &= 0x1249249249249249ULL;
  v = (v ^ (v >> 2)) & 0x10c30c30c30c30c3ULL;
  v = (v ^ (v >> 4)) & 0x100f00f00f00f00fULL;
  v = (v ^ (v >> 8)) & 0x1f0000ff0000ffULL;
  v = (v ^ (v >> 16)) & 0x1f00000000ffffULL;
  v = (v ^ (v >> 32)) & 0x1fffffULL;
  return std::uint32_t(v);
}
}  // namespace detail

/// Interleaved bits of the anchor (x lowest, then y, then z): 63 bits. Inline, for the
/// hot loops (balance sorts keys by the million).
inline std::uint64_t morton_key(const Octant& o) {
  return detail::spread_bits(o.x) | detail::spread_bits(o.y) << 1 | detail::spread_bits(o.z) << 2;
}
/// Number of finest-level keys an octant spans: its descendants' keys are
/// [morton_key(o), morton_key(o) + morton_span(o)).
inline std::uint64_t morton_span(const Octant& o) {
  return std::uint64_t(1) << (3 * (kMaxLevel - o.level));
}
/// The octant at `level` whose anchor has this key (inverse of morton_key; the key must be
/// a multiple of the level's span for the anchor to be aligned).
inline Octant from_morton_key(std::uint64_t key, int level) {
  return Octant{detail::compact_bits(key), detail::compact_bits(key >> 1),
                detail::compact_bits(key >> 2), std::int8_t(level)};
}

/// Morton order of anchors; an ancestor sorts before its descendants (same anchor, lower
/// level first). Leaves of a linear octree are sorted by this.
bool morton_less(const Octant& a, const Octant& b);

/// Parent (precondition: level > 0).
Octant parent(const Octant& o);
/// Child k in Morton order: bit 0 of k → +x half, bit 1 → +y, bit 2 → +z
/// (precondition: level < kMaxLevel).
Octant child(const Octant& o, int k);
std::array<Octant, 8> children(const Octant& o);
/// Ancestor at `level` (<= o.level).
Octant ancestor(const Octant& o, int level);

/// a strictly contains b (a != b).
bool is_ancestor(const Octant& a, const Octant& b);
/// a contains b or a == b.
bool contains(const Octant& a, const Octant& b);
/// Interiors overlap (one contains the other).
bool overlaps(const Octant& a, const Octant& b);

/// The same-size octant displaced by (dx, dy, dz) ∈ {-1, 0, 1}³ lengths; false when it
/// falls outside the root (then `out` is untouched).
bool neighbour(const Octant& o, int dx, int dy, int dz, Octant& out);

/// Closed boxes touch or overlap: they share at least a vertex.
bool touches(const Octant& a, const Octant& b);

/// Connectivity of neighbourhoods: across faces (6), faces and edges (18), or faces,
/// edges and vertices (26).
enum class Connectivity { face = 6, face_edge = 18, face_edge_vertex = 26 };

/// The displacement directions of a connectivity (6, 18 or 26 of them), fixed order:
/// faces, then edges, then vertices, so each list is a prefix of the next.
const std::vector<std::array<int, 3>>& directions(Connectivity c);

/// How two touching, non-overlapping octants meet: 0 none (or overlapping), 1 a vertex,
/// 2 an edge (segment of positive length), 3 a face (area > 0).
int contact_dimension(const Octant& a, const Octant& b);

/// Whether a and b are adjacent under `c` (disjoint interiors, contact allowed by c).
bool adjacent(const Octant& a, const Octant& b, Connectivity c);

}  // namespace octometric::octree
