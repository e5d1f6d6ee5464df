#include <catch2/catch.hpp>
#include <cmath>
#include <vector>

#include "shapes/shapes.hpp"
#include "surface/clean.hpp"
#include "surface/topology.hpp"

using namespace octometric;
using surface::TriangleMesh;

namespace {

TriangleMesh append_triangles(const TriangleMesh& m, const std::vector<Eigen::RowVector3i>& tris) {
  TriangleMesh out = m;
  out.F.conservativeResize(m.F.rows() + Index(tris.size()), 3);
  for (size_t i = 0; i < tris.size(); ++i) out.F.row(m.F.rows() + Index(i)) = tris[i];
  return out;
}

}  // namespace

TEST_CASE("clean: a duplicate triangle is removed whatever its orientation", "[clean]") {
  const TriangleMesh box = shapes::box(Vec3(0, 0, 0), Vec3(1, 1, 1), 1);
  const Eigen::RowVector3i t0 = box.F.row(0), t5 = box.F.row(5);
  TriangleMesh m = append_triangles(box, {Eigen::RowVector3i(t0(0), t0(2), t0(1)),  // reversed
                                          Eigen::RowVector3i(t5(1), t5(2), t5(0)),  // rotated
                                          Eigen::RowVector3i(t0(2), t0(1), t0(0))});
  CHECK(surface::analyze_topology(m).nonmanifold_edges > 0);
  const surface::CleanReport r = surface::remove_degenerate_triangles(m, 0.0);
  CHECK(r.removed_duplicate == 3);
  CHECK(r.removed_degenerate == 0);
  CHECK(r.removed_unreferenced_vertices == 0);
  CHECK(m.num_triangles() == box.num_triangles());
  CHECK(m.F == box.F);  // first copies kept, in order
  CHECK(r.tri_old2new.size() == size_t(box.num_triangles() + 3));
  CHECK(r.tri_old2new[0] == 0);
  CHECK(r.tri_old2new[box.num_triangles()] == -1);
  const surface::TopologyReport t = surface::analyze_topology(m);
  CHECK(t.nonmanifold_edges == 0);
  CHECK(t.inconsistent_edges == 0);
  CHECK(t.component[0].genus == 0);
}

TEST_CASE("clean: collapsed, collinear and tiny triangles are removed", "[clean]") {
  TriangleMesh m;
  m.V.resize(8, 3);
  m.V << 0, 0, 0,     //
      1, 0, 0,        //
      0, 1, 0,        //
      0.3, 0.1, 0.7,  // collinear with 0 and 6
      7, 7, 7,        // unreferenced
      1, 1e-6, 0,     // thin but real: area 5e-7
      0.6, 0.2, 1.4,  // 2 × vertex 3
      0.5, 1e-12, 0;  // area 5e-13 with corners 0, 1
  m.F.resize(6, 3);
  m.F << 0, 1, 2,  // kept
      0, 0, 1,     // collapsed
      0, 3, 6,     // collinear: zero area, exactly or to rounding
      0, 1, 5,     // kept
      1, 2, 2,     // collapsed
      0, 7, 1;     // area below the tolerance
  const surface::CleanReport r = surface::remove_degenerate_triangles(m, 1e-10);
  CHECK(r.removed_degenerate == 4);
  CHECK(r.removed_duplicate == 0);
  CHECK(r.tri_old2new == std::vector<Index>{0, -1, -1, 1, -1, -1});
  REQUIRE(m.num_triangles() == 2);
  // Vertices 3, 4, 6, 7 are no longer (or never were) referenced.
  CHECK(r.removed_unreferenced_vertices == 4);
  REQUIRE(m.num_vertices() == 4);
  CHECK(m.F.row(0) == Eigen::RowVector3i(0, 1, 2));
  CHECK(m.F.row(1) == Eigen::RowVector3i(0, 1, 3));
  CHECK(m.V.row(3) == Eigen::RowVector3d(1, 1e-6, 0));
}

TEST_CASE("clean: the area tolerance is absolute", "[clean]") {
  TriangleMesh m;
  m.V.resize(3, 3);
  m.V << 0, 0, 0, 1e-3, 0, 0, 0, 1e-3, 0;  // area 5e-7
  m.F.resize(1, 3);
  m.F << 0, 1, 2;
  TriangleMesh a = m, b = m;
  CHECK(surface::remove_degenerate_triangles(a, 4e-7).removed_degenerate == 0);
  CHECK(surface::remove_degenerate_triangles(b, 6e-7).removed_degenerate == 1);
  CHECK(b.num_triangles() == 0);
  CHECK(b.num_vertices() == 0);
}

TEST_CASE("clean: a clean mesh is left unchanged", "[clean]") {
  const TriangleMesh s = shapes::icosphere(1, 3);
  TriangleMesh m = s;
  const surface::CleanReport r = surface::remove_degenerate_triangles(m, 1e-20);
  CHECK(r.removed_degenerate + r.removed_duplicate + r.removed_unreferenced_vertices == 0);
  CHECK(m.F == s.F);
  CHECK(m.V == s.V);
}

TEST_CASE("clean: many duplicates around one vertex (large bucket)", "[clean]") {
  // A fan of 40 triangles around vertex 0, then each repeated in a rotated order.
  const int n = 40;
  TriangleMesh m;
  m.V.resize(n + 1, 3);
  m.V.row(0) << 0, 0, 0;
  for (int i = 0; i < n; ++i) m.V.row(i + 1) << std::cos(0.1 * i), std::sin(0.1 * i), 0.2 * i;
  m.F.resize(2 * (n - 1), 3);
  for (int i = 0; i + 1 < n; ++i) {
    m.F.row(i) << 0, i + 1, i + 2;
    m.F.row(n - 1 + i) << i + 2, 0, i + 1;
  }
  const surface::CleanReport r = surface::remove_degenerate_triangles(m, 0.0);
  CHECK(r.removed_duplicate == n - 1);
  CHECK(m.num_triangles() == n - 1);
  for (int i = 0; i + 1 < n; ++i) CHECK(r.tri_old2new[i] == i);
}
