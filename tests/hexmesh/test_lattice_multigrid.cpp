// The multigrid preconditioner of the frozen-spring systems on a lattice
// (hexmesh/lattice_multigrid.hpp): symmetric and positive on the solved axes, zero on the
// held ones; conjugate gradients with it reach the same solution as with the diagonal in
// a fraction of the iterations, also with stiffnesses that jump by 10⁴; bit-identical for
// 1 and 2 threads.
#include <omp.h>

#include <catch2/catch.hpp>
#include <cmath>

#include "hexmesh/build_edges.hpp"
#include "hexmesh/frozen_springs.hpp"
#include "hexmesh/lattice_multigrid.hpp"
#include "hexmesh/overlay_grid.hpp"
#include "unit_box.hpp"

using namespace octometric;
using namespace octometric::hexmesh;
using octometric::testing::unit_box;

namespace {

// A lattice's systems: its adjacency, stiffnesses (smooth, or jumping by 10⁴ across a
// slab), held axes and positions with a displaced interior.
struct Systems {
  Cells cells;
  HexMesh mesh;
  Edges edges;
  Adjacency adj;
  std::vector<double> k;
  std::vector<std::uint8_t> free;
  std::vector<double> h;
  std::vector<Vec3> x;
};

Systems systems(const Cells& cells, bool jump) {
  Systems s{cells, overlay_grid(unit_box(), cells[0], cells[1], cells[2]), {}, {}, {}, {}, {}, {}};
  s.edges = build_edges(s.mesh);
  s.adj = vertex_adjacency(s.edges, s.mesh.vertices());
  s.free = free_axes_of(s.mesh);
  s.x.resize(size_t(s.mesh.vertices()));
  for (Index v = 0; v < s.mesh.vertices(); ++v) {
    const Vec3 p = s.mesh.V.row(v).transpose();
    s.x[size_t(v)] = p;
    for (int a = 0; a < 3; ++a)
      if (s.free[size_t(v)] & (1u << a)) s.x[size_t(v)][a] += 0.02 * std::sin(7 * p[(a + 1) % 3]);
  }
  for (Index e = 0; e < s.edges.rows(); ++e) {
    const Vec3 m = 0.5 * (s.mesh.V.row(s.edges(e, 0)) + s.mesh.V.row(s.edges(e, 1))).transpose();
    s.k.push_back(jump ? (std::abs(m.x() - 0.5) < 0.1 ? 1e4 : 1.0)
                       : 1 + 0.8 * std::sin(5 * m.y() + 3 * m.z()));
  }
  s.h.assign(s.x.size(), 1.0 / double(cells[0]));
  return s;
}

double dot(const std::vector<Vec3>& a, const std::vector<Vec3>& b) {
  double s = 0;
  for (size_t i = 0; i < a.size(); ++i) s += a[i].dot(b[i]);
  return s;
}

}  // namespace

TEST_CASE("hexmesh: the lattice multigrid cycle is symmetric and positive") {
  const Systems s = systems({13, 9, 16}, true);
  std::vector<Vec3> mask(s.x.size());
  std::vector<double> diagonal(s.x.size(), 0.0);
  for (size_t i = 0; i < s.x.size(); ++i) {
    for (size_t slot = s.adj.start[i]; slot < s.adj.start[i + 1]; ++slot)
      diagonal[i] += s.k[size_t(s.adj.edge[slot])];
    for (int a = 0; a < 3; ++a) mask[i][a] = (s.free[i] & (1u << a)) ? 1.0 : 0.0;
  }
  const LatticeMultigrid mg(s.cells, s.adj, s.k, mask, diagonal);
  CHECK(mg.levels() >= 3);
  std::vector<Vec3> r1(s.x.size()), r2(s.x.size()), z1, z2;
  for (size_t i = 0; i < s.x.size(); ++i) {
    r1[i] = Vec3(std::sin(double(i)), std::cos(0.3 * double(i)), std::sin(1.7 * double(i)));
    r2[i] = Vec3(std::cos(double(i)), std::sin(0.9 * double(i)), 0.5);
    r1[i] = r1[i].cwiseProduct(mask[i]);
    r2[i] = r2[i].cwiseProduct(mask[i]);
  }
  mg.apply(r1, z1);
  mg.apply(r2, z2);
  CHECK(dot(r2, z1) == Approx(dot(r1, z2)).epsilon(1e-10));
  CHECK(dot(r1, z1) > 0);
  CHECK(dot(r2, z2) > 0);
  bool held_zero = true;
  for (size_t i = 0; i < s.x.size(); ++i)
    for (int a = 0; a < 3; ++a)
      if (mask[i][a] == 0 && z1[i][a] != 0) held_zero = false;
  CHECK(held_zero);
}

TEST_CASE("hexmesh: CG with the lattice multigrid reaches the diagonal's solution sooner") {
  const bool jump = GENERATE(false, true);
  const Cells cells = GENERATE(Cells{12, 12, 12}, Cells{40, 20, 30});
  const Systems s = systems(cells, jump);
  std::vector<Vec3> diag = s.x, multi = s.x;
  const double tolerance = 1e-9;
  const auto rd = solve_frozen_springs(s.adj, s.k, s.free, s.h, tolerance, 100000, diag);
  const auto rm = solve_frozen_springs(s.adj, s.k, s.free, s.h, tolerance, 100000, multi, &cells);
  double gap = 0;
  for (size_t i = 0; i < diag.size(); ++i) gap = std::max(gap, (diag[i] - multi[i]).norm());
  WARN(cells[0] << "x" << cells[1] << "x" << cells[2] << (jump ? ", jumping" : ", smooth")
                << " stiffness: CG " << rd.iterations << " iterations with the diagonal, "
                << rm.iterations << " with the multigrid cycle; gap " << gap);
  CHECK(rd.converged);
  CHECK(rm.converged);
  CHECK(gap < 1e-6 / double(cells[0]));
  CHECK(rm.iterations * 3 < rd.iterations);
  CHECK(rm.iterations < 40);
}

TEST_CASE("hexmesh: the lattice multigrid gives bit-identical solves on 1 and 2 threads") {
  const Cells cells{70, 40, 60};  // passes above the parallel threshold
  const Systems s = systems(cells, true);
  const int threads = omp_get_max_threads();
  std::vector<Vec3> one = s.x, two = s.x;
  omp_set_num_threads(1);
  const auto r1 = solve_frozen_springs(s.adj, s.k, s.free, s.h, 1e-8, 1000, one, &cells);
  omp_set_num_threads(2);
  const auto r2 = solve_frozen_springs(s.adj, s.k, s.free, s.h, 1e-8, 1000, two, &cells);
  omp_set_num_threads(threads);
  CHECK(r1.iterations == r2.iterations);
  CHECK(one == two);
}
