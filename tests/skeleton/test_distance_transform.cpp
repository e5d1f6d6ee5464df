// The chessboard distance transform: the Dijkstra sweep against the paper's fixed-point
// iteration on random trees, and against the definition on uniform grids.
#include <catch2/catch.hpp>
#include <cstdlib>
#include <random>

#include "../octree/octree_test_trees.hpp"
#include "skeleton/cell_graph.hpp"
#include "skeleton/distance_transform.hpp"

using namespace octometric;
using octree::CellClass;

namespace {

// A solid made of random balls inside the root: leaves whose centre is in a ball are
// interior, those of them touching a leaf outside are boundary, the rest exterior.
octree::Octree random_solid(octree::LinearOctree tree, std::uint32_t seed) {
  std::mt19937 rng(seed);
  auto unit = [&] { return double(octree::test_trees::below(rng, 1000000)) / 1e6; };
  struct Ball {
    Vec3 c;
    double r;
  };
  std::vector<Ball> balls;
  for (int k = 0; k < 6; ++k)
    balls.push_back(
        {Vec3(0.2 + 0.6 * unit(), 0.2 + 0.6 * unit(), 0.2 + 0.6 * unit()), 0.05 + 0.12 * unit()});
  octree::Octree t;
  t.frame.origin = Vec3::Zero();
  t.frame.root_size = 1.0;
  t.tree = std::move(tree);
  const Index n = t.tree.size();
  std::vector<char> inside(size_t(n), 0);
  for (Index i = 0; i < n; ++i) {
    const Vec3 c = t.frame.cell_centre(t.tree.leaf(i));
    for (const auto& b : balls) inside[size_t(i)] |= (c - b.c).norm() < b.r;
  }
  t.cell_class.assign(size_t(n), CellClass::exterior);
  std::vector<Index> around;
  for (Index i = 0; i < n; ++i) {
    if (!inside[size_t(i)]) continue;
    t.tree.neighbours(i, octree::Connectivity::face_edge_vertex, around);
    bool touches_outside = false;
    for (const Index j : around) touches_outside |= !inside[size_t(j)];
    t.cell_class[size_t(i)] = touches_outside ? CellClass::boundary : CellClass::interior;
  }
  return t;
}

}  // namespace

TEST_CASE("chessboard distance: one Dijkstra sweep equals the paper's iteration") {
  for (std::uint32_t seed : {1u, 2u, 3u, 4u, 5u}) {
    // Uniform to level 3, then random refinements down to level 7: cells of five sizes.
    octree::LinearOctree tree;
    for (int l = 0; l < 3; ++l) tree.refine(std::vector<char>(size_t(tree.size()), 1));
    std::mt19937 rng(seed);
    for (int round = 0; round < 4; ++round) {
      std::vector<char> mark(size_t(tree.size()));
      for (auto& m : mark) m = octree::test_trees::below(rng, 100) < 30;
      tree.refine(mark);
    }
    if (seed % 2) tree.balance(octree::Connectivity::face);  // balanced and not
    const auto t = random_solid(std::move(tree), seed);
    const auto graph = skeleton::build_cell_graph(t);
    INFO("seed " << seed << ", " << t.tree.size() << " leaves, " << graph.size() << " nodes");
    REQUIRE(graph.size() > 1000);
    int sweeps = 0;
    const auto fast = skeleton::chessboard_distance(t, graph);
    const auto slow = skeleton::chessboard_distance_iterative(t, graph, sweeps);
    CHECK(sweeps > 5);
    REQUIRE(fast == slow);
    // δ ≥ δ⁰, and the cells next to the exterior have exactly δ⁰.
    for (Index n = 0; n < graph.size(); ++n) {
      const auto h = skeleton::half_size(t.tree.leaf(graph.leaf[size_t(n)]).level);
      REQUIRE(fast[size_t(n)] >= h);
      if (graph.touches_exterior[size_t(n)]) REQUIRE(fast[size_t(n)] == h);
    }
  }
}

TEST_CASE("chessboard distance on a uniform grid is the L∞ distance to the exterior") {
  // Level-4 grid (16³ cells of size s); δ = s (D − 1/2) with D the chessboard distance
  // in cells to the nearest exterior cell.
  const int level = 4, n = 1 << level;
  octree::LinearOctree tree;
  for (int l = 0; l < level; ++l) tree.refine(std::vector<char>(size_t(tree.size()), 1));
  const auto t = random_solid(std::move(tree), 11);
  const auto graph = skeleton::build_cell_graph(t);
  REQUIRE(graph.size() > 50);
  const auto delta = skeleton::chessboard_distance(t, graph);
  const std::int64_t s = 2 * skeleton::half_size(level);  // cell size in half-units
  std::vector<std::array<int, 3>> exterior;
  for (Index i = 0; i < t.tree.size(); ++i)
    if (t.cell_class[size_t(i)] == CellClass::exterior) {
      const auto& o = t.tree.leaf(i);
      const auto l = o.length();
      exterior.push_back({int(o.x / l), int(o.y / l), int(o.z / l)});
    }
  for (Index k = 0; k < graph.size(); ++k) {
    const auto& o = t.tree.leaf(graph.leaf[size_t(k)]);
    const auto l = o.length();
    const int x = int(o.x / l), y = int(o.y / l), z = int(o.z / l);
    int d = n;
    for (const auto& e : exterior)
      d = std::min(d, std::max({std::abs(e[0] - x), std::abs(e[1] - y), std::abs(e[2] - z)}));
    REQUIRE(delta[size_t(k)] == s * d - s / 2);
  }
}
