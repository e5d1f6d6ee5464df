// Fit measures of a hex mesh against its surface: a 2×2×2 cube fits the 12-triangle cube
// exactly; the trilinear hex volume equals 27-point Gauss quadrature of det J on random
// hexes; affine boxes have det(A) × their volume, and moving interior vertices keeps the
// mesh volume; boundary quads of a 3×3×3 grid are 54 and outward; the Hausdorff distance
// to a translated and to a larger cube; a sphere's enclosed volume between its inscribed
// and circumscribed balls; bit-identical results with 1 and 2 threads.
#include <omp.h>

#include <algorithm>
#include <catch2/catch.hpp>
#include <chrono>
#include <cmath>
#include <numbers>
#include <vector>

#include "core/error.hpp"
#include "hexmesh/fit_measures.hpp"
#include "hexmesh/overlay_grid.hpp"
#include "hexmesh/quality.hpp"
#include "random_points.hpp"
#include "shapes/shapes.hpp"
#include "unit_box.hpp"

using namespace octometric;
using namespace octometric::hexmesh;

using octometric::testing::Random;
using octometric::testing::unit_box;

namespace {

constexpr double pi = std::numbers::pi;

// Corners of the unit cube in VTK_HEXAHEDRON order.
constexpr int kUnitCorner[8][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0},
                                   {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};

Box3 box_of(const Vec3& lo, const Vec3& hi) {
  Box3 b;
  b.min = lo;
  b.max = hi;
  return b;
}

// det of the Jacobian of hex h's trilinear map at (ξ, η, ζ) in [0, 1]³.
double det_jacobian(const HexMesh& m, Index h, const Vec3& xi) {
  Mat3 J = Mat3::Zero();
  for (int c = 0; c < 8; ++c) {
    Vec3 grad;  // ∂N_c/∂ξ_k of N_c = Π_k (ξ_k or 1 − ξ_k)
    for (int k = 0; k < 3; ++k) {
      grad[k] = 1;
      for (int l = 0; l < 3; ++l) {
        const double f = kUnitCorner[c][l] ? xi[l] : 1 - xi[l];
        grad[k] *= l == k ? (kUnitCorner[c][l] ? 1.0 : -1.0) : f;
      }
    }
    J += m.V.row(m.H(h, c)).transpose() * grad.transpose();
  }
  return J.determinant();
}

// ∫ det J over the unit cube by the 3 × 3 × 3 Gauss–Legendre rule: exact, det J having
// degree ≤ 2 in each variable.
double gauss_volume(const HexMesh& m, Index h) {
  const double g = 0.5 * std::sqrt(0.6);
  const double node[3] = {0.5 - g, 0.5, 0.5 + g}, weight[3] = {5.0 / 18, 8.0 / 18, 5.0 / 18};
  double v = 0;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k)
        v +=
            weight[i] * weight[j] * weight[k] * det_jacobian(m, h, Vec3(node[i], node[j], node[k]));
  return v;
}

// Every vertex (interior_only: the vertices on no box face) moved by up to ±amount.
void perturb(HexMesh& m, Random& rng, double amount, bool interior_only) {
  for (Index v = 0; v < m.vertices(); ++v)
    if (!interior_only || m.on_box[size_t(v)] == 0)
      m.V.row(v) += rng.point(-amount, amount).transpose();
}

void check_same(const HausdorffReport& a, const HausdorffReport& b) {
  CHECK(a.mesh_to_surface_max == b.mesh_to_surface_max);
  CHECK(a.mesh_to_surface_mean == b.mesh_to_surface_mean);
  CHECK(a.surface_to_mesh_max == b.surface_to_mesh_max);
  CHECK(a.surface_to_mesh_mean == b.surface_to_mesh_mean);
  CHECK(a.hausdorff == b.hausdorff);
  CHECK(a.worst_point == b.worst_point);
  CHECK(a.worst_on_mesh == b.worst_on_mesh);
}

}  // namespace

TEST_CASE("fit_measures: a 2x2x2 unit cube fits the 12-triangle cube exactly", "[fit_measures]") {
  const HexMesh mesh = overlay_grid(unit_box(), 2);
  const surface::TriangleMesh cube = shapes::box(Vec3::Zero(), Vec3::Ones(), 1);
  REQUIRE(cube.num_triangles() == 12);
  const spatial::TriangleBVH bvh(cube);
  const HausdorffReport r = hausdorff(mesh, bvh, cube);
  CHECK(r.mesh_to_surface_max <= 1e-12);
  CHECK(r.mesh_to_surface_mean <= 1e-12);
  CHECK(r.surface_to_mesh_max <= 1e-12);
  CHECK(r.surface_to_mesh_mean <= 1e-12);
  CHECK(r.hausdorff <= 1e-12);
  CHECK(mesh_volume(mesh) == Approx(1).margin(1e-14));
  CHECK(enclosed_volume(cube) == Approx(1).margin(1e-14));
  for (Index h = 0; h < mesh.hexes(); ++h) CHECK(hex_volume(mesh, h) == Approx(0.125));
}

TEST_CASE("fit_measures: hex_volume equals 27-point Gauss quadrature of det J", "[fit_measures]") {
  const auto seed = GENERATE(range(1, 21));
  Random rng(std::uint64_t(seed) * 7919);
  HexMesh m = overlay_grid(unit_box(), 1);
  perturb(m, rng, 0.25, false);
  const Vec3 shift = rng.point(-10, 10);
  const double scale = rng.uniform(0.01, 100);
  for (Index v = 0; v < 8; ++v) m.V.row(v) = (scale * m.V.row(v).transpose() + shift).transpose();
  REQUIRE(min_scaled_jacobian(m, 0) > 0);
  const double exact = gauss_volume(m, 0);
  INFO("seed " << seed << ", volume " << exact);
  CHECK(hex_volume(m, 0) == Approx(exact).epsilon(1e-12));
  CHECK(std::abs(exact / (scale * scale * scale) - 1) > 1e-3);  // not the cube's volume

  // Mirrored (corners 0–3 swapped with 4–7): the same volume, negative.
  HexMesh mirrored = m;
  for (int k = 0; k < 4; ++k) std::swap(mirrored.H(0, k), mirrored.H(0, k + 4));
  CHECK(hex_volume(mirrored, 0) == Approx(-exact).epsilon(1e-12));
}

TEST_CASE("fit_measures: an affine-mapped box has det(A) times its volume", "[fit_measures]") {
  HexMesh m = overlay_grid(box_of(Vec3::Zero(), Vec3(2, 1, 3)), 3, 4, 5);
  Mat3 A;
  A << 1.2, 0.3, -0.4, 0.1, 0.9, 0.5, -0.2, 0.6, 1.1;
  const Vec3 t(3, -1, 2);
  for (Index v = 0; v < m.vertices(); ++v)
    m.V.row(v) = (A * m.V.row(v).transpose() + t).transpose();
  REQUIRE(A.determinant() > 0);
  CHECK(mesh_volume(m) == Approx(6 * A.determinant()).epsilon(1e-13));
  const double cell = 6.0 / (3 * 4 * 5) * A.determinant();
  for (Index h = 0; h < m.hexes(); ++h) CHECK(hex_volume(m, h) == Approx(cell).epsilon(1e-12));
}

TEST_CASE("fit_measures: moving interior vertices keeps the mesh volume", "[fit_measures]") {
  HexMesh m = overlay_grid(unit_box(), 6);
  Random rng(42);
  perturb(m, rng, 0.3 / 6, true);
  CHECK(mesh_volume(m) == Approx(1).epsilon(1e-13));
  // Not every hex still has volume 1/216: the trilinear volumes shifted between hexes.
  double spread = 0;
  for (Index h = 0; h < m.hexes(); ++h)
    spread = std::max(spread, std::abs(hex_volume(m, h) - 1.0 / 216));
  CHECK(spread > 1e-4);
}

TEST_CASE("fit_measures: boundary quads of a 3x3x3 grid are 54 and outward", "[fit_measures]") {
  HexMesh m = overlay_grid(unit_box(), 3);
  const Quads quads = boundary_quads(m);
  REQUIRE(quads.rows() == 54);
  const Vec3 centre = Vec3::Constant(0.5);
  for (Index q = 0; q < Index(quads.rows()); ++q) {
    Vec3 p[4];
    for (int k = 0; k < 4; ++k) {
      p[k] = m.V.row(quads(q, k)).transpose();
      CHECK(m.on_box[size_t(quads(q, k))] != 0);
    }
    const Vec3 normal = (p[2] - p[0]).cross(p[3] - p[1]);
    CHECK(normal.dot(0.25 * (p[0] + p[1] + p[2] + p[3]) - centre) > 0);
    CHECK(quads(q, 0) == quads.row(q).minCoeff());
  }
  CHECK(boundary_quads(m) == quads);

  // The quads' cone volumes add up to the mesh volume, for any vertex positions.
  Random rng(3);
  perturb(m, rng, 0.1, false);
  const Quads moved = boundary_quads(m);
  double sum = 0;
  for (Index q = 0; q < Index(moved.rows()); ++q)
    sum += bilinear_cone_volume(m.V.row(moved(q, 0)).transpose(), m.V.row(moved(q, 1)).transpose(),
                                m.V.row(moved(q, 2)).transpose(), m.V.row(moved(q, 3)).transpose());
  CHECK(sum == Approx(mesh_volume(m)).epsilon(1e-12));
  CHECK(std::abs(sum - 1) > 1e-3);
}

TEST_CASE("fit_measures: Hausdorff distance to the cube translated by d along x is d",
          "[fit_measures]") {
  const double d = 0.125;
  const HexMesh mesh = overlay_grid(unit_box(), 3);
  const surface::TriangleMesh moved = shapes::box(Vec3(d, 0, 0), Vec3(1 + d, 1, 1), 1);
  const spatial::TriangleBVH bvh(moved);
  const HausdorffReport r = hausdorff(mesh, bvh, moved, 5);
  CHECK(r.mesh_to_surface_max == Approx(d).margin(1e-12));
  CHECK(r.surface_to_mesh_max == Approx(d).margin(1e-12));
  CHECK(r.hausdorff == Approx(d).margin(1e-12));
  CHECK(r.mesh_to_surface_mean > 0);
  CHECK(r.mesh_to_surface_mean < d);
  CHECK(r.surface_to_mesh_mean > 0);
  CHECK(r.surface_to_mesh_mean < d);
  CHECK(r.worst_on_mesh);
  // On the mesh's −x or +x face (equal distances up to rounding of the samples).
  const double x = r.worst_point.x();
  CHECK(std::min(std::abs(x), std::abs(x - 1)) < 1e-12);
}

TEST_CASE("fit_measures: Hausdorff distance to a larger cube is one-sided", "[fit_measures]") {
  const double a = 0.25;
  const HexMesh mesh = overlay_grid(unit_box(), 4);
  const surface::TriangleMesh larger = shapes::box(Vec3::Constant(-a), Vec3::Constant(1 + a), 2);
  const spatial::TriangleBVH bvh(larger);
  const HausdorffReport r = hausdorff(mesh, bvh, larger);
  // Every boundary point has one coordinate 0 or 1: at distance a from the face beyond.
  CHECK(r.mesh_to_surface_max == Approx(a).margin(1e-12));
  CHECK(r.mesh_to_surface_mean == Approx(a).margin(1e-12));
  // The larger cube's corners are a√3 from the mesh's corners, its face centres a.
  CHECK(r.surface_to_mesh_max == Approx(a * std::sqrt(3.0)).margin(1e-12));
  CHECK(r.surface_to_mesh_mean > a);
  CHECK(r.surface_to_mesh_mean < a * std::sqrt(3.0));
  CHECK(r.hausdorff == r.surface_to_mesh_max);
  CHECK_FALSE(r.worst_on_mesh);
  for (int k = 0; k < 3; ++k) {  // at a corner of the larger cube
    const double c = r.worst_point[k];
    CHECK(std::min(std::abs(c + a), std::abs(c - 1 - a)) < 1e-12);
  }
}

TEST_CASE("fit_measures: a surface much finer than the quads is sampled at its vertices",
          "[fit_measures]") {
  // The larger cube of the test above, once in 8 triangles per face (each sampled on the
  // full lattice) and once in 2 · 48² (legs 1.5/48, below the quads' sampling spacing
  // 0.25/3: corners only). The same maximum (a corner of the larger cube, a vertex of
  // both); the fine one's area-weighted mean is the exact mean distance of a face,
  // ∫ sqrt(a² + dx² + dy²) / (1 + 2a)², dx = max(0, −x, x − 1) (midpoint rule), the
  // coarse one's is biased towards its corners.
  const double a = 0.25;
  const HexMesh mesh = overlay_grid(unit_box(), 4);
  const auto coarse = shapes::box(Vec3::Constant(-a), Vec3::Constant(1 + a), 2);
  const auto fine = shapes::box(Vec3::Constant(-a), Vec3::Constant(1 + a), 48);
  const HausdorffReport c = hausdorff(mesh, spatial::TriangleBVH(coarse), coarse);
  const HausdorffReport f = hausdorff(mesh, spatial::TriangleBVH(fine), fine);
  CHECK(f.surface_to_mesh_max == Approx(a * std::sqrt(3.0)).margin(1e-12));
  CHECK(f.surface_to_mesh_max == c.surface_to_mesh_max);
  const int n = 1000;
  double sum = 0;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const double x = -a + (i + 0.5) * (1 + 2 * a) / n, y = -a + (j + 0.5) * (1 + 2 * a) / n;
      const double dx = std::max({0.0, -x, x - 1}), dy = std::max({0.0, -y, y - 1});
      sum += std::sqrt(a * a + dx * dx + dy * dy);
    }
  const double exact = sum / (double(n) * n);
  CHECK(f.surface_to_mesh_mean == Approx(exact).epsilon(2e-3));
  CHECK(c.surface_to_mesh_mean > 1.05 * exact);
  CHECK(f.mesh_to_surface_max == Approx(a).margin(1e-12));
}

TEST_CASE("fit_measures: a sphere's enclosed volume lies between its two balls", "[fit_measures]") {
  const double r = 2;
  const Vec3 centre(5, -3, 7);
  const surface::TriangleMesh sphere = shapes::icosphere(r, 4, centre);
  // The convex polyhedron contains the ball of its smallest face-plane distance.
  double rho = r;
  for (Index f = 0; f < sphere.num_triangles(); ++f) {
    const Vec3 a = sphere.corner(f, 0), b = sphere.corner(f, 1), c = sphere.corner(f, 2);
    rho = std::min(rho, std::abs((a - centre).dot((b - a).cross(c - a).normalized())));
  }
  const double v = enclosed_volume(sphere);
  INFO("volume " << v << ", inscribed radius " << rho);
  CHECK(v <= 4.0 / 3 * pi * r * r * r);
  CHECK(v >= 4.0 / 3 * pi * rho * rho * rho);
  CHECK(v == Approx(4.0 / 3 * pi * r * r * r).epsilon(5e-3));
}

TEST_CASE("fit_measures: 1 and 2 threads give bit-identical figures", "[fit_measures]") {
  HexMesh m = overlay_grid(unit_box(), 18);
  Random rng(11);
  perturb(m, rng, 0.2 / 18, true);
  const surface::TriangleMesh sphere = shapes::icosphere(0.45, 3, Vec3::Constant(0.5));
  const spatial::TriangleBVH bvh(sphere);
  const int threads = omp_get_max_threads();
  omp_set_num_threads(1);
  const double v1 = mesh_volume(m), e1 = enclosed_volume(sphere);
  const HausdorffReport r1 = hausdorff(m, bvh, sphere);
  omp_set_num_threads(2);
  const double v2 = mesh_volume(m), e2 = enclosed_volume(sphere);
  const HausdorffReport r2 = hausdorff(m, bvh, sphere);
  omp_set_num_threads(threads);
  CHECK(v1 == v2);
  CHECK(e1 == e2);
  check_same(r1, r2);
  CHECK(r1.hausdorff > 0.05);  // the sphere is well inside the box
}

TEST_CASE("fit_measures: shares below thresholds", "[fit_measures]") {
  const std::vector<double> q = {0.1, 0.25, 0.4, 0.6, 0.2, 0.9, -0.5, 0.5};
  const auto s = share_below(q);
  CHECK(s[0] == 2.0 / 8);  // 0.1, −0.5 (0.2 itself is not below)
  CHECK(s[1] == 4.0 / 8);
  CHECK(s[2] == 5.0 / 8);
  CHECK(share_below(std::vector<double>{}) == std::array<double, 3>{0, 0, 0});
  CHECK(share_below(q, {0, 1, 2}) == std::array<double, 3>{1.0 / 8, 1, 1});
}

TEST_CASE("fit_measures: bad arguments throw", "[fit_measures]") {
  const HexMesh mesh = overlay_grid(unit_box(), 2);
  const surface::TriangleMesh cube = shapes::box(Vec3::Zero(), Vec3::Ones(), 1);
  const spatial::TriangleBVH bvh(cube);
  CHECK_THROWS_AS(hausdorff(mesh, bvh, cube, 1), BadOption);
  CHECK_THROWS_AS(hausdorff(HexMesh(), bvh, cube), BadInput);
  CHECK_THROWS_AS(hausdorff(mesh, spatial::TriangleBVH(), cube), BadInput);
}

TEST_CASE("fit_measures: timing, 10k boundary quads vs a 100k-triangle surface",
          "[.][fit_measures_bench]") {
  // A fitted case (the grid's boundary on the box surface) and a loose one (the grid over
  // a torus's bounds): the closest-point queries are slower far from the surface.
  const surface::TriangleMesh box = shapes::box(Vec3::Zero(), Vec3::Ones(), 91);
  const surface::TriangleMesh torus = shapes::torus(0.3, 0.12, 500, 100);
  for (const surface::TriangleMesh* surface : {&box, &torus}) {
    const spatial::TriangleBVH bvh(*surface);
    const HexMesh mesh = overlay_grid(bvh.bounds(), 41);
    for (const int s : {2, 4, 6}) {
      const auto start = std::chrono::steady_clock::now();
      const HausdorffReport r = hausdorff(mesh, bvh, *surface, s);
      const double seconds =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      WARN((surface == &box ? "box" : "torus")
           << ", s = " << s << ": " << boundary_quads(mesh).rows() << " quads vs "
           << surface->num_triangles() << " triangles, " << omp_get_max_threads()
           << " threads: " << seconds << " s (hausdorff " << r.hausdorff << ")");
    }
  }
}
