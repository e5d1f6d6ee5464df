#include <catch2/catch.hpp>
#include <vector>

#include "octree/linear_octree.hpp"
#include "octree_test_trees.hpp"

using namespace octometric;
using namespace octometric::octree;
using namespace octometric::octree::test_trees;

namespace {

const Connectivity kAll[] = {Connectivity::face, Connectivity::face_edge,
                             Connectivity::face_edge_vertex};

// Balance only refines: every new leaf lies in the old leaf the remap names, old leaves
// map to consecutive runs.
void check_refines(const std::vector<Octant>& before, const LinearOctree& after,
                   const LeafRemap& r) {
  REQUIRE(after.is_valid());
  REQUIRE(r.old2new.size() == before.size() + 1);
  REQUIRE(r.new2old.size() == size_t(after.size()));
  REQUIRE(r.old2new.front() == 0);
  REQUIRE(r.old2new.back() == after.size());
  for (size_t i = 0; i < before.size(); ++i) {
    const Index n = r.old2new[i + 1] - r.old2new[i];
    REQUIRE((n == 1 || n % 7 == 1));  // untouched, or split into 8, 15, 22, ... leaves
    for (Index j = r.old2new[i]; j < r.old2new[i + 1]; ++j) {
      REQUIRE(r.new2old[size_t(j)] == Index(i));
      REQUIRE(contains(before[i], after.leaf(j)));
    }
    if (n == 1) REQUIRE(after.leaf(r.old2new[i]) == before[i]);
  }
}

void check_identity(const LeafRemap& r, Index n) {
  REQUIRE(r.old2new.size() == size_t(n) + 1);
  REQUIRE(r.new2old.size() == size_t(n));
  for (Index i = 0; i <= n; ++i) REQUIRE(r.old2new[size_t(i)] == i);
  for (Index i = 0; i < n; ++i) REQUIRE(r.new2old[size_t(i)] == i);
}

// One leaf refined down to `level` at the corner of the root: the classic ripple.
LinearOctree corner_spike(int level, std::uint32_t x, std::uint32_t y, std::uint32_t z) {
  LinearOctree t;
  for (;;) {
    const Index j = t.find_leaf(x, y, z);
    if (t.leaf(j).level >= level) return t;
    std::vector<char> mark(size_t(t.size()), 0);
    mark[size_t(j)] = 1;
    t.refine(mark);
  }
}

}  // namespace

TEST_CASE("balance: is_balanced agrees with all-pairs adjacency") {
  for (std::uint32_t seed = 1; seed <= 8; ++seed) {
    const LinearOctree t = spiky_tree(seed, 4, 7);
    for (const Connectivity c : kAll) REQUIRE(t.is_balanced(c) == brute_is_balanced(t, c));
  }
  LinearOctree uniform;
  for (int l = 0; l < 3; ++l) uniform.refine(std::vector<char>(size_t(uniform.size()), 1));
  for (const Connectivity c : kAll) CHECK(uniform.is_balanced(c));
}

TEST_CASE("balance: a spike at the root's corner is balanced, one at its centre is not") {
  for (const Connectivity c : kAll) {
    // refined towards the root's corner, each level's leaves only meet their siblings and
    // their parent's siblings: already 2:1
    LinearOctree corner = corner_spike(8, 0, 0, 0);
    CHECK(corner.is_balanced(c));
    check_identity(corner.balance(c), corner.size());
    // towards the centre, the deep leaves meet the other level-1 leaves: a ripple
    LinearOctree t = corner_spike(8, kRootLength / 2, kRootLength / 2, kRootLength / 2 - 1);
    REQUIRE_FALSE(t.is_balanced(c));
    const auto before = t.leaves();
    const LeafRemap r = t.balance(c);
    check_refines(before, t, r);
    CHECK(t.is_balanced(c));
    CHECK(brute_is_balanced(t, c));
    CHECK(t.checksum() == brute_balance(LinearOctree(before), c).checksum());
    // the leaves beside the spike's deepest leaf are one level coarser at most
    const Index deep = t.find_leaf(kRootLength / 2, kRootLength / 2, kRootLength / 2 - 1);
    CHECK(t.leaf(deep).level == 8);
    std::vector<Index> out;
    t.neighbours(deep, c, out);
    for (const Index j : out) CHECK(t.leaf(j).level >= 7);
  }
}

TEST_CASE("balance: equals the brute-force reference on random small trees") {
  int refined = 0;  // cases where balancing had something to do
  for (std::uint32_t seed = 1; seed <= 12; ++seed) {
    const LinearOctree start = seed % 2 ? spiky_tree(seed, 3, 8) : random_tree(seed, 4, 25, 6);
    INFO("seed " << seed << ", " << start.size() << " leaves");
    REQUIRE(start.size() < 1500);
    for (const Connectivity c : kAll) {
      LinearOctree t = start;
      const LeafRemap r = t.balance(c);
      check_refines(start.leaves(), t, r);
      const LinearOctree reference = brute_balance(start, c);
      REQUIRE(t.size() == reference.size());
      REQUIRE(t.leaves() == reference.leaves());
      REQUIRE(t.checksum() == reference.checksum());
      refined += t.size() > start.size();
    }
  }
  CHECK(refined >= 24);
}

TEST_CASE("balance: larger unbalanced trees, twice changes nothing") {
  for (std::uint32_t seed = 40; seed <= 42; ++seed) {
    const LinearOctree start = spiky_tree(seed, 60, 16);
    for (const Connectivity c : kAll) {
      LinearOctree t = start;
      const LeafRemap r = t.balance(c);
      check_refines(start.leaves(), t, r);
      REQUIRE(t.is_balanced(c));
      REQUIRE(t.size() > start.size());
      const auto sum = t.checksum();
      const LeafRemap again = t.balance(c);
      CHECK(t.checksum() == sum);
      check_identity(again, t.size());
      // a stronger balance implies the weaker ones
      if (c == Connectivity::face_edge_vertex) {
        CHECK(t.is_balanced(Connectivity::face));
        CHECK(t.is_balanced(Connectivity::face_edge));
      }
      // composing with an identity keeps the remap
      const LeafRemap both = compose(r, again);
      CHECK(both.old2new == r.old2new);
      CHECK(both.new2old == r.new2old);
    }
  }
}

TEST_CASE("balance: a spike down to the finest level") {
  for (const Connectivity c : kAll) {
    LinearOctree t =
        corner_spike(kMaxLevel, kRootLength / 2 + 5, kRootLength / 2 - 3, kRootLength / 2);
    REQUIRE(t.level_histogram().size() == size_t(kMaxLevel) + 1);
    const auto before = t.leaves();
    const LeafRemap r = t.balance(c);
    check_refines(before, t, r);
    CHECK(t.is_balanced(c));
    CHECK(brute_is_balanced(t, c));
    CHECK(t.level_histogram().size() == size_t(kMaxLevel) + 1);  // nothing finer appears
  }
}

TEST_CASE("balance: face balance is weaker than vertex balance") {
  // Spikes at cell corners: across faces the tree is 2:1, across vertices it is not.
  LinearOctree t = corner_spike(9, kRootLength / 2, kRootLength / 2, kRootLength / 2);
  t.balance(Connectivity::face);
  CHECK(t.is_balanced(Connectivity::face));
  CHECK_FALSE(t.is_balanced(Connectivity::face_edge_vertex));
  const Index face_size = t.size();
  t.balance(Connectivity::face_edge_vertex);
  CHECK(t.is_balanced(Connectivity::face_edge_vertex));
  CHECK(t.size() > face_size);
}

TEST_CASE("balance: trees without deep leaves are left alone") {
  for (const Connectivity c : kAll) {
    LinearOctree root;
    check_identity(root.balance(c), 1);
    LinearOctree t = random_tree(4, 2, 50, 2);
    const auto sum = t.checksum();
    check_identity(t.balance(c), t.size());
    CHECK(t.checksum() == sum);
  }
}

TEST_CASE("balance: fields follow through refine then balance") {
  LinearOctree t = spiky_tree(77, 10, 9);
  std::vector<Index> id(size_t(t.size()));
  for (Index i = 0; i < t.size(); ++i) id[size_t(i)] = i;
  const auto before = t.leaves();
  std::vector<char> mark(before.size(), 0);
  for (size_t i = 0; i < mark.size(); i += 5) mark[i] = 1;
  const LeafRemap a = t.refine(mark);
  const LeafRemap b = t.balance(Connectivity::face_edge);
  const LeafRemap ab = compose(a, b);
  check_refines(before, t, ab);
  const auto moved = follow(ab, id);
  for (Index j = 0; j < t.size(); ++j)
    REQUIRE(contains(before[size_t(moved[size_t(j)])], t.leaf(j)));
}
