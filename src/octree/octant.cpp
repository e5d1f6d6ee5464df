#include "octree/octant.hpp"

#include <algorithm>

namespace octometric::octree {

bool morton_less(const Octant& a, const Octant& b) {
  const std::uint64_t ka = morton_key(a), kb = morton_key(b);
  return ka < kb || (ka == kb && a.level < b.level);
}

Octant parent(const Octant& o) {
  const std::uint32_t mask = ~((o.length() << 1) - 1);
  return Octant{o.x & mask, o.y & mask, o.z & mask, std::int8_t(o.level - 1)};
}

Octant child(const Octant& o, int k) {
  const std::uint32_t h = o.length() >> 1;
  return Octant{o.x + ((k & 1) ? h : 0u), o.y + ((k & 2) ? h : 0u), o.z + ((k & 4) ? h : 0u),
                std::int8_t(o.level + 1)};
}

std::array<Octant, 8> children(const Octant& o) {
  std::array<Octant, 8> c;
  for (int k = 0; k < 8; ++k) c[size_t(k)] = child(o, k);
  return c;
}

Octant ancestor(const Octant& o, int level) {
  const std::uint32_t mask = ~((kRootLength >> level) - 1);
  return Octant{o.x & mask, o.y & mask, o.z & mask, std::int8_t(level)};
}

bool is_ancestor(const Octant& a, const Octant& b) {
  return a.level < b.level && contains(a, b);
}

bool contains(const Octant& a, const Octant& b) {
  if (a.level > b.level) return false;
  const std::uint32_t mask = ~(a.length() - 1);
  return (b.x & mask) == a.x && (b.y & mask) == a.y && (b.z & mask) == a.z;
}

bool overlaps(const Octant& a, const Octant& b) {
  return contains(a, b) || contains(b, a);
}

bool neighbour(const Octant& o, int dx, int dy, int dz, Octant& out) {
  const std::int64_t len = o.length();
  const std::int64_t last = std::int64_t(kRootLength) - len;  // largest anchor at this level
  const std::int64_t x = std::int64_t(o.x) + dx * len;
  const std::int64_t y = std::int64_t(o.y) + dy * len;
  const std::int64_t z = std::int64_t(o.z) + dz * len;
  if (x < 0 || y < 0 || z < 0 || x > last || y > last || z > last) return false;
  out = Octant{std::uint32_t(x), std::uint32_t(y), std::uint32_t(z), o.level};
  return true;
}

namespace {

// Closed intervals [a, a + la] and [b, b + lb]: -1 disjoint, 0 a single point, 1 a
// segment of positive length.
int interval_contact(std::uint32_t a, std::uint32_t la, std::uint32_t b, std::uint32_t lb) {
  const std::uint32_t lo = std::max(a, b), hi = std::min(a + la, b + lb);
  return lo > hi ? -1 : (lo == hi ? 0 : 1);
}

}  // namespace

bool touches(const Octant& a, const Octant& b) {
  const std::uint32_t la = a.length(), lb = b.length();
  return interval_contact(a.x, la, b.x, lb) >= 0 && interval_contact(a.y, la, b.y, lb) >= 0 &&
         interval_contact(a.z, la, b.z, lb) >= 0;
}

const std::vector<std::array<int, 3>>& directions(Connectivity c) {
  // Faces first, then edges, then vertices: each list is a prefix of the next.
  static const std::vector<std::array<int, 3>> all = [] {
    std::vector<std::array<int, 3>> d;
    for (int nonzero = 1; nonzero <= 3; ++nonzero)
      for (int dz = -1; dz <= 1; ++dz)
        for (int dy = -1; dy <= 1; ++dy)
          for (int dx = -1; dx <= 1; ++dx)
            if ((dx != 0) + (dy != 0) + (dz != 0) == nonzero) d.push_back({dx, dy, dz});
    return d;
  }();
  static const std::vector<std::array<int, 3>> face(all.begin(), all.begin() + 6);
  static const std::vector<std::array<int, 3>> face_edge(all.begin(), all.begin() + 18);
  switch (c) {
    case Connectivity::face:
      return face;
    case Connectivity::face_edge:
      return face_edge;
    case Connectivity::face_edge_vertex:
      break;
  }
  return all;
}

int contact_dimension(const Octant& a, const Octant& b) {
  const std::uint32_t la = a.length(), lb = b.length();
  const int cx = interval_contact(a.x, la, b.x, lb);
  const int cy = interval_contact(a.y, la, b.y, lb);
  const int cz = interval_contact(a.z, la, b.z, lb);
  if (cx < 0 || cy < 0 || cz < 0) return 0;  // apart
  const int positive = cx + cy + cz;         // axes along which the contact has extent
  return positive == 3 ? 0 : positive + 1;   // 3: the interiors overlap
}

bool adjacent(const Octant& a, const Octant& b, Connectivity c) {
  const int dim = contact_dimension(a, b);
  switch (c) {
    case Connectivity::face:
      return dim == 3;
    case Connectivity::face_edge:
      return dim >= 2;
    case Connectivity::face_edge_vertex:
      break;
  }
  return dim >= 1;
}

}  // namespace octometric::octree
