#include <algorithm>
#include <catch2/catch.hpp>
#include <random>
#include <vector>

#include "core/error.hpp"
#include "octree/linear_octree.hpp"
#include "octree_test_trees.hpp"

using namespace octometric;
using namespace octometric::octree;
using namespace octometric::octree::test_trees;

namespace {

__extension__ typedef unsigned __int128 u128;  // exact sums of leaf volumes (2^63 for the root)

// Sorted, disjoint, complete: checked here from first principles, not with is_valid().
void check_invariants(const LinearOctree& t) {
  const auto& L = t.leaves();
  REQUIRE(!L.empty());
  u128 volume = 0;
  for (size_t i = 0; i < L.size(); ++i) {
    const u128 len = L[i].length();
    volume += len * len * len;
    if (i > 0) {
      REQUIRE(morton_less(L[i - 1], L[i]));
      // sorted in preorder, so anything overlapping leaf i - 1 would follow it directly
      REQUIRE_FALSE(overlaps(L[i - 1], L[i]));
    }
  }
  const u128 root = kRootLength;
  REQUIRE(volume == root * root * root);
  REQUIRE(t.is_valid());
}

// Each old leaf became a run of new leaves inside it.
void check_remap(const std::vector<Octant>& before, const LinearOctree& after, const LeafRemap& r) {
  REQUIRE(r.old2new.size() == before.size() + 1);
  REQUIRE(r.new2old.size() == size_t(after.size()));
  REQUIRE(r.old2new.front() == 0);
  REQUIRE(r.old2new.back() == after.size());
  for (size_t i = 0; i < before.size(); ++i) {
    REQUIRE(r.old2new[i] < r.old2new[i + 1]);
    for (Index j = r.old2new[i]; j < r.old2new[i + 1]; ++j) {
      REQUIRE(r.new2old[size_t(j)] == Index(i));
      REQUIRE(contains(before[i], after.leaf(j)));
    }
  }
}

Index brute_find(const LinearOctree& t, std::uint32_t x, std::uint32_t y, std::uint32_t z) {
  const Octant p{x, y, z, kMaxLevel};
  for (Index j = 0; j < t.size(); ++j)
    if (contains(t.leaf(j), p)) return j;
  return -1;
}

Octant random_octant(std::mt19937& rng, int max_level) {
  const int level = int(below(rng, std::uint32_t(max_level + 1)));
  const std::uint32_t mask = ~((kRootLength >> level) - 1) & (kRootLength - 1);
  const std::uint32_t x = next32(rng) & mask, y = next32(rng) & mask, z = next32(rng) & mask;
  return Octant{x, y, z, std::int8_t(level)};
}

}  // namespace

TEST_CASE("linear_octree: the root alone") {
  const LinearOctree t;
  REQUIRE(t.size() == 1);
  CHECK(t.leaf(0) == Octant{});
  CHECK(t.is_valid());
  CHECK(t.find_leaf(0, 0, 0) == 0);
  CHECK(t.find_leaf(kRootLength - 1, kRootLength - 1, kRootLength - 1) == 0);
  CHECK(t.find_leaf_containing(Octant{}) == 0);
  CHECK(t.find_leaf_containing(Octant{0, 0, 0, 5}) == 0);
  std::vector<Index> n{42};
  t.neighbours(0, Connectivity::face_edge_vertex, n);
  CHECK(n.empty());
  CHECK(t.is_balanced(Connectivity::face_edge_vertex));
  CHECK(t.level_histogram() == std::vector<Index>{1});
  CHECK(LinearOctree(std::vector<Octant>{Octant{}}).checksum() == t.checksum());
}

TEST_CASE("linear_octree: the constructor refuses leaves that are not a linear octree") {
  const auto eight = children(Octant{});
  std::vector<Octant> ok(eight.begin(), eight.end());
  REQUIRE_NOTHROW(LinearOctree(ok));

  CHECK_THROWS_AS(LinearOctree(std::vector<Octant>{}), InternalError);
  auto unsorted = ok;
  std::swap(unsorted[2], unsorted[3]);
  CHECK_THROWS_AS(LinearOctree(unsorted), InternalError);
  auto incomplete = ok;
  incomplete.pop_back();
  CHECK_THROWS_AS(LinearOctree(incomplete), InternalError);
  auto overlapping = ok;
  overlapping.insert(overlapping.begin() + 1, child(ok[0], 7));
  CHECK_THROWS_AS(LinearOctree(overlapping), InternalError);
  auto duplicate = ok;
  duplicate.insert(duplicate.begin() + 1, ok[0]);
  CHECK_THROWS_AS(LinearOctree(duplicate), InternalError);
  auto misaligned = ok;
  misaligned[1].x += 1;
  CHECK_THROWS_AS(LinearOctree(misaligned), InternalError);
  auto bad_level = ok;
  bad_level[0].level = kMaxLevel + 1;
  CHECK_THROWS_AS(LinearOctree(bad_level), InternalError);
  std::vector<Octant> root_twice{Octant{}, Octant{}};
  CHECK_THROWS_AS(LinearOctree(root_twice), InternalError);
}

TEST_CASE("linear_octree: refine replaces marked leaves by their children in Morton order") {
  LinearOctree t;
  const LeafRemap r0 = t.refine({1});
  REQUIRE(t.size() == 8);
  const auto c = children(Octant{});
  CHECK(std::equal(c.begin(), c.end(), t.leaves().begin()));
  CHECK(r0.old2new == std::vector<Index>{0, 8});
  CHECK(r0.new2old == std::vector<Index>(8, 0));

  const auto before = t.leaves();
  const LeafRemap r1 = t.refine({0, 0, 1, 0, 0, 0, 0, 1});
  REQUIRE(t.size() == 22);
  check_invariants(t);
  check_remap(before, t, r1);
  CHECK(r1.old2new == std::vector<Index>{0, 1, 2, 10, 11, 12, 13, 14, 22});
  CHECK(t.level_histogram() == std::vector<Index>{0, 6, 16});

  // fields follow: each new leaf takes its old leaf's value
  const std::vector<int> old_values{10, 11, 12, 13, 14, 15, 16, 17};
  const auto values = follow(r1, old_values);
  REQUIRE(values.size() == 22);
  CHECK(values[0] == 10);
  CHECK(values[2] == 12);
  CHECK(values[9] == 12);
  CHECK(values[10] == 13);
  CHECK(values[21] == 17);

  // nothing marked: same tree, identity remap
  const auto sum = t.checksum();
  const LeafRemap r2 = t.refine(std::vector<char>(22, 0));
  CHECK(t.checksum() == sum);
  CHECK(r2.new2old.size() == 22);
  for (Index i = 0; i < 22; ++i) CHECK(r2.new2old[size_t(i)] == i);

  CHECK_THROWS_AS(t.refine({1, 0}), InternalError);
}

TEST_CASE("linear_octree: leaves at the finest level are not refined") {
  LinearOctree t;
  for (int l = 0; l < kMaxLevel; ++l) {
    std::vector<char> mark(size_t(t.size()), 0);
    mark[0] = 1;  // the corner leaf, one level deeper each time
    t.refine(mark);
  }
  REQUIRE(t.size() == 1 + 7 * kMaxLevel);
  REQUIRE(t.leaf(0) == Octant{0, 0, 0, kMaxLevel});
  check_invariants(t);
  std::vector<char> mark(size_t(t.size()), 0);
  mark[0] = mark[1] = 1;  // two finest leaves
  mark.back() = 1;        // and a level-1 leaf
  const LeafRemap r = t.refine(mark);
  CHECK(t.size() == 1 + 7 * kMaxLevel + 7);
  CHECK(r.old2new[1] == 1);
  CHECK(r.old2new[2] == 2);
  check_invariants(t);
  CHECK(t.level_histogram().size() == size_t(kMaxLevel) + 1);
}

TEST_CASE("linear_octree: random refinements keep the invariants") {
  for (std::uint32_t seed = 1; seed <= 6; ++seed) {
    std::mt19937 rng(seed);
    LinearOctree t;
    LeafRemap total;
    total.old2new = {0, 1};
    total.new2old = {0};
    for (int round = 0; round < 7; ++round) {
      const auto before = t.leaves();
      std::vector<char> mark(before.size(), 0);
      const std::uint32_t percent = 5 + below(rng, 40);
      for (auto& m : mark) m = below(rng, 100) < percent;
      const LeafRemap r = t.refine(mark);
      check_invariants(t);
      check_remap(before, t, r);
      total = compose(total, r);
      if (t.size() > 20000) break;
    }
    check_remap({Octant{}}, t, total);
    Index count = 0;
    for (const Index k : t.level_histogram()) count += k;
    CHECK(count == t.size());
  }
}

TEST_CASE("linear_octree: compose chains remaps") {
  LinearOctree t = random_tree(3, 3, 30, 6);
  const auto t0 = t.leaves();
  std::mt19937 rng(9);
  std::vector<char> mark(t0.size());
  for (auto& m : mark) m = below(rng, 4) == 0;
  const LeafRemap a = t.refine(mark);
  const auto t1 = t.leaves();
  mark.assign(t1.size(), 0);
  for (auto& m : mark) m = below(rng, 4) == 0;
  const LeafRemap b = t.refine(mark);
  const LeafRemap ab = compose(a, b);
  check_remap(t0, t, ab);
  for (Index j = 0; j < t.size(); ++j) {
    CHECK(ab.new2old[size_t(j)] == a.new2old[size_t(b.new2old[size_t(j)])]);
  }
  CHECK_THROWS_AS(compose(b, a), InternalError);
}

TEST_CASE("linear_octree: find_leaf, find_leaf_near agree with a linear scan") {
  const LinearOctree t = spiky_tree(17, 40, 12);
  REQUIRE(t.size() > 1000);
  std::mt19937 rng(1);
  Index hint = 0;
  for (int n = 0; n < 3000; ++n) {
    std::uint32_t x = next32(rng) & (kRootLength - 1), y = next32(rng) & (kRootLength - 1),
                  z = next32(rng) & (kRootLength - 1);
    if (n % 3 == 0) {  // a point in a leaf's corner region: exercises the fine leaves
      const Octant& o = t.leaf(Index(below(rng, std::uint32_t(t.size()))));
      x = o.x + (n % 2) * (o.length() - 1);
      y = o.y;
      z = o.z + (o.length() - 1);
    }
    const Index expected = brute_find(t, x, y, z);
    REQUIRE(t.find_leaf(x, y, z) == expected);
    REQUIRE(t.find_leaf_near(x, y, z, hint) == expected);
    REQUIRE(t.find_leaf_near(x, y, z, 0) == expected);
    REQUIRE(t.find_leaf_near(x, y, z, t.size() - 1) == expected);
    hint = Index(below(rng, std::uint32_t(t.size())));
  }
  for (Index i = 0; i < t.size(); ++i) {
    const Octant& o = t.leaf(i);
    REQUIRE(t.find_leaf(o.x, o.y, o.z) == i);
    const std::uint32_t e = o.length() - 1;
    REQUIRE(t.find_leaf(o.x + e, o.y + e, o.z + e) == i);
    REQUIRE(t.find_leaf_near(o.x + e, o.y, o.z + e, i) == i);
  }
}

TEST_CASE("linear_octree: find_leaf_containing and leaves_inside") {
  const LinearOctree t = spiky_tree(23, 30, 10);
  for (Index i = 0; i < t.size(); ++i) {
    const Octant& o = t.leaf(i);
    REQUIRE(t.find_leaf_containing(o) == i);
    REQUIRE(t.leaves_inside(o) == std::pair<Index, Index>{i, i + 1});
    if (o.level < kMaxLevel) {
      REQUIRE(t.find_leaf_containing(child(o, 6)) == i);
      REQUIRE(t.leaves_inside(child(o, 6)) == std::pair<Index, Index>{i, i});
    }
  }
  CHECK(t.leaves_inside(Octant{}) == std::pair<Index, Index>{0, t.size()});
  CHECK(t.find_leaf_containing(Octant{}) == -1);

  std::mt19937 rng(2);
  for (int n = 0; n < 3000; ++n) {
    const Octant o = random_octant(rng, 11);
    Index holder = -1, first = -1, last = -1;
    for (Index j = 0; j < t.size(); ++j) {
      if (contains(t.leaf(j), o)) holder = j;
      if (contains(o, t.leaf(j))) {
        if (first < 0) first = j;
        last = j + 1;
      }
    }
    REQUIRE(t.find_leaf_containing(o) == holder);
    const auto range = t.leaves_inside(o);
    if (first >= 0) {
      REQUIRE(range == std::pair<Index, Index>{first, last});
    } else {
      REQUIRE(holder >= 0);  // inside a coarser leaf
      REQUIRE(range == std::pair<Index, Index>{holder, holder});
    }
  }
}

TEST_CASE("linear_octree: neighbours agree with all-pairs adjacency") {
  const auto connectivity =
      GENERATE(Connectivity::face, Connectivity::face_edge, Connectivity::face_edge_vertex);
  // unbalanced trees with deep spikes beside coarse leaves, random trees, and the same
  // trees balanced under the connectivity
  std::vector<LinearOctree> trees{spiky_tree(5, 25, 11), random_tree(8, 5, 50, 7)};
  for (size_t k = 0, n = trees.size(); k < n; ++k) {
    LinearOctree b = trees[k];
    b.balance(connectivity);
    trees.push_back(b);
  }
  trees.push_back(spiky_tree(31, 3, kMaxLevel));  // down to the finest level
  std::vector<Index> out;
  for (const LinearOctree& t : trees) {
    INFO("leaves " << t.size());
    REQUIRE(t.size() > 30);
    REQUIRE(t.size() < 12000);  // all pairs stay quick
    size_t total = 0;
    for (Index i = 0; i < t.size(); ++i) {
      t.neighbours(i, connectivity, out);
      REQUIRE(out == brute_neighbours(t, i, connectivity));
      total += out.size();
    }
    CHECK(total > 0);
  }
}

TEST_CASE("linear_octree: neighbours with a cache give the same answers") {
  LinearOctree t = spiky_tree(12, 20, 10);
  t.balance(Connectivity::face);
  NeighbourCache cache;
  std::vector<Index> a, b;
  std::mt19937 rng(4);
  for (const Connectivity c :
       {Connectivity::face, Connectivity::face_edge, Connectivity::face_edge_vertex}) {
    for (Index i = 0; i < t.size(); ++i) {  // ascending: siblings share searches
      t.neighbours(i, c, a);
      t.neighbours(i, c, b, cache);
      REQUIRE(a == b);
    }
    for (Index i = t.size() - 1; i >= 0; --i) {  // descending
      t.neighbours(i, c, a);
      t.neighbours(i, c, b, cache);
      REQUIRE(a == b);
    }
    for (int n = 0; n < 2000; ++n) {  // random order
      const Index i = Index(below(rng, std::uint32_t(t.size())));
      t.neighbours(i, c, a);
      t.neighbours(i, c, b, cache);
      REQUIRE(a == b);
    }
  }
  // the cache notices that the tree changed, and that it is used with another tree
  std::vector<char> mark(size_t(t.size()), 0);
  for (size_t i = 0; i < mark.size(); i += 7) mark[i] = 1;
  t.refine(mark);
  const LinearOctree other = random_tree(2, 4, 40, 6);
  for (Index i = 0; i < t.size(); ++i) {
    t.neighbours(i, Connectivity::face_edge_vertex, a);
    t.neighbours(i, Connectivity::face_edge_vertex, b, cache);
    REQUIRE(a == b);
    if (i < other.size()) {
      other.neighbours(i, Connectivity::face, a);
      other.neighbours(i, Connectivity::face, b, cache);
      REQUIRE(a == b);
    }
  }
}

TEST_CASE("linear_octree: neighbours on a uniform grid") {
  LinearOctree t;
  for (int l = 0; l < 3; ++l) t.refine(std::vector<char>(size_t(t.size()), 1));
  REQUIRE(t.size() == 512);
  std::vector<Index> out;
  // an interior cell has 6, 18, 26; a corner cell 3, 6, 7
  const Index interior =
      t.find_leaf(3 * (kRootLength >> 3), 4 * (kRootLength >> 3), 2 * (kRootLength >> 3));
  const Index corner = t.find_leaf(kRootLength - 1, 0, kRootLength - 1);
  t.neighbours(interior, Connectivity::face, out);
  CHECK(out.size() == 6);
  t.neighbours(interior, Connectivity::face_edge, out);
  CHECK(out.size() == 18);
  t.neighbours(interior, Connectivity::face_edge_vertex, out);
  CHECK(out.size() == 26);
  CHECK(std::is_sorted(out.begin(), out.end()));
  t.neighbours(corner, Connectivity::face, out);
  CHECK(out.size() == 3);
  t.neighbours(corner, Connectivity::face_edge, out);
  CHECK(out.size() == 6);
  t.neighbours(corner, Connectivity::face_edge_vertex, out);
  CHECK(out.size() == 7);
}

TEST_CASE("linear_octree: a coarse leaf beside a finely divided one") {
  // leaf 0 of the root's children divided 4 times towards its +x face: the +x sibling sees
  // the 16 × 16 finest cells of that face
  LinearOctree t;
  t.refine({1});
  const Octant target = Octant{0, 0, 0, 1};
  for (int l = 1; l < 5; ++l) {
    std::vector<char> mark(size_t(t.size()), 0);
    for (Index i = 0; i < t.size(); ++i) mark[size_t(i)] = contains(target, t.leaf(i));
    t.refine(mark);
  }
  const Index sibling = t.find_leaf_containing(Octant{kRootLength / 2, 0, 0, 1});
  REQUIRE(sibling >= 0);
  std::vector<Index> out;
  t.neighbours(sibling, Connectivity::face, out);
  int finest_across_face = 0, others = 0;
  for (const Index j : out) (t.leaf(j).level == 5 ? finest_across_face : others)++;
  CHECK(finest_across_face == 16 * 16);
  CHECK(others == 2);  // the +y and +z siblings
  CHECK(out == brute_neighbours(t, sibling, Connectivity::face));
  t.neighbours(sibling, Connectivity::face_edge_vertex, out);
  CHECK(out == brute_neighbours(t, sibling, Connectivity::face_edge_vertex));
  // and each of those fine cells sees the coarse sibling
  t.neighbours(t.find_leaf(kRootLength / 2 - 1, 5, 5), Connectivity::face, out);
  CHECK(std::count(out.begin(), out.end(), sibling) == 1);
}

TEST_CASE("linear_octree: checksum identifies the leaf set, level_histogram counts") {
  LinearOctree a;
  a.refine({1});
  a.refine({0, 0, 0, 1, 0, 0, 0, 0});
  // the same leaves built directly
  std::vector<Octant> leaves;
  for (const Octant& c : children(Octant{})) {
    if (c == child(Octant{}, 3)) {
      for (const Octant& g : children(c)) leaves.push_back(g);
    } else {
      leaves.push_back(c);
    }
  }
  const LinearOctree b(leaves);
  CHECK(a.checksum() == b.checksum());
  CHECK(a.leaves() == b.leaves());
  LinearOctree c = b;
  c.refine({0, 0, 0, 0, 1, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0});
  CHECK(c.checksum() != b.checksum());
  CHECK(LinearOctree().checksum() != b.checksum());
  CHECK(a.level_histogram() == std::vector<Index>{0, 7, 8});
}
