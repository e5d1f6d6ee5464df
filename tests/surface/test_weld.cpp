#include <algorithm>
#include <catch2/catch.hpp>
#include <random>
#include <tuple>
#include <vector>

#include "shapes/shapes.hpp"
#include "surface/topology.hpp"
#include "surface/weld.hpp"

using namespace octometric;
using surface::TriangleMesh;

namespace {

// STL-like soup: every triangle with its own three vertices.
TriangleMesh soup(const TriangleMesh& m) {
  TriangleMesh s;
  s.V.resize(3 * m.F.rows(), 3);
  s.F.resize(m.F.rows(), 3);
  for (Index f = 0; f < m.num_triangles(); ++f)
    for (int c = 0; c < 3; ++c) {
      s.V.row(3 * f + c) = m.V.row(m.F(f, c));
      s.F(f, c) = 3 * f + c;
    }
  return s;
}

TriangleMesh shuffled(const TriangleMesh& m, unsigned seed) {
  std::vector<Index> perm(static_cast<size_t>(m.num_triangles()));
  for (size_t i = 0; i < perm.size(); ++i) perm[i] = Index(i);
  std::mt19937 rng(seed);
  std::shuffle(perm.begin(), perm.end(), rng);
  TriangleMesh s = m;
  for (size_t i = 0; i < perm.size(); ++i) s.F.row(Index(i)) = m.F.row(perm[i]);
  return s;
}

TriangleMesh points_in_triangles(const std::vector<Vec3>& p) {
  TriangleMesh m;
  m.V.resize(Index(p.size()), 3);
  for (size_t i = 0; i < p.size(); ++i) m.V.row(Index(i)) = p[i];
  m.F.resize(Index(p.size() + 2) / 3, 3);
  for (Index f = 0; f < m.num_triangles(); ++f)
    for (int c = 0; c < 3; ++c) m.F(f, c) = std::min<Index>(3 * f + c, Index(p.size()) - 1);
  return m;
}

}  // namespace

TEST_CASE("weld: an STL-like soup welds back to the shape", "[weld]") {
  for (int n : {1, 3}) {
    const TriangleMesh box = shapes::box(Vec3(-1, 0, 2), Vec3(1, 3, 4), n);
    const TriangleMesh s = soup(box);
    for (double tol : {0.0, 1e-9, 1e-3}) {
      const surface::WeldResult w = surface::weld_vertices(s, tol);
      CHECK(w.mesh.num_vertices() == box.num_vertices());
      CHECK(w.mesh.num_triangles() == box.num_triangles());
      CHECK(w.merged == s.num_vertices() - box.num_vertices());
      const surface::TopologyReport t = surface::analyze_topology(w.mesh);
      CHECK(t.components == 1);
      CHECK(t.open_edges == 0);
      CHECK(t.inconsistent_edges == 0);
      CHECK(t.component[0].genus == 0);
      // The first copy of each position is the representative: same order as the soup.
      for (Index v = 0; v < s.num_vertices(); ++v) CHECK(w.mesh.V.row(w.old2new[v]) == s.V.row(v));
    }
  }
}

TEST_CASE("weld: representative is the lowest index, unreferenced vertices are dropped", "[weld]") {
  TriangleMesh m;
  m.V.resize(7, 3);
  m.V << 0, 0, 0,  //
      1, 0, 0,     //
      9, 9, 9,     // unreferenced
      0, 1, 0,     //
      1, 0, 0,     // copy of 1
      0, 0, 0,     // copy of 0
      0, 0, 1;
  m.F.resize(2, 3);
  m.F << 0, 1, 3,  //
      5, 6, 4;
  const surface::WeldResult w = surface::weld_vertices(m, 0.0);
  CHECK(w.mesh.num_vertices() == 4);
  CHECK(w.merged == 2);
  CHECK(w.old2new == std::vector<Index>{0, 1, -1, 2, 1, 0, 3});
  CHECK(w.mesh.F.row(0) == Eigen::RowVector3i(0, 1, 2));
  CHECK(w.mesh.F.row(1) == Eigen::RowVector3i(0, 3, 1));
  CHECK(w.mesh.V.row(3) == Eigen::RowVector3d(0, 0, 1));
}

TEST_CASE("weld: jittered copies within the tolerance merge, beyond it they do not", "[weld]") {
  const double tol = 1e-4;
  const TriangleMesh box = shapes::box(Vec3(0, 0, 0), Vec3(1, 1, 1), 2);
  TriangleMesh near = soup(box), far = soup(box);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<int> copies(static_cast<size_t>(box.num_vertices()), 0);
  for (Index v = 0; v < near.num_vertices(); ++v) {
    // |jitter| <= 0.3 tol: two copies are at most 0.6 tol apart.
    Vec3 d(u(rng), u(rng), u(rng));
    near.V.row(v) += (0.3 * tol * d.normalized()).transpose();
    // The k-th copy of a point moves by 3 k tol (± 0.5 tol): never within the tolerance.
    const int k = copies[box.F(v / 3, v % 3)]++;
    far.V(v, 0) += 3 * tol * k + 0.5 * tol * u(rng);
  }
  CHECK(surface::weld_vertices(near, tol).mesh.num_vertices() == box.num_vertices());
  CHECK(surface::weld_vertices(near, 0.0).mesh.num_vertices() == near.num_vertices());
  CHECK(surface::weld_vertices(far, tol).mesh.num_vertices() == far.num_vertices());
  CHECK(surface::weld_vertices(far, tol).merged == 0);
}

TEST_CASE("weld: pairs across cell boundaries and signs, chains, signed zero", "[weld]") {
  const double t = 0.5;
  SECTION("neighbouring cells, negative coordinates") {
    const TriangleMesh m = points_in_triangles({{-0.01, 10.0, -3.0},
                                                {0.01, 10.0, -3.0},
                                                {-7.49, -7.49, -7.49},
                                                {-7.51, -7.51, -7.51},
                                                {100, 100, 100},
                                                {100.6, 100, 100}});
    const surface::WeldResult w = surface::weld_vertices(m, t);
    CHECK(w.old2new == std::vector<Index>{0, 0, 1, 1, 2, 3});
  }
  SECTION("the weld is transitive: a chain of close points becomes one") {
    const TriangleMesh m = points_in_triangles({{0, 0, 0}, {0.4, 0, 0}, {0.8, 0, 0}});
    CHECK(surface::weld_vertices(m, t).mesh.num_vertices() == 1);
  }
  SECTION("-0 and +0 are equal") {
    const TriangleMesh m = points_in_triangles({{0.0, 1, 2}, {-0.0, 1, 2}, {1, 1, 1}});
    CHECK(surface::weld_vertices(m, 0.0).mesh.num_vertices() == 2);
  }
}

TEST_CASE("weld: result does not depend on triangle order", "[weld]") {
  const TriangleMesh shape =
      shapes::concatenate(shapes::torus(3, 1, 24, 12), shapes::icosphere(1, 2, Vec3(10, 0, 0)));
  const TriangleMesh a = soup(shape);
  const TriangleMesh b = soup(shuffled(shape, 42));
  const surface::WeldResult wa = surface::weld_vertices(a, 1e-6);
  const surface::WeldResult wb = surface::weld_vertices(b, 1e-6);
  CHECK(wa.mesh.num_vertices() == shape.num_vertices());
  CHECK(wb.mesh.num_vertices() == shape.num_vertices());
  CHECK(wa.merged == wb.merged);
  const surface::TopologyReport ta = surface::analyze_topology(wa.mesh);
  const surface::TopologyReport tb = surface::analyze_topology(wb.mesh);
  CHECK(ta.components == 2);
  CHECK(tb.components == 2);
  // Component order is by lowest triangle, which the shuffle changes: compare as sets.
  auto summary = [](const surface::TopologyReport& t) {
    std::vector<std::tuple<int, Index, Index, bool>> s;
    for (const auto& c : t.component) s.emplace_back(c.genus, c.triangles, c.vertices, c.closed);
    std::sort(s.begin(), s.end());
    return s;
  };
  CHECK(summary(ta) == summary(tb));
  CHECK(std::get<0>(summary(ta)[0]) == 0);
  CHECK(std::get<0>(summary(ta)[1]) == 1);
  CHECK(ta.open_edges == tb.open_edges);
  CHECK(ta.nonmanifold_edges == tb.nonmanifold_edges);
  CHECK(ta.nonmanifold_vertices == tb.nonmanifold_vertices);
}

TEST_CASE("weld: same classes as a brute-force all-pairs weld", "[weld]") {
  // Points on a lattice of spacing ~ tolerance with jitter: many pairs near the
  // tolerance, chains, and points near cell faces, edges and corners.
  const double tol = GENERATE(0.01, 0.0031, 7.0);
  std::mt19937 rng(123);
  std::uniform_int_distribution<int> cell(-6, 6);
  std::uniform_real_distribution<double> jitter(-0.6 * tol, 0.6 * tol);
  std::vector<Vec3> p;
  for (int i = 0; i < 1500; ++i)
    p.emplace_back(1.1 * tol * cell(rng) + jitter(rng), 1.1 * tol * cell(rng) + jitter(rng),
                   1.1 * tol * cell(rng) + jitter(rng) - 0.37);
  const TriangleMesh m = points_in_triangles(p);
  std::vector<Index> parent(p.size());
  for (size_t i = 0; i < p.size(); ++i) parent[i] = Index(i);
  auto root = [&](Index x) {
    while (parent[x] != x) x = parent[x];
    return x;
  };
  for (size_t i = 0; i < p.size(); ++i)
    for (size_t j = 0; j < i; ++j)
      if ((p[i] - p[j]).squaredNorm() <= tol * tol) {
        const Index a = root(Index(i)), b = root(Index(j));
        parent[std::max(a, b)] = std::min(a, b);
      }
  std::vector<Index> expected(p.size());
  Index n = 0;
  for (size_t i = 0; i < p.size(); ++i)
    expected[i] = root(Index(i)) == Index(i) ? n++ : expected[root(Index(i))];
  const surface::WeldResult w = surface::weld_vertices(m, tol);
  CHECK(w.mesh.num_vertices() == n);
  CHECK(n > 10);
  CHECK(n < Index(p.size()) / 2);
  CHECK(w.old2new == expected);
}
