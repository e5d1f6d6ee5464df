#include <algorithm>
#include <catch2/catch.hpp>
#include <random>
#include <set>
#include <vector>

#include "octree/octant.hpp"

using namespace octometric::octree;

namespace {

constexpr std::uint32_t len(int level) {
  return kRootLength >> level;
}

Octant at(std::uint32_t x, std::uint32_t y, std::uint32_t z, int level) {
  return Octant{x * len(level), y * len(level), z * len(level), std::int8_t(level)};
}

// Bit-by-bit interleave, the definition of the key.
std::uint64_t naive_key(const Octant& o) {
  std::uint64_t k = 0;
  for (int b = 0; b < kMaxLevel; ++b) {
    k |= std::uint64_t((o.x >> b) & 1) << (3 * b);
    k |= std::uint64_t((o.y >> b) & 1) << (3 * b + 1);
    k |= std::uint64_t((o.z >> b) & 1) << (3 * b + 2);
  }
  return k;
}

std::uint32_t next32(std::mt19937& rng) {
  return std::uint32_t(rng());
}

Octant random_octant(std::mt19937& rng) {
  const int level = int(rng() % std::uint32_t(kMaxLevel + 1));
  const std::uint32_t mask = ~(len(level) - 1) & (kRootLength - 1);
  const std::uint32_t x = next32(rng) & mask, y = next32(rng) & mask, z = next32(rng) & mask;
  return Octant{x, y, z, std::int8_t(level)};
}

}  // namespace

TEST_CASE("octant: size and root") {
  STATIC_REQUIRE(sizeof(Octant) <= 16);
  const Octant root;
  CHECK(root.length() == kRootLength);
  CHECK(at(1, 0, 0, kMaxLevel).length() == 1);
  CHECK(morton_key(root) == 0);
  CHECK(morton_span(root) == std::uint64_t(1) << 63);
  CHECK(morton_span(at(0, 0, 0, kMaxLevel)) == 1);
}

TEST_CASE("octant: morton key interleaves 21 bits per axis, x lowest") {
  CHECK(morton_key(at(1, 0, 0, kMaxLevel)) == 1);
  CHECK(morton_key(at(0, 1, 0, kMaxLevel)) == 2);
  CHECK(morton_key(at(0, 0, 1, kMaxLevel)) == 4);
  CHECK(morton_key(at(3, 0, 0, kMaxLevel)) == 9);
  const std::uint32_t top = kRootLength - 1;
  CHECK(morton_key(Octant{top, top, top, kMaxLevel}) == (std::uint64_t(1) << 63) - 1);
  CHECK(morton_key(Octant{top, 0, 0, kMaxLevel}) == 0x1249249249249249ULL);

  std::mt19937 rng(7);
  for (int n = 0; n < 20000; ++n) {
    const Octant o = random_octant(rng);
    REQUIRE(morton_key(o) == naive_key(o));
    REQUIRE(from_morton_key(morton_key(o), o.level) == o);
    REQUIRE(morton_key(o) % morton_span(o) == 0);
  }
}

TEST_CASE("octant: children in Morton order, parent/child round trip") {
  std::mt19937 rng(11);
  for (int n = 0; n < 2000; ++n) {
    Octant o = random_octant(rng);
    if (o.level == kMaxLevel) o = parent(o);
    const auto c = children(o);
    CHECK(c[0].x == o.x);
    CHECK(c[0].y == o.y);
    CHECK(c[0].z == o.z);
    for (int k = 0; k < 8; ++k) {
      REQUIRE(c[size_t(k)] == child(o, k));
      REQUIRE(c[size_t(k)].level == o.level + 1);
      REQUIRE(parent(c[size_t(k)]) == o);
      REQUIRE(is_ancestor(o, c[size_t(k)]));
      REQUIRE(morton_less(o, c[size_t(k)]));
      // bit 0 of k: +x half, bit 1: +y, bit 2: +z
      REQUIRE(c[size_t(k)].x == o.x + ((k & 1) ? o.length() / 2 : 0));
      REQUIRE(c[size_t(k)].y == o.y + ((k & 2) ? o.length() / 2 : 0));
      REQUIRE(c[size_t(k)].z == o.z + ((k & 4) ? o.length() / 2 : 0));
      // the children's keys split o's key range into 8 consecutive equal parts
      REQUIRE(morton_key(c[size_t(k)]) == morton_key(o) + std::uint64_t(k) * morton_span(c[0]));
      if (k > 0) REQUIRE(morton_less(c[size_t(k) - 1], c[size_t(k)]));
    }
  }
}

TEST_CASE("octant: morton_less orders by key, ancestors first") {
  const Octant root;
  const Octant a = at(0, 0, 0, 1), a1 = at(0, 0, 0, 2), b = at(1, 0, 0, 1);
  CHECK(morton_less(root, a));
  CHECK(morton_less(a, a1));
  CHECK_FALSE(morton_less(a1, a));
  CHECK(morton_less(a1, b));
  CHECK_FALSE(morton_less(a, a));
  // a descendant of an earlier sibling sorts before a later sibling
  CHECK(morton_less(at(1, 1, 1, 2), b));
  // strict weak ordering agrees with (key, level) lexicographic order
  std::mt19937 rng(3);
  for (int n = 0; n < 5000; ++n) {
    const Octant p = random_octant(rng), q = random_octant(rng);
    const bool expected =
        naive_key(p) < naive_key(q) || (naive_key(p) == naive_key(q) && p.level < q.level);
    REQUIRE(morton_less(p, q) == expected);
  }
}

TEST_CASE("octant: ancestor, is_ancestor, contains, overlaps") {
  const Octant o = Octant{5 * len(5), 9 * len(5), 31 * len(5), 5};
  CHECK(ancestor(o, 5) == o);
  CHECK(ancestor(o, 4) == parent(o));
  CHECK(ancestor(o, 0) == Octant{});
  CHECK(ancestor(o, 2) == parent(parent(parent(o))));
  CHECK(ancestor(o, 2) == at(0, 1, 3, 2));

  const Octant root;
  CHECK(is_ancestor(root, o));
  CHECK_FALSE(is_ancestor(o, o));
  CHECK_FALSE(is_ancestor(o, root));
  CHECK(contains(o, o));
  CHECK(contains(root, o));
  CHECK_FALSE(contains(o, root));
  CHECK(contains(parent(o), o));
  CHECK(overlaps(o, parent(o)));
  CHECK(overlaps(parent(o), o));
  CHECK(overlaps(o, o));

  // siblings and cousins are disjoint
  const Octant s = child(parent(o), 0);
  REQUIRE(s != o);
  CHECK_FALSE(overlaps(s, o));
  CHECK_FALSE(contains(s, child(o, 3)));
  CHECK_FALSE(is_ancestor(at(1, 0, 0, 1), at(0, 0, 0, 3)));
  // same anchor, different levels
  CHECK(contains(at(0, 0, 0, 1), at(0, 0, 0, 7)));
  CHECK_FALSE(contains(at(0, 0, 0, 7), at(0, 0, 0, 1)));

  std::mt19937 rng(5);
  for (int n = 0; n < 5000; ++n) {
    const Octant p = random_octant(rng);
    const int l = int(rng() % std::uint32_t(p.level + 1));
    REQUIRE(contains(ancestor(p, l), p));
    REQUIRE(is_ancestor(ancestor(p, l), p) == (l < p.level));
  }
}

TEST_CASE("octant: neighbour displaces by one length, false outside the root") {
  const Octant o = at(3, 4, 5, 3);
  Octant n;
  REQUIRE(neighbour(o, 1, 0, 0, n));
  CHECK(n == at(4, 4, 5, 3));
  REQUIRE(neighbour(o, -1, -1, 1, n));
  CHECK(n == at(2, 3, 6, 3));
  REQUIRE(neighbour(o, 0, 0, 0, n));
  CHECK(n == o);

  const Octant sentinel = at(1, 1, 1, 1);
  Octant out = sentinel;
  CHECK_FALSE(neighbour(Octant{}, 1, 0, 0, out));
  CHECK_FALSE(neighbour(Octant{}, -1, 0, 0, out));
  CHECK(out == sentinel);  // untouched
  const Octant corner = at(0, 0, 0, 4), far = at(15, 15, 15, 4);
  CHECK_FALSE(neighbour(corner, -1, 0, 0, out));
  CHECK_FALSE(neighbour(corner, 0, -1, 0, out));
  CHECK_FALSE(neighbour(corner, 1, 1, -1, out));
  CHECK_FALSE(neighbour(far, 1, 0, 0, out));
  CHECK_FALSE(neighbour(far, 0, 0, 1, out));
  CHECK(out == sentinel);
  REQUIRE(neighbour(far, -1, -1, -1, out));
  CHECK(out == at(14, 14, 14, 4));
  const Octant finest{kRootLength - 1, 0, 0, kMaxLevel};
  CHECK_FALSE(neighbour(finest, 1, 0, 0, out));
  REQUIRE(neighbour(finest, -1, 0, 0, out));
  CHECK(out == Octant{kRootLength - 2, 0, 0, kMaxLevel});
}

TEST_CASE("octant: directions of the three connectivities") {
  const auto& f = directions(Connectivity::face);
  const auto& fe = directions(Connectivity::face_edge);
  const auto& fev = directions(Connectivity::face_edge_vertex);
  CHECK(f.size() == 6);
  CHECK(fe.size() == 18);
  CHECK(fev.size() == 26);
  CHECK(std::equal(f.begin(), f.end(), fev.begin()));
  CHECK(std::equal(fe.begin(), fe.end(), fev.begin()));
  std::set<std::array<int, 3>> unique(fev.begin(), fev.end());
  CHECK(unique.size() == 26);
  CHECK(unique.count({0, 0, 0}) == 0);
  auto nonzero = [](const std::array<int, 3>& d) {
    return (d[0] != 0) + (d[1] != 0) + (d[2] != 0);
  };
  for (size_t k = 0; k < fev.size(); ++k) {
    const int expected = k < 6 ? 1 : (k < 18 ? 2 : 3);
    CHECK(nonzero(fev[k]) == expected);
  }
}

TEST_CASE("octant: contact_dimension and adjacent, same level") {
  // The same-size neighbour across direction d meets o in a face, an edge or a vertex.
  const Octant o = at(5, 6, 7, 4);
  for (const auto& d : directions(Connectivity::face_edge_vertex)) {
    Octant n;
    REQUIRE(neighbour(o, d[0], d[1], d[2], n));
    const int nonzero = (d[0] != 0) + (d[1] != 0) + (d[2] != 0);
    CHECK(contact_dimension(o, n) == 4 - nonzero);
    CHECK(contact_dimension(n, o) == 4 - nonzero);
    CHECK(touches(o, n));
    CHECK(adjacent(o, n, Connectivity::face) == (nonzero == 1));
    CHECK(adjacent(o, n, Connectivity::face_edge) == (nonzero <= 2));
    CHECK(adjacent(o, n, Connectivity::face_edge_vertex));
  }
  // Two lengths away: apart.
  const Octant far = at(7, 6, 7, 4);
  CHECK(contact_dimension(o, far) == 0);
  CHECK_FALSE(touches(o, far));
  CHECK_FALSE(adjacent(o, far, Connectivity::face_edge_vertex));
  // Overlapping (equal or nested) is not a contact.
  CHECK(contact_dimension(o, o) == 0);
  CHECK(contact_dimension(o, child(o, 5)) == 0);
  CHECK(touches(o, child(o, 5)));
  CHECK_FALSE(adjacent(o, o, Connectivity::face_edge_vertex));
  CHECK_FALSE(adjacent(parent(o), o, Connectivity::face_edge_vertex));
}

TEST_CASE("octant: contact_dimension across levels") {
  const Octant big = at(0, 0, 0, 1);  // [0, L/2]³
  const std::uint32_t h = len(1), s = len(4);
  auto small = [&](std::uint32_t x, std::uint32_t y, std::uint32_t z) {
    return Octant{x, y, z, 4};
  };
  // against the +x face of big: inside the face, at its edge, at its corner
  CHECK(contact_dimension(big, small(h, 0, 0)) == 3);
  CHECK(contact_dimension(big, small(h, 3 * s, 5 * s)) == 3);
  CHECK(contact_dimension(big, small(h, h - s, h - s)) == 3);
  // beyond the face's edge: along the edge x = y = h
  CHECK(contact_dimension(big, small(h, h, 0)) == 2);
  CHECK(contact_dimension(small(h, h, 2 * s), big) == 2);
  // beyond the corner
  CHECK(contact_dimension(big, small(h, h, h)) == 1);
  CHECK(adjacent(big, small(h, h, h), Connectivity::face_edge_vertex));
  CHECK_FALSE(adjacent(big, small(h, h, h), Connectivity::face_edge));
  // one small length away: apart
  CHECK(contact_dimension(big, small(h + s, 0, 0)) == 0);
  CHECK(contact_dimension(big, small(h, h + s, 0)) == 0);
  CHECK_FALSE(touches(big, small(h, h + s, 0)));
  // inside big, even touching its boundary from inside: overlap, not contact
  CHECK(contact_dimension(big, small(h - s, 0, 0)) == 0);
  CHECK(touches(big, small(h - s, 0, 0)));
  // a small octant beside the -x face of another big one
  const Octant b2 = at(1, 0, 0, 1);  // [L/2, L] × [0, L/2]²
  CHECK(contact_dimension(b2, small(h - s, h - s, h - s)) == 3);
  CHECK(contact_dimension(b2, small(h - s, h, 0)) == 2);
  CHECK(contact_dimension(b2, small(h - s, h, h)) == 1);
  CHECK(contact_dimension(b2, small(h - s, h + s, h)) == 0);
  // the finest octants
  const Octant f0{0, 0, 0, kMaxLevel}, f1{1, 1, 0, kMaxLevel};
  CHECK(contact_dimension(f0, f1) == 2);
}

TEST_CASE("octant: contact_dimension is symmetric and agrees with touches") {
  std::mt19937 rng(13);
  for (int n = 0; n < 20000; ++n) {
    // random octants in a small window so that contacts are frequent
    auto pick = [&] {
      const int level = 3 + int(rng() % 3);
      const std::uint32_t cells = 1u << (level - 2);
      const std::uint32_t x = next32(rng) % cells, y = next32(rng) % cells, z = next32(rng) % cells;
      return Octant{x * len(level), y * len(level), z * len(level), std::int8_t(level)};
    };
    const Octant a = pick(), b = pick();
    const int d = contact_dimension(a, b);
    REQUIRE(d == contact_dimension(b, a));
    REQUIRE((d > 0) == (touches(a, b) && !overlaps(a, b)));
    REQUIRE(adjacent(a, b, Connectivity::face) == (d == 3));
  }
}
