// Invariants of the skeleton stage: the same result with 1 and 2 threads and with the
// triangles in another order; the sparse solve equals the paper's iteration run to
// convergence; the Dirichlet cells keep their values and τ obeys the maximum principle.
#include <omp.h>

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <numeric>
#include <random>

#include "shapes/shapes.hpp"
#include "skeleton/cell_graph.hpp"
#include "skeleton/distance_transform.hpp"
#include "skeleton/medial_cells.hpp"
#include "skeleton/thickness.hpp"
#include "skeleton_test_support.hpp"

using namespace octometric;
using skeleton::SkeletonFlag;

namespace {

surface::TriangleMesh test_part() {
  // A torus beside a box: curved and flat walls, two components.
  auto box = shapes::box(Vec3(5, -1, -1), Vec3(6, 1, 3), 6);
  return shapes::concatenate(shapes::torus(3, 0.8, 64, 32), box);
}

void require_same(const skeleton::Skeleton& a, const skeleton::Skeleton& b) {
  REQUIRE(a.cells == b.cells);
  REQUIRE(a.flag == b.flag);
  REQUIRE(a.delta == b.delta);
  REQUIRE(a.angle == b.angle);
  REQUIRE(a.cell_thickness == b.cell_thickness);
  REQUIRE(a.thickness == b.thickness);
}

}  // namespace

TEST_CASE("skeleton: identical with 1 and 2 threads") {
  pipeline::PipelineOptions options;
  options.octree.h_min = 0.02;
  const int before = omp_get_max_threads();
  omp_set_num_threads(1);
  const auto one = testing::run_skeleton(test_part(), options);
  omp_set_num_threads(2);
  const auto two = testing::run_skeleton(test_part(), options);
  omp_set_num_threads(before);
  REQUIRE(one->tree().tree.checksum() == two->tree().tree.checksum());
  REQUIRE(one->skel().cells.size() > 100);
  require_same(one->skel(), two->skel());
}

TEST_CASE("skeleton: identical with the triangles in another order") {
  pipeline::PipelineOptions options;
  options.octree.h_min = 0.02;
  const auto mesh = test_part();
  surface::TriangleMesh shuffled = mesh;
  std::vector<Index> perm(size_t(mesh.num_triangles()));
  std::iota(perm.begin(), perm.end(), 0);
  std::shuffle(perm.begin(), perm.end(), std::mt19937(5));
  for (size_t j = 0; j < perm.size(); ++j) shuffled.F.row(Index(j)) = mesh.F.row(perm[j]);
  const auto a = testing::run_skeleton(mesh, options);
  const auto b = testing::run_skeleton(shuffled, options);
  REQUIRE(a->tree().tree.checksum() == b->tree().tree.checksum());
  require_same(a->skel(), b->skel());
}

TEST_CASE("thickness: the sparse solve equals the paper's iteration run to convergence") {
  pipeline::PipelineOptions options;
  const auto run = testing::run_skeleton(shapes::torus(3, 1, 48, 24), options);
  const auto& t = run->tree();
  const auto& s = run->skel();
  // Rebuild the system the stage solved.
  const auto graph = skeleton::build_cell_graph(t);
  std::vector<double> dirichlet(size_t(graph.size()), NAN), maximal(dirichlet), delta(dirichlet);
  for (Index n = 0; n < graph.size(); ++n)
    delta[size_t(n)] = s.delta[size_t(graph.leaf[size_t(n)])];
  for (size_t k = 0; k < s.cells.size(); ++k) {
    const Index n = graph.node[size_t(s.cells[k])];
    maximal[size_t(n)] = s.cell_thickness[k];
    if (s.flag[size_t(s.cells[k])] == SkeletonFlag::kept)
      dirichlet[size_t(n)] = s.cell_thickness[k];
  }
  const auto system = skeleton::assemble_thickness(t, graph, dirichlet, maximal, delta);
  REQUIRE(system.rows > 1000);
  skeleton::SolveReport cg, jacobi;
  const auto solved = skeleton::solve_thickness(graph, system, 1e-12, cg);
  const auto iterated = skeleton::iterate_thickness(graph, system, 1e-12, 1000000, jacobi);
  REQUIRE(cg.converged);
  REQUIRE(jacobi.converged);
  WARN("thickness system: " << system.rows << " unknowns; CG " << cg.iterations
                            << " iterations, Jacobi " << jacobi.iterations << " sweeps");
  CHECK(jacobi.iterations > cg.iterations);
  double worst = 0;
  for (size_t n = 0; n < solved.size(); ++n)
    worst = std::max(worst, std::abs(solved[n] - iterated[n]) / solved[n]);
  CHECK(worst <= 1e-8);
  // The stage's own τ (default tolerance 1e-6) is the same field to 1e-4.
  for (Index n = 0; n < graph.size(); ++n)
    REQUIRE(s.thickness[size_t(graph.leaf[size_t(n)])] == Approx(solved[size_t(n)]).epsilon(1e-4));
  // Dirichlet cells keep their value; the rest lie within the Dirichlet range.
  const auto [lo, hi] = std::minmax_element(s.cell_thickness.begin(), s.cell_thickness.end());
  for (Index n = 0; n < graph.size(); ++n) {
    if (!std::isnan(dirichlet[size_t(n)])) REQUIRE(solved[size_t(n)] == dirichlet[size_t(n)]);
    REQUIRE(solved[size_t(n)] >= *lo * (1 - 1e-9));
    REQUIRE(solved[size_t(n)] <= *hi * (1 + 1e-9));
  }
}

TEST_CASE("cell graph: vertex neighbours of the solid's leaves, face test by the definition") {
  pipeline::PipelineOptions options;
  const auto run = testing::run_skeleton(shapes::torus(3, 1, 48, 24), options);
  const auto& t = run->tree();
  const auto graph = skeleton::build_cell_graph(t);
  std::vector<Index> around;
  for (Index n = 0; n < graph.size(); n += 7) {
    const Index leaf = graph.leaf[size_t(n)];
    t.tree.neighbours(leaf, octree::Connectivity::face_edge_vertex, around);
    std::vector<Index> expected;
    bool exterior = false;
    for (const Index j : around)
      if (graph.node[size_t(j)] >= 0)
        expected.push_back(graph.node[size_t(j)]);
      else
        exterior = true;
    const auto got = graph.of(n);
    REQUIRE(std::vector<Index>(got.begin(), got.end()) == expected);
    REQUIRE(bool(graph.touches_exterior[size_t(n)]) == exterior);
    // shares_face ⇔ a face neighbour.
    t.tree.neighbours(leaf, octree::Connectivity::face, around);
    for (const Index m : got) {
      const Index j = graph.leaf[size_t(m)];
      const bool face = std::binary_search(around.begin(), around.end(), j);
      REQUIRE(skeleton::shares_face(t.tree.leaf(leaf), t.tree.leaf(j)) == face);
    }
  }
}
