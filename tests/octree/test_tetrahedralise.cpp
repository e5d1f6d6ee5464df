// tetrahedralise: positive tets that fill the kept leaves exactly and conform — every
// triangle inside the root is shared by exactly two tets, also where a subset meets the
// rest — on face-balanced random and spiky trees (hanging nodes along edges); the Kuhn
// split covers each leaf with six tets; results do not depend on the thread count.
#include <omp.h>

#include <catch2/catch.hpp>
#include <map>

#include "octree/tetrahedralise.hpp"
#include "octree_test_trees.hpp"

using namespace octometric;
using namespace octometric::octree;
using namespace octometric::octree::test_trees;

namespace {

double volume(const TetMesh& m, size_t t) {
  const auto& a = m.nodes[size_t(m.tets[t][0])];
  return (m.nodes[size_t(m.tets[t][1])] - a)
             .dot((m.nodes[size_t(m.tets[t][2])] - a).cross(m.nodes[size_t(m.tets[t][3])] - a)) /
         6;
}

using Point = std::array<long long, 3>;
using Face = std::array<Point, 3>;

// A triangle by its corners' positions (rounded to 2^-30 of the root: exact for tree points).
Face face_key(const TetMesh& m, size_t t, int skip) {
  Face f;
  int k = 0;
  for (int c = 0; c < 4; ++c) {
    if (c == skip) continue;
    const Vec3& p = m.nodes[size_t(m.tets[t][size_t(c)])];
    f[size_t(k++)] = {std::llround(p.x() * (1 << 30)), std::llround(p.y() * (1 << 30)),
                      std::llround(p.z() * (1 << 30))};
  }
  std::sort(f.begin(), f.end());
  return f;
}

void count_faces(const TetMesh& m, std::map<Face, int>& count) {
  for (size_t t = 0; t < m.tets.size(); ++t)
    for (int skip = 0; skip < 4; ++skip) ++count[face_key(m, t, skip)];
}

bool on_root_boundary(const Face& f) {
  const long long one = 1ll << 30;
  for (int axis = 0; axis < 3; ++axis) {
    bool all0 = true, all1 = true;
    for (const auto& p : f) {
      all0 = all0 && p[size_t(axis)] == 0;
      all1 = all1 && p[size_t(axis)] == one;
    }
    if (all0 || all1) return true;
  }
  return false;
}

double leaf_volume(const LinearOctree& t, Index i, const Frame& f) {
  return std::pow(f.cell_size(t.leaf(i).level), 3);
}

LinearOctree balanced(LinearOctree t) {
  t.balance(Connectivity::face);
  return t;
}

}  // namespace

TEST_CASE("tetrahedralise: positive, fills the leaves, conforms") {
  const Frame frame;  // the unit root at the origin
  const std::vector<LinearOctree> trees{LinearOctree{}, balanced(random_tree(3, 4, 35, 6)),
                                        balanced(spiky_tree(4, 6, 9))};
  for (const auto& tree : trees) {
    const TetMesh mesh = tetrahedralise(tree, frame);
    REQUIRE(mesh.tets.size() == mesh.tet_leaf.size());
    REQUIRE(mesh.tets.size() >= size_t(12 * tree.size()));
    std::vector<double> per_leaf(size_t(tree.size()), 0);
    double smallest = 1;
    for (size_t t = 0; t < mesh.tets.size(); ++t) {
      const double v = volume(mesh, t);
      smallest = std::min(smallest, v / leaf_volume(tree, mesh.tet_leaf[t], frame));
      per_leaf[size_t(mesh.tet_leaf[t])] += v;
    }
    CHECK(smallest > 1e-4);  // no flat tet (1/192 of its leaf at a hanging node)
    double worst = 0;
    for (Index i = 0; i < tree.size(); ++i)
      worst = std::max(worst, std::abs(per_leaf[size_t(i)] / leaf_volume(tree, i, frame) - 1));
    CHECK(worst < 1e-12);
    std::map<Face, int> count;
    count_faces(mesh, count);
    Index bad = 0;
    for (const auto& [f, c] : count)
      if (!(c == 2 || (c == 1 && on_root_boundary(f)))) ++bad;
    CHECK(bad == 0);
    // No duplicate nodes.
    std::map<Point, int> seen;
    for (const auto& p : mesh.nodes)
      ++seen[{std::llround(p.x() * (1 << 30)), std::llround(p.y() * (1 << 30)),
              std::llround(p.z() * (1 << 30))}];
    CHECK(seen.size() == mesh.nodes.size());
  }
}

TEST_CASE("tetrahedralise: a uniform tree gives 12 tets per leaf, a subset conforms to the rest") {
  const Frame frame;
  LinearOctree uniform;
  for (int r = 0; r < 2; ++r) uniform.refine(std::vector<char>(size_t(uniform.size()), 1));
  CHECK(tetrahedralise(uniform, frame).tets.size() == size_t(12 * 64));

  const LinearOctree tree = balanced(spiky_tree(8, 8, 8));
  std::vector<char> keep(size_t(tree.size())), rest(size_t(tree.size()));
  for (Index i = 0; i < tree.size(); ++i) {
    keep[size_t(i)] = (i * 7) % 3 == 0;
    rest[size_t(i)] = !keep[size_t(i)];
  }
  const TetMesh a = tetrahedralise(tree, frame, keep), b = tetrahedralise(tree, frame, rest);
  for (const auto l : a.tet_leaf) CHECK(keep[size_t(l)]);
  std::map<Face, int> count;
  count_faces(a, count);
  count_faces(b, count);
  Index bad = 0;
  for (const auto& [f, c] : count)
    if (!(c == 2 || (c == 1 && on_root_boundary(f)))) ++bad;
  CHECK(bad == 0);
  CHECK(a.corner_nodes == b.corner_nodes);  // corners from all leaves
}

TEST_CASE("tetrahedralise: identical for 1 and 2 threads") {
  const Frame frame;
  const LinearOctree tree = balanced(random_tree(9, 4, 40, 7));
  const int threads = omp_get_max_threads();
  omp_set_num_threads(1);
  const TetMesh one = tetrahedralise(tree, frame);
  omp_set_num_threads(2);
  const TetMesh two = tetrahedralise(tree, frame);
  omp_set_num_threads(threads);
  CHECK(one.nodes == two.nodes);
  CHECK(one.tets == two.tets);
  CHECK(one.tet_leaf == two.tet_leaf);
}

TEST_CASE("kuhn_tetrahedralise: six positive tets per leaf that fill it") {
  const Frame frame;
  const LinearOctree tree = balanced(random_tree(5, 3, 50, 5));
  const TetMesh mesh = kuhn_tetrahedralise(tree, frame);
  REQUIRE(mesh.tets.size() == size_t(6 * tree.size()));
  std::vector<double> per_leaf(size_t(tree.size()), 0);
  for (size_t t = 0; t < mesh.tets.size(); ++t) {
    const double v = volume(mesh, t);
    CHECK(v > 0);
    per_leaf[size_t(mesh.tet_leaf[t])] += v;
  }
  for (Index i = 0; i < tree.size(); ++i)
    CHECK(per_leaf[size_t(i)] == Approx(leaf_volume(tree, i, frame)).epsilon(1e-12));
}
