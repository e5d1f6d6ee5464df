// The TMOP energy (hexmesh/tmop_energy.hpp): 0 at rotations, its gradient against finite
// differences, the regularised determinant's limits. Untangling and target-matrix
// optimisation (hexmesh/hex_optimize.hpp): a perturbed grid
// of unit cubes with inverted hexes comes back close to the grid (its optimum); a flat
// target flattens a slab free to do so; a cube grid projected onto a sphere is untangled
// with its boundary sliding on the sphere; vertices on a feature line stay on it; 1 and 2
// threads give bit-identical positions; a hex that cannot be untangled is reported.
#include <omp.h>

#include <algorithm>
#include <array>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <random>
#include <vector>

#include "core/error.hpp"
#include "hexmesh/hex_optimize.hpp"
#include "hexmesh/overlay_grid.hpp"
#include "hexmesh/quality.hpp"
#include "hexmesh/tmop_energy.hpp"

using namespace octometric;
using namespace octometric::hexmesh;

namespace {

Box3 cube(double lo, double hi) {
  Box3 b;
  b.min = Vec3::Constant(lo);
  b.max = Vec3::Constant(hi);
  return b;
}

// Interior (boundary-free) vertices fixed on the box, the others free.
std::vector<VertexRole> interior_free(const HexMesh& m) {
  std::vector<VertexRole> role(size_t(m.vertices()), VertexRole::free);
  for (Index v = 0; v < m.vertices(); ++v)
    if (m.on_box[size_t(v)] != 0) role[size_t(v)] = VertexRole::fixed;
  return role;
}

// Every coordinate of the free vertices moved by a uniform amount in [−a, a) (mt19937's
// raw output, the same on every platform).
void perturb(HexMesh& m, const std::vector<VertexRole>& role, double a, unsigned seed) {
  std::mt19937 rng(seed);
  for (Index v = 0; v < m.vertices(); ++v) {
    if (role[size_t(v)] != VertexRole::free) continue;
    for (int j = 0; j < 3; ++j) m.V(v, j) += a * (2 * (double(rng()) / 4294967296.0) - 1);
  }
}

void print(const char* name, const OptimizeReport& r) {
  std::printf(
      "[hex_optimize] %s: iterations %d (%d relaxed) + %d + %d, inverted %d -> %d, min SJ %.4f -> "
      "%.4f -> %.4f, "
      "mean SJ %.4f, energy %.4g -> %.4g, %lld vertex updates (%lld moves) in %.3f s = %.3g "
      "updates/s, converged %d\n",
      name, r.untangle_iterations, r.relaxed_iterations, r.smooth_iterations, r.worst_iterations,
      r.inverted_before, r.inverted_after, r.min_sj_before, r.min_sj_smoothed, r.min_sj_after,
      r.mean_sj_after, r.energy_before, r.energy_after, static_cast<long long>(r.vertex_updates),
      static_cast<long long>(r.vertex_moves), r.seconds, double(r.vertex_updates) / r.seconds,
      int(r.converged));
}

// Mean length of the hexes' edges along local axis 0 (x in the grid) and 2 (z).
std::array<double, 2> mean_x_and_z_edges(const HexMesh& m) {
  double x = 0, z = 0;
  for (Index h = 0; h < m.hexes(); ++h) {
    auto length = [&](int a, int b) { return (m.V.row(m.H(h, a)) - m.V.row(m.H(h, b))).norm(); };
    x += length(0, 1) + length(3, 2) + length(4, 5) + length(7, 6);
    z += length(0, 4) + length(1, 5) + length(2, 6) + length(3, 7);
  }
  return {x / (4.0 * m.hexes()), z / (4.0 * m.hexes())};
}

// Snaps z to the plane z = 0.
struct PlaneZ0 : VertexProjector {
  Vec3 project(Index, const Vec3& p) const override { return {p.x(), p.y(), 0.0}; }
};

// Radial projection onto the sphere of radius r about the origin.
struct Sphere : VertexProjector {
  double r = 1;
  Vec3 project(Index, const Vec3& p) const override { return r * p / p.norm(); }
};

// Onto the z axis.
struct ZAxis : VertexProjector {
  Vec3 project(Index, const Vec3& p) const override { return {0.0, 0.0, p.z()}; }
};

// The n³ grid over [−1, 1]³ with its boundary vertices projected radially onto the unit
// sphere, as surface vertices.
HexMesh sphere_grid(Index n, std::vector<VertexRole>& role) {
  HexMesh m = overlay_grid(cube(-1, 1), n);
  role.assign(size_t(m.vertices()), VertexRole::free);
  for (Index v = 0; v < m.vertices(); ++v) {
    if (m.on_box[size_t(v)] == 0) continue;
    role[size_t(v)] = VertexRole::surface;
    m.V.row(v) = Sphere{}.project(v, Vec3(m.V.row(v))).transpose();
  }
  return m;
}

// Appends a mirrored unit hex at x + 5 whose corners are fixed but corner 0: no move of one
// corner makes it valid, so the untangling always stalls with it inverted.
void add_hopeless_hex(HexMesh& m, std::vector<VertexRole>& role) {
  const Index base = m.vertices();
  const HexMesh c = overlay_grid(cube(0, 1), 1);
  m.V.conservativeResize(base + 8, 3);
  m.H.conservativeResize(m.hexes() + 1, 8);
  for (Index v = 0; v < 8; ++v) {
    m.V.row(base + v) = c.V.row(v);
    m.V(base + v, 0) += 5;
    m.V(base + v, 2) = 1 - m.V(base + v, 2);
    role.push_back(v == 0 ? VertexRole::free : VertexRole::fixed);
  }
  for (int k = 0; k < 8; ++k) m.H(m.hexes() - 1, k) = base + c.H(0, k);
  m.level.push_back(0);
  m.on_box.resize(size_t(m.vertices()), 0);
}

std::vector<Mat3> uniform_target(const HexMesh& m, const Mat3& w) {
  return std::vector<Mat3>(size_t(m.hexes()), w);
}

}  // namespace

TEST_CASE("hex_optimize: the TMOP energy is 0 at rotations and its gradient is exact",
          "[hex_optimize]") {
  const Mat3 rotation = Eigen::AngleAxisd(0.7, Vec3(1, 2, 3).normalized()).toRotationMatrix();
  CHECK(std::abs(tmop_energy(rotation, 0, 0.5, nullptr)) < 1e-14);
  CHECK(tmop_energy(2 * rotation, 0, 0, nullptr) == Approx(0).margin(1e-14));  // shape only
  CHECK(tmop_energy(2 * rotation, 0, 0.5, nullptr) > 0.1);
  Mat3 mirror = Mat3::Identity();
  mirror(2, 2) = -1;
  CHECK(std::isinf(tmop_energy(mirror, 0, 0.5, nullptr)));
  CHECK(std::isfinite(tmop_energy(mirror, 0.1, 0.5, nullptr)));
  for (const double delta : {0.0, 0.05}) {
    Mat3 t;
    t << 1.1, 0.2, -0.1, 0.05, 0.8, 0.3, -0.2, 0.1, 0.6;
    Mat3 g;
    const double mu = tmop_energy(t, delta, 0.7, &g);
    REQUIRE(std::isfinite(mu));
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) {
        const double e = 1e-6;
        Mat3 up = t, down = t;
        up(i, j) += e;
        down(i, j) -= e;
        const double fd =
            (tmop_energy(up, delta, 0.7, nullptr) - tmop_energy(down, delta, 0.7, nullptr)) /
            (2 * e);
        CHECK(g(i, j) == Approx(fd).margin(1e-7));
      }
  }
  CHECK(regularised_det(0.3, 0).value == 0.3);
  CHECK(regularised_det(-0.3, 0).value == 0);
  CHECK(regularised_det(-1e6, 1e-3).value == Approx(1e-12).epsilon(1e-9));  // no cancellation
  CHECK(regularised_det(0, 0.1).value == Approx(0.1));
}

TEST_CASE("hex_optimize: a corner's energy, gradient and Hessian are exact", "[hex_optimize]") {
  Mat3 w_inv, c;
  w_inv << 1.3, 0.1, 0.0, -0.2, 0.9, 0.1, 0.05, 0.0, 1.6;
  c << 1.1, 0.2, -0.1, 0.05, 0.8, 0.3, -0.2, 0.1, 0.6;
  const Vec3 b(-1, 0.5, 0.25);
  // T(x) = W⁻¹ x bᵀ + C, x the moving corner.
  const auto t_of = [&](const Vec3& x) { return Mat3(w_inv * x * b.transpose() + c); };
  const Vec3 x0(0.1, -0.05, 0.2);
  for (const double delta : {0.0, 0.05, 0.5}) {
    const CornerEnergy e = tmop_corner_energy(t_of(x0), w_inv, b, delta, 0.7);
    REQUIRE(std::isfinite(e.value));
    CHECK(e.value == Approx(tmop_energy(t_of(x0), delta, 0.7, nullptr)).epsilon(1e-14));
    const double h = 1e-5;
    for (int j = 0; j < 3; ++j) {
      const Vec3 step = h * Vec3::Unit(j);
      const CornerEnergy up = tmop_corner_energy(t_of(x0 + step), w_inv, b, delta, 0.7);
      const CornerEnergy down = tmop_corner_energy(t_of(x0 - step), w_inv, b, delta, 0.7);
      CHECK(e.gradient[j] == Approx((up.value - down.value) / (2 * h)).margin(1e-7));
      for (int i = 0; i < 3; ++i)
        CHECK(e.hessian(i, j) ==
              Approx((up.gradient[i] - down.gradient[i]) / (2 * h)).margin(1e-6));
    }
    CHECK((e.hessian - e.hessian.transpose()).norm() < 1e-12);
  }
  // Outside the domain (δ = 0, det T ≤ 0): +∞.
  Mat3 mirror = Mat3::Identity();
  mirror(2, 2) = -1;
  CHECK(std::isinf(tmop_corner_energy(mirror, Mat3::Identity(), b, 0, 0.7).value));
}

TEST_CASE("hex_optimize: a perturbed grid of unit cubes comes back close to the grid",
          "[hex_optimize]") {
  HexMesh m = overlay_grid(cube(0, 5), 5);
  const auto role = interior_free(m);
  const Points start = m.V;
  perturb(m, role, 0.45, 7);
  const auto r =
      optimize_hexes(m, role, nullptr, uniform_target(m, Mat3::Identity()), OptimizeOptions{});
  print("perturbed 5^3 grid", r);
  CHECK(r.inverted_before >= 3);
  CHECK(r.min_sj_before < 0);
  CHECK(r.inverted_after == 0);
  CHECK(r.still_inverted.empty());
  CHECK(r.min_sj_after > 0.9);
  CHECK(r.converged);
  double worst_move = 0;
  for (Index v = 0; v < m.vertices(); ++v) {
    if (role[size_t(v)] == VertexRole::fixed) CHECK(m.V.row(v) == start.row(v));
    worst_move = std::max(worst_move, (m.V.row(v) - start.row(v)).norm());
  }
  CHECK(worst_move < 0.1);
}

TEST_CASE("hex_optimize: the shape's own size when no target is given", "[hex_optimize]") {
  HexMesh m = overlay_grid(cube(0, 5), 5);
  const auto role = interior_free(m);
  perturb(m, role, 0.45, 7);
  const auto r = optimize_hexes(m, role, nullptr, {}, OptimizeOptions{});
  print("perturbed 5^3 grid, no target", r);
  CHECK(r.inverted_after == 0);
  CHECK(r.min_sj_after > 0.9);
}

TEST_CASE("hex_optimize: a flat target flattens a slab sliding on its base", "[hex_optimize]") {
  // The base slides on z = 0, everything else is free, so the edges can take any lengths.
  // (With both the base and the top on fixed planes the 5 layers would keep z edges of
  // length ≥ 1 whatever the target.)
  auto run = [](const Mat3& w) {
    HexMesh m = overlay_grid(cube(0, 5), 5);
    std::vector<VertexRole> role(size_t(m.vertices()), VertexRole::free);
    for (Index v = 0; v < m.vertices(); ++v)
      if (m.on_box[size_t(v)] & BoxFace::low_z) role[size_t(v)] = VertexRole::surface;
    const PlaneZ0 plane;
    const auto r = optimize_hexes(m, role, &plane, uniform_target(m, w), OptimizeOptions{});
    for (Index v = 0; v < m.vertices(); ++v)
      if (role[size_t(v)] == VertexRole::surface) CHECK(m.V(v, 2) == 0.0);
    const auto [x, z] = mean_x_and_z_edges(m);
    std::printf("[hex_optimize] slab target diag(1, 1, %.2f): z/x edge ratio %.4f\n", w(2, 2),
                z / x);
    print("slab", r);
    CHECK(r.inverted_after == 0);
    return z / x;
  };
  const double identity = run(Mat3::Identity());
  const double flat = run(Vec3(1, 1, 0.25).asDiagonal());
  CHECK(identity == Approx(1).margin(1e-9));
  CHECK(flat < 0.4);
  CHECK(flat > 0.2);
}

TEST_CASE("hex_optimize: a cube grid projected onto a sphere is untangled on the sphere",
          "[hex_optimize]") {
  std::vector<VertexRole> role;
  HexMesh m = sphere_grid(6, role);
  const Sphere sphere;
  const auto r = optimize_hexes(m, role, &sphere, {}, OptimizeOptions{});
  print("sphere 6^3", r);
  CHECK(r.inverted_before > 0);
  CHECK(r.inverted_after == 0);
  CHECK(r.min_sj_after > 0.25);  // measured 0.307 (0.197 before phase 3)
  CHECK(r.converged);
  for (Index v = 0; v < m.vertices(); ++v)
    if (role[size_t(v)] == VertexRole::surface) CHECK(std::abs(m.V.row(v).norm() - 1) < 1e-12);
}

TEST_CASE("hex_optimize: vertices on a feature line stay on it", "[hex_optimize]") {
  HexMesh m = overlay_grid(cube(0, 4), 4);
  auto role = interior_free(m);
  const std::uint8_t line = BoxFace::low_x | BoxFace::low_y;
  std::vector<Index> on_line;
  for (Index v = 0; v < m.vertices(); ++v)
    if ((m.on_box[size_t(v)] & line) == line && m.V(v, 2) > 0 && m.V(v, 2) < 4) {
      role[size_t(v)] = VertexRole::curve;
      m.V(v, 2) += v % 2 ? 0.3 : -0.3;
      on_line.push_back(v);
    }
  REQUIRE(on_line.size() == 3);
  perturb(m, role, 0.3, 11);
  const ZAxis axis;
  const auto r = optimize_hexes(m, role, &axis, {}, OptimizeOptions{});
  print("feature line 4^3", r);
  CHECK(r.inverted_after == 0);
  for (const Index v : on_line) {
    CHECK(std::abs(m.V(v, 0)) <= 1e-12);
    CHECK(std::abs(m.V(v, 1)) <= 1e-12);
    CHECK(std::abs(m.V(v, 2) - std::round(m.V(v, 2))) < 0.1);  // back near its grid spacing
  }
}

TEST_CASE("hex_optimize: 1 and 2 threads give bit-identical positions; the last polish",
          "[hex_optimize]") {
  auto run = [](int threads, OptimizeReport& r, OptimizeReport& polished, Points& optimised) {
    std::vector<VertexRole> role;
    HexMesh m = sphere_grid(12, role);
    perturb(m, role, 0.05, 3);
    const Sphere sphere;
    omp_set_num_threads(threads);
    r = optimize_hexes(m, role, &sphere, {}, OptimizeOptions{});
    optimised = m.V;
    polished = polish_worst_hexes(m, role, &sphere, OptimizeOptions{});
    return m;
  };
  const int threads = omp_get_max_threads();
  OptimizeReport r1, r2, p1, p2;
  Points one, two;
  const HexMesh polished_one = run(1, r1, p1, one);
  const HexMesh polished_two = run(2, r2, p2, two);
  omp_set_num_threads(threads);
  print("sphere 12^3, 1 thread", r1);
  print("sphere 12^3, 2 threads", r2);
  print("sphere 12^3, polished", p1);
  CHECK(r1.inverted_after == 0);
  CHECK(r1.min_sj_after > 0.2);  // measured 0.250
  CHECK(one == two);
  CHECK(r1.vertex_updates == r2.vertex_updates);
  CHECK(r1.vertex_moves == r2.vertex_moves);
  // The polish: the worst hexes here sit at the cube's corners, which the sphere bounds
  // (measured 0.2503 before and after); it must not lower them while it moves others, and
  // it keeps to the sphere and to the thread count's independence.
  CHECK(p1.min_sj_before == r1.min_sj_after);
  const std::vector<double> sj = min_scaled_jacobians(polished_one);
  CHECK(*std::min_element(sj.begin(), sj.end()) == p1.min_sj_after);
  CHECK(p1.min_sj_after >= p1.min_sj_before);
  CHECK(p1.vertex_moves > 0);
  CHECK(polished_one.V != one);
  for (Index v = 0; v < polished_one.vertices(); ++v)
    if (polished_one.on_box[size_t(v)] != 0)
      CHECK(std::abs(polished_one.V.row(v).norm() - 1) < 1e-12);
  CHECK(polished_one.V == polished_two.V);
}

TEST_CASE("hex_optimize: an inverted hex with all vertices fixed is reported", "[hex_optimize]") {
  HexMesh m = overlay_grid(cube(0, 1), 1);
  for (Index v = 0; v < 8; ++v) m.V(v, 2) = 1 - m.V(v, 2);  // mirrored: every corner −1
  const std::vector<VertexRole> role(8, VertexRole::fixed);
  const auto r = optimize_hexes(m, role, nullptr, {}, OptimizeOptions{});
  print("mirrored fixed hex", r);
  CHECK(r.inverted_before == 1);
  CHECK(r.inverted_after == 1);
  CHECK(r.still_inverted == std::vector<Index>{0});
  CHECK_FALSE(r.converged);
  CHECK(r.vertex_updates == 0);
  CHECK(std::isfinite(r.energy_after));
}

TEST_CASE("hex_optimize: where the strict rule stalls, the relaxed untangling goes on",
          "[hex_optimize]") {
  auto run = [](bool relaxed) {
    std::vector<VertexRole> role;
    HexMesh m = sphere_grid(12, role);
    perturb(m, role, 0.05, 3);
    const Sphere sphere;
    OptimizeOptions options;
    options.relaxed_untangling = relaxed;
    options.worst_iterations = 0;
    const auto r = optimize_hexes(m, role, &sphere, {}, options);
    print(relaxed ? "sphere 12^3, relaxed untangling" : "sphere 12^3, strict untangling", r);
    CHECK(r.still_inverted.size() == size_t(r.inverted_after));
    CHECK(r.converged == (r.inverted_after == 0));
    return r;
  };
  const auto strict = run(false);
  const auto relaxed = run(true);
  CHECK(strict.relaxed_iterations == 0);
  CHECK(strict.inverted_after > 0);  // measured 13
  CHECK(relaxed.relaxed_iterations > 0);
  CHECK(relaxed.inverted_after == 0);
}

TEST_CASE("hex_optimize: the relaxed untangling does not fold valid hexes away from the stall",
          "[hex_optimize]") {
  // A sphere grid whose layer under the surface is pulled up to 0.9 of the radius, perturbed,
  // with flat targets (a third as thick in z), beside a hex that can never be valid: the
  // strict rule leaves only that one inverted. Energy-only sweeps over the whole mesh, with
  // the large δ the hopeless hex sets, folded 4–7 valid hexes (wj-narrow: 24 became 2,364).
  for (const unsigned seed : {1u, 2u, 3u}) {
    Index inverted[2];
    for (const bool relaxed : {false, true}) {
      std::vector<VertexRole> role;
      HexMesh m = sphere_grid(10, role);
      for (Index v = 0; v < m.vertices(); ++v) {
        const Vec3 p = m.V.row(v).transpose();
        if (role[size_t(v)] == VertexRole::free && p.cwiseAbs().maxCoeff() > 0.8 - 1e-9)
          m.V.row(v) = (0.9 * p / p.norm()).transpose();
      }
      perturb(m, role, 0.03, seed);
      add_hopeless_hex(m, role);
      std::vector<Mat3> target = uniform_target(m, Vec3(0.2, 0.2, 0.06).asDiagonal());
      target.back() = Mat3::Identity();
      OptimizeOptions options;
      options.relaxed_untangling = relaxed;
      options.worst_iterations = 0;
      const Sphere sphere;
      const auto r = optimize_hexes(m, role, &sphere, target, options);
      print(relaxed ? "thin layer and a hopeless hex, relaxed" : "the same, strict", r);
      inverted[relaxed] = r.inverted_after;
      CHECK(r.still_inverted.back() == m.hexes() - 1);
    }
    CHECK(inverted[0] == 1);
    CHECK(inverted[1] == 1);
  }
}

TEST_CASE("hex_optimize: options and inputs are checked", "[hex_optimize]") {
  HexMesh m = overlay_grid(cube(0, 1), 1);
  OptimizeOptions bad_options;
  bad_options.tolerance = -1;
  CHECK_THROWS_AS(bad_options.validate(), BadOption);
  std::vector<VertexRole> role(8, VertexRole::surface);
  CHECK_THROWS_AS(optimize_hexes(m, role, nullptr, {}, OptimizeOptions{}), BadOption);
  role.assign(8, VertexRole::free);
  CHECK_THROWS_AS(optimize_hexes(m, role, nullptr, {Mat3::Zero()}, OptimizeOptions{}), BadInput);
  HexMesh empty;
  CHECK(optimize_hexes(empty, {}, nullptr, {}, OptimizeOptions{}).converged);
}

TEST_CASE("hex_optimize: benchmark — a 24³ grid projected onto a sphere", "[.bench]") {
  for (const int threads : {1, 2}) {
    std::vector<VertexRole> role;
    HexMesh m = sphere_grid(24, role);
    const Sphere sphere;
    const int saved = omp_get_max_threads();
    omp_set_num_threads(threads);
    const auto r = optimize_hexes(m, role, &sphere, {}, OptimizeOptions{});
    omp_set_num_threads(saved);
    print(threads == 1 ? "sphere 24^3, 1 thread" : "sphere 24^3, 2 threads", r);
  }
}
