// The overlay grid (Tchon §5): counts, coordinates exactly on the box faces, box-face
// bits, orientation; the unique edges (3N(N+1)² for an N³ grid); the padded box; the
// stage's options.
#include <omp.h>

#include <algorithm>
#include <catch2/catch.hpp>

#include "core/error.hpp"
#include "hexmesh/build_edges.hpp"
#include "hexmesh/options.hpp"
#include "hexmesh/overlay_grid.hpp"
#include "hexmesh/quality.hpp"

using namespace octometric;
using namespace octometric::hexmesh;

namespace {

Box3 make_box(const Vec3& lo, const Vec3& hi) {
  Box3 b;
  b.min = lo;
  b.max = hi;
  return b;
}

}  // namespace

TEST_CASE("hexmesh: overlay grid — counts, exact box faces, box bits, positive hexes") {
  const Index nx = 3, ny = 4, nz = 5;
  const Box3 box = make_box(Vec3(-1, 0.1, 3), Vec3(2, 1.3, 5.7));
  const HexMesh m = overlay_grid(box, nx, ny, nz);
  REQUIRE(m.vertices() == (nx + 1) * (ny + 1) * (nz + 1));
  REQUIRE(m.hexes() == nx * ny * nz);
  REQUIRE(m.on_box.size() == size_t(m.vertices()));
  REQUIRE(m.level.size() == size_t(m.hexes()));
  CHECK(std::all_of(m.level.begin(), m.level.end(), [](int l) { return l == 0; }));
  CHECK(m.box.min == box.min);
  CHECK(m.box.max == box.max);
  int corners = 0, edge_vertices = 0, face_vertices = 0;
  for (Index v = 0; v < m.vertices(); ++v) {
    std::uint8_t expect = 0;
    for (int a = 0; a < 3; ++a) {
      const double c = m.V(v, a);
      CHECK(c >= box.min[a]);
      CHECK(c <= box.max[a]);
      if (c == box.min[a]) expect |= std::uint8_t(1u << (2 * a));
      if (c == box.max[a]) expect |= std::uint8_t(1u << (2 * a + 1));
    }
    REQUIRE(m.on_box[size_t(v)] == expect);  // the bits say exactly which faces hold it
    const int faces = __builtin_popcount(expect);
    corners += faces == 3;
    edge_vertices += faces == 2;
    face_vertices += faces == 1;
  }
  CHECK(corners == 8);
  CHECK(edge_vertices == 4 * ((nx - 1) + (ny - 1) + (nz - 1)));
  CHECK(face_vertices == 2 * ((nx - 1) * (ny - 1) + (ny - 1) * (nz - 1) + (nx - 1) * (nz - 1)));
  // Vertex (i, j, k) at i + (nx+1)(j + (ny+1)k), uniform spacing.
  const Vec3 h = box.extent().cwiseQuotient(Vec3(nx, ny, nz));
  for (Index k = 0; k <= nz; ++k)
    for (Index j = 0; j <= ny; ++j)
      for (Index i = 0; i <= nx; ++i) {
        const Index v = i + (nx + 1) * (j + (ny + 1) * k);
        const Vec3 expect = box.min + Vec3(i * h.x(), j * h.y(), k * h.z());
        REQUIRE((Vec3(m.V.row(v)) - expect).norm() <= 1e-14);
      }
  // Rectangular cells: every corner a right angle, positively oriented.
  for (const double q : min_scaled_jacobians(m)) REQUIRE(q == Approx(1).margin(1e-14));
}

TEST_CASE("hexmesh: overlay grid — bad counts and boxes are refused") {
  const Box3 unit = make_box(Vec3::Zero(), Vec3::Ones());
  CHECK_THROWS_AS(overlay_grid(unit, 0), BadOption);
  CHECK_THROWS_AS(overlay_grid(unit, 2, -1, 2), BadOption);
  CHECK_THROWS_AS(overlay_grid(Box3{}, 4), BadInput);
  CHECK_THROWS_AS(overlay_grid(make_box(Vec3::Zero(), Vec3(1, 0, 1)), 4), BadInput);
  CHECK_THROWS_AS(overlay_grid(unit, 2000), ResourceLimit);
}

TEST_CASE("hexmesh: padded box — the solid spans n − 2·margin cells of the grid") {
  const Box3 solid = make_box(Vec3(1, 2, 3), Vec3(2, 4, 7));
  for (const double margin : {0.0, 0.5, 1.0, 2.5}) {
    const Index n = 20;
    const Box3 b = padded_box(solid, n, margin);
    const Vec3 h = b.extent() / double(n);
    for (int a = 0; a < 3; ++a) {
      CHECK((solid.min[a] - b.min[a]) / h[a] == Approx(margin).margin(1e-12));
      CHECK((b.max[a] - solid.max[a]) / h[a] == Approx(margin).margin(1e-12));
      CHECK(solid.extent()[a] / h[a] == Approx(double(n) - 2 * margin));
    }
  }
  CHECK(padded_box(solid, 10, 0).min == solid.min);
  CHECK_THROWS_AS(padded_box(solid, 10, 5), BadOption);
  CHECK_THROWS_AS(padded_box(solid, 10, -1), BadOption);
}

TEST_CASE("hexmesh: build_edges — 3N(N+1)² unique sorted edges, one grid step each") {
  for (Index n = 1; n <= 6; ++n) {
    const HexMesh m = overlay_grid(make_box(Vec3::Zero(), Vec3::Ones()), n);
    const Edges e = build_edges(m);
    CHECK(e.rows() == 3 * n * (n + 1) * (n + 1));
  }
  const Index nx = 4, ny = 2, nz = 3;
  const HexMesh m = overlay_grid(make_box(Vec3::Zero(), Vec3(4, 2, 3)), nx, ny, nz);
  const Edges e = build_edges(m);
  REQUIRE(e.rows() ==
          nx * (ny + 1) * (nz + 1) + (nx + 1) * ny * (nz + 1) + (nx + 1) * (ny + 1) * nz);
  for (Index r = 0; r < e.rows(); ++r) {
    REQUIRE(e(r, 0) < e(r, 1));
    if (r > 0)
      REQUIRE((e(r - 1, 0) < e(r, 0) || (e(r - 1, 0) == e(r, 0) && e(r - 1, 1) < e(r, 1))));
    const Vec3 d = Vec3(m.V.row(e(r, 1))) - Vec3(m.V.row(e(r, 0)));
    REQUIRE(d.norm() == Approx(1));  // unit cells: one step along one axis
  }
  // Every hex edge is among them.
  for (Index h = 0; h < m.hexes(); ++h)
    for (const auto& k : kHexEdge) {
      const Index a = std::min(m.H(h, k[0]), m.H(h, k[1])),
                  b = std::max(m.H(h, k[0]), m.H(h, k[1]));
      bool found = false;
      for (Index r = 0; r < e.rows() && !found; ++r) found = e(r, 0) == a && e(r, 1) == b;
      REQUIRE(found);
    }
  // Thread independence.
  const int threads = omp_get_max_threads();
  omp_set_num_threads(1);
  const Edges one = build_edges(overlay_grid(make_box(Vec3::Zero(), Vec3::Ones()), 9));
  omp_set_num_threads(2);
  const Edges two = build_edges(overlay_grid(make_box(Vec3::Zero(), Vec3::Ones()), 9));
  omp_set_num_threads(threads);
  CHECK(one == two);
}

TEST_CASE("hexmesh: build_edges — shared faces counted once, collapsed edges dropped") {
  const HexMesh m = overlay_grid(make_box(Vec3::Zero(), Vec3(2, 1, 1)), 2, 1, 1);
  CHECK(build_edges(m).rows() == 20);  // two cubes sharing a face: 12 + 12 − 4
  Hexes collapsed = m.H.topRows(1);
  collapsed(0, 5) = collapsed(0, 1);  // edge 1–5 of hex 0 shrunk to a point
  CHECK(build_edges(collapsed, m.vertices()).rows() == 11);
  collapsed(0, 0) = m.vertices();
  CHECK_THROWS_AS(build_edges(collapsed, m.vertices()), InternalError);
}

TEST_CASE("hexmesh: options — defaults valid, bad values name their key, names round-trip") {
  Options o;
  CHECK_NOTHROW(o.validate());
  CHECK(o.grid == 0);  // not set: `run` stops at the metric
  CHECK(!o.requested());
  CHECK(o.grid_cells() == kDefaultGrid);
  o.refine = 1;
  CHECK(o.requested());
  CHECK(o.grid_cells() == o.coarse_grid);
  o.grid = 20;
  CHECK(o.grid_cells() == 20);
  CHECK(o.relax == 0.5);
  CHECK(o.interpolation == metric::Interpolation::log_euclidean);
  auto fails = [](auto change, const std::string& key) {
    Options bad;
    change(bad);
    try {
      bad.validate();
      FAIL("no error for " << key);
    } catch (const BadOption& e) {
      CHECK_THAT(e.what(), Catch::Contains("--hex." + key));
    }
  };
  fails([](Options& b) { b.grid = -1; }, "grid");
  fails([](Options& b) { b.coarse_grid = 0; }, "coarse-grid");
  fails([](Options& b) { b.grid = 801; }, "grid");
  fails([](Options& b) { b.margin = -0.5; }, "margin");
  fails([](Options& b) { b.grid = 4, b.margin = 2; }, "margin");
  fails([](Options& b) { b.relax = 0; }, "relax");
  fails([](Options& b) { b.relax = 1.5; }, "relax");
  fails([](Options& b) { b.tolerance = 0; }, "tolerance");
  fails([](Options& b) { b.max_iterations = -1; }, "max-iterations");
  fails([](Options& b) { b.length_intervals = 0; }, "length-intervals");
  fails([](Options& b) { b.refine = -1; }, "refine");
  fails([](Options& b) { b.refine_threshold = 0; }, "refine-threshold");
  fails([](Options& b) { b.shrink_fraction = 1; }, "shrink-fraction");
  fails([](Options& b) { b.dice = -1; }, "dice");
  fails([](Options& b) { b.max_hexes = 0; }, "max-hexes");
  fails([](Options& b) { b.fit_quality_goal = 0; }, "fit-quality-goal");
  fails([](Options& b) { b.fit_quality_goal = 1; }, "fit-quality-goal");
  fails([](Options& b) { b.fit_quality_rounds = -1; }, "fit-quality-rounds");
  fails([](Options& b) { b.refine = 1, b.margin = 2.5; }, "margin");  // of the 5³ coarse grid
  for (auto t : {InsideTest::centroid, InsideTest::corners})
    CHECK(parse_inside_test(to_string(t)) == t);
  for (auto how : {metric::Interpolation::cell, metric::Interpolation::log_euclidean})
    CHECK(parse_interpolation(to_string(how)) == how);
  CHECK_THROWS_AS(parse_inside_test("middle"), BadOption);
  CHECK_THROWS_AS(parse_interpolation("linear"), BadOption);
}
