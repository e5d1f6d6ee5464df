#include <omp.h>

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <map>
#include <numbers>
#include <random>
#include <vector>

#include "core/error.hpp"
#include "core/stopwatch.hpp"
#include "curvature/estimate_curvatures.hpp"
#include "shapes/shapes.hpp"

using namespace octometric;
using curvature::estimate_curvatures;
using curvature::VertexCurvature;

namespace {

// Nearest-rank percentile, q in [0, 1].
double percentile(std::vector<double> x, double q) {
  if (x.empty()) return 0;
  std::sort(x.begin(), x.end());
  const auto i = std::size_t(std::ceil(q * double(x.size()))) - (q > 0 ? 1 : 0);
  return x[std::min(i, x.size() - 1)];
}
double median(const std::vector<double>& x) {
  return percentile(x, 0.5);
}
double fraction_below(const std::vector<double>& x, double limit) {
  return double(std::count_if(x.begin(), x.end(), [&](double e) { return e < limit; })) /
         double(x.size());
}

Vec3 row(const Points& p, Index v) {
  return p.row(v).transpose();
}

// Uniform in [0, 1) from the raw 32-bit output: portable, unlike uniform_real_distribution.
double uniform01(std::mt19937& rng) {
  return double(rng()) * 0x1p-32;
}

// Mean length of the edges at each vertex.
std::vector<double> local_edge_length(const surface::TriangleMesh& m) {
  std::vector<double> sum(std::size_t(m.num_vertices()), 0.0), count(sum.size(), 0.0);
  for (Index f = 0; f < m.num_triangles(); ++f)
    for (int c = 0; c < 3; ++c) {
      const Index a = m.F(f, c), b = m.F(f, (c + 1) % 3);
      const double l = (m.vertex(a) - m.vertex(b)).norm();
      sum[std::size_t(a)] += l;
      sum[std::size_t(b)] += l;
      count[std::size_t(a)] += 1;
      count[std::size_t(b)] += 1;
    }
  for (std::size_t v = 0; v < sum.size(); ++v) sum[v] /= std::max(count[v], 1.0);
  return sum;
}

// Unit sphere with each vertex moved in its tangent plane by up to `amount` of the local
// edge length, in a uniformly random direction, then projected back onto the sphere.
surface::TriangleMesh jittered_sphere(int subdivisions, double amount, unsigned seed) {
  auto m = shapes::icosphere(1.0, subdivisions);
  const auto h = local_edge_length(m);
  std::mt19937 rng(seed);
  for (Index v = 0; v < m.num_vertices(); ++v) {
    const Vec3 n = m.vertex(v).normalized();
    const Vec3 a = n.unitOrthogonal(), b = n.cross(a);
    const double angle = 2 * std::numbers::pi * uniform01(rng);
    const double radius = amount * h[std::size_t(v)] * std::sqrt(uniform01(rng));
    const Vec3 p = n + radius * (std::cos(angle) * a + std::sin(angle) * b);
    m.V.row(v) = p.normalized().transpose();
  }
  return m;
}

// Relative errors of k1 and k2 against 1/r on a sphere of radius r.
void sphere_errors(const VertexCurvature& c, double r, std::vector<double>& e1,
                   std::vector<double>& e2) {
  e1.clear();
  e2.clear();
  for (Index v = 0; v < Index(c.k1.size()); ++v) {
    e1.push_back(std::abs(c.k1[v] * r - 1));
    e2.push_back(std::abs(c.k2[v] * r - 1));
  }
}

// Every referenced vertex: unit normal, unit t1 ⟂ t2 ⟂ n, t2 = n × t1, |k1| >= |k2|;
// every unreferenced vertex: all zero.
void check_invariants(const surface::TriangleMesh& m, const VertexCurvature& c) {
  REQUIRE(c.normal.rows() == m.num_vertices());
  REQUIRE(c.t1.rows() == m.num_vertices());
  REQUIRE(c.t2.rows() == m.num_vertices());
  REQUIRE(c.k1.size() == m.num_vertices());
  REQUIRE(c.k2.size() == m.num_vertices());
  std::vector<char> used(std::size_t(m.num_vertices()), 0);
  for (Index f = 0; f < m.num_triangles(); ++f)
    for (int k = 0; k < 3; ++k) used[std::size_t(m.F(f, k))] = 1;
  double worst = 0;
  Index bad_order = 0, unused_nonzero = 0;
  for (Index v = 0; v < m.num_vertices(); ++v) {
    const Vec3 n = row(c.normal, v), t1 = row(c.t1, v), t2 = row(c.t2, v);
    if (!used[std::size_t(v)]) {
      if (n.norm() != 0 || t1.norm() != 0 || t2.norm() != 0 || c.k1[v] != 0 || c.k2[v] != 0)
        ++unused_nonzero;
      continue;
    }
    for (double e : {std::abs(n.norm() - 1), std::abs(t1.norm() - 1), std::abs(t2.norm() - 1),
                     std::abs(n.dot(t1)), std::abs(n.dot(t2)), std::abs(t1.dot(t2)),
                     (n.cross(t1) - t2).norm()})
      worst = std::max(worst, e);
    if (std::abs(c.k1[v]) < std::abs(c.k2[v])) ++bad_order;
    if (!std::isfinite(c.k1[v]) || !std::isfinite(c.k2[v])) ++bad_order;
  }
  CAPTURE(worst, bad_order, unused_nonzero);
  CHECK(worst < 1e-12);
  CHECK(bad_order == 0);
  CHECK(unused_nonzero == 0);
}

// Curvatures of m with `rings` smoothing rings, after checking their invariants.
VertexCurvature checked_curvatures(const surface::TriangleMesh& m, int rings) {
  curvature::Options options;
  options.smoothing_rings = rings;
  auto c = estimate_curvatures(m, options);
  check_invariants(m, c);
  return c;
}

// Vertex v of a torus about the z axis with tube centre radius R: its angle phi around the
// tube, the unit tangent to the tube's circle there, and k1/k2 assigned by direction
// (whichever of t1, t2 follows the tube's circle is across, with its direction t_across).
struct TubeSample {
  double phi;
  Vec3 around_tube;
  double across, along;
  Vec3 t_across;
};
TubeSample on_tube(const surface::TriangleMesh& m, const VertexCurvature& c, Index v, double R) {
  const Vec3 p = m.vertex(v);
  const double rho = std::hypot(p.x(), p.y());
  const double theta = std::atan2(p.y(), p.x()), phi = std::atan2(p.z(), rho - R);
  const Vec3 around_tube(-std::sin(phi) * std::cos(theta), -std::sin(phi) * std::sin(theta),
                         std::cos(phi));
  const bool t1_across =
      std::abs(row(c.t1, v).dot(around_tube)) >= std::abs(row(c.t2, v).dot(around_tube));
  return {phi, around_tube, t1_across ? c.k1[v] : c.k2[v], t1_across ? c.k2[v] : c.k1[v],
          t1_across ? row(c.t1, v) : row(c.t2, v)};
}

// The triangles of an n x n grid of quads on the (n + 1)² vertices numbered i (n + 1) + j,
// each quad split along alternating diagonals.
Triangles grid_triangles(int n) {
  Triangles F(2 * n * n, 3);
  auto id = [&](int i, int j) { return Index(i * (n + 1) + j); };
  Index f = 0;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      if ((i + j) % 2 == 0) {
        F.row(f++) << id(i, j), id(i + 1, j), id(i + 1, j + 1);
        F.row(f++) << id(i, j), id(i + 1, j + 1), id(i, j + 1);
      } else {
        F.row(f++) << id(i, j), id(i + 1, j), id(i, j + 1);
        F.row(f++) << id(i + 1, j), id(i + 1, j + 1), id(i, j + 1);
      }
    }
  return F;
}

// n x n grid of quads on origin + [0,1] u + [0,1] v, own vertices, normal along u x v.
surface::TriangleMesh grid(const Vec3& origin, const Vec3& u, const Vec3& v, int n) {
  surface::TriangleMesh m;
  m.V.resize((n + 1) * (n + 1), 3);
  auto id = [&](int i, int j) { return Index(i * (n + 1) + j); };
  for (int i = 0; i <= n; ++i)
    for (int j = 0; j <= n; ++j)
      m.V.row(id(i, j)) = (origin + u * (double(i) / n) + v * (double(j) / n)).transpose();
  m.F = grid_triangles(n);
  return m;
}

// Box [lo, hi] as 6 unwelded n x n grids: the box split into its flat patches.
surface::TriangleMesh split_box(const Vec3& lo, const Vec3& hi, int n) {
  surface::TriangleMesh m;
  const Vec3 d = hi - lo;
  for (int a = 0; a < 3; ++a) {
    const int ib = (a + 1) % 3, ic = (a + 2) % 3;
    Vec3 eb = Vec3::Zero(), ec = Vec3::Zero();
    eb[ib] = d[ib];
    ec[ic] = d[ic];
    Vec3 o_hi = lo;
    o_hi[a] = hi[a];
    m = shapes::concatenate(m, grid(o_hi, eb, ec, n));
    m = shapes::concatenate(m, grid(lo, ec, eb, n));
  }
  return m;
}

// Cap z > height of the unit icosphere; the other vertices stay, unreferenced.
surface::TriangleMesh sphere_cap(int subdivisions, double height) {
  const auto sphere = shapes::icosphere(1.0, subdivisions);
  surface::TriangleMesh cap;
  cap.V = sphere.V;
  std::vector<Index> kept;
  for (Index f = 0; f < sphere.num_triangles(); ++f)
    if ((sphere.corner(f, 0) + sphere.corner(f, 1) + sphere.corner(f, 2)).z() > 3 * height)
      kept.push_back(f);
  cap.F.resize(Index(kept.size()), 3);
  for (std::size_t i = 0; i < kept.size(); ++i) cap.F.row(Index(i)) = sphere.F.row(kept[i]);
  return cap;
}

// Distance in edges to the nearest vertex on an open edge; -1 for unreferenced vertices.
std::vector<int> rings_from_boundary(const surface::TriangleMesh& m) {
  std::map<std::pair<Index, Index>, int> uses;
  for (Index f = 0; f < m.num_triangles(); ++f)
    for (int c = 0; c < 3; ++c) ++uses[std::minmax(m.F(f, c), m.F(f, (c + 1) % 3))];
  std::vector<std::vector<Index>> adjacent(std::size_t(m.num_vertices()));
  std::vector<int> ring(adjacent.size(), -1);
  std::vector<Index> queue;
  for (const auto& [e, n] : uses) {
    adjacent[std::size_t(e.first)].push_back(e.second);
    adjacent[std::size_t(e.second)].push_back(e.first);
    if (n == 1)
      for (Index v : {e.first, e.second})
        if (ring[std::size_t(v)] != 0) {
          ring[std::size_t(v)] = 0;
          queue.push_back(v);
        }
  }
  for (std::size_t i = 0; i < queue.size(); ++i)
    for (Index w : adjacent[std::size_t(queue[i])])
      if (ring[std::size_t(w)] < 0) {
        ring[std::size_t(w)] = ring[std::size_t(queue[i])] + 1;
        queue.push_back(w);
      }
  for (std::size_t v = 0; v < ring.size(); ++v)  // closed components without boundary
    if (ring[v] < 0 && !adjacent[v].empty()) ring[v] = 1 << 20;
  return ring;
}

// Saddle z = f(x, y) = x²/2 + xy/5 - 3y²/10 + x³/10 over [-1, 1]², normal up.
double saddle(double x, double y) {
  return 0.5 * x * x + 0.2 * x * y - 0.3 * y * y + 0.1 * x * x * x;
}

// Principal curvatures (max, min) of the saddle at (x, y); positive where the surface
// bends away from its upward normal, as for an outward sphere.
void saddle_curvatures(double x, double y, double& k_max, double& k_min) {
  const double fx = x + 0.2 * y + 0.3 * x * x, fy = 0.2 * x - 0.6 * y;
  const double fxx = 1 + 0.6 * x, fxy = 0.2, fyy = -0.6;
  const double w = std::sqrt(1 + fx * fx + fy * fy);
  Eigen::Matrix2d first, second;
  first << 1 + fx * fx, fx * fy, fx * fy, 1 + fy * fy;
  second << fxx / w, fxy / w, fxy / w, fyy / w;
  // Eigenvalues of -I⁻¹ II, via the symmetric form L⁻¹ (-II) L⁻ᵀ with I = L Lᵀ.
  const Eigen::Matrix2d l = first.llt().matrixL();
  const Eigen::Matrix2d s = -(l.inverse() * second * l.inverse().transpose());
  const Eigen::Vector2d k = Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(s).eigenvalues();
  k_min = k[0];
  k_max = k[1];
}

// The saddle on an n x n grid of quads, inner vertices moved by up to `jitter` of the
// grid step along x and y (heights stay exact).
surface::TriangleMesh graph_patch(int n, double jitter, unsigned seed) {
  surface::TriangleMesh m;
  m.V.resize((n + 1) * (n + 1), 3);
  std::mt19937 rng(seed);
  const double step = 2.0 / n;
  auto id = [&](int i, int j) { return Index(i * (n + 1) + j); };
  for (int i = 0; i <= n; ++i)
    for (int j = 0; j <= n; ++j) {
      double x = -1 + step * i, y = -1 + step * j;
      const double dx = 2 * uniform01(rng) - 1, dy = 2 * uniform01(rng) - 1;
      if (i > 0 && i < n) x += jitter * step * dx;
      if (j > 0 && j < n) y += jitter * step * dy;
      m.V.row(id(i, j)) << x, y, saddle(x, y);
    }
  m.F = grid_triangles(n);
  return m;
}

bool bit_identical(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return a.rows() == b.rows() && a.cols() == b.cols() &&
         std::memcmp(a.data(), b.data(), sizeof(double) * std::size_t(a.size())) == 0;
}

}  // namespace

TEST_CASE("sphere: k1 = k2 = 1/r with outward normals") {
  const auto m = shapes::icosphere(1.0, 5);
  REQUIRE(m.num_triangles() == 20480);
  const auto c = estimate_curvatures(m);
  check_invariants(m, c);
  std::vector<double> e1, e2, normal_error;
  sphere_errors(c, 1.0, e1, e2);
  for (Index v = 0; v < m.num_vertices(); ++v)
    normal_error.push_back((row(c.normal, v) - m.vertex(v).normalized()).norm());
  const double k1_median = median(e1), k1_p95 = percentile(e1, 0.95);
  const double k2_median = median(e2), k2_p95 = percentile(e2, 0.95);
  const double normal_max = percentile(normal_error, 1.0);
  CAPTURE(k1_median, k1_p95, percentile(e1, 1.0), k2_median, k2_p95, percentile(e2, 1.0),
          normal_max);
  CHECK(k1_median < 0.02);
  CHECK(k2_median < 0.02);
  CHECK(k1_p95 < 0.05);
  CHECK(k2_p95 < 0.05);
  CHECK(normal_max < 1e-3);
  WARN("sphere relative error: k1 median " << k1_median << " p95 " << k1_p95 << ", k2 median "
                                           << k2_median << " p95 " << k2_p95);
}

TEST_CASE("sphere: curvature scales as 1/r, flips sign with orientation") {
  auto m = shapes::icosphere(2.5, 4, Vec3(1, -2, 3));
  const auto c = estimate_curvatures(m);
  std::vector<double> e1, e2;
  sphere_errors(c, 2.5, e1, e2);
  CAPTURE(median(e1), median(e2));
  CHECK(median(e1) < 0.02);
  CHECK(median(e2) < 0.02);

  m.F.col(1).swap(m.F.col(2));  // inward orientation
  const auto inward = estimate_curvatures(m);
  sphere_errors(inward, -2.5, e1, e2);
  CAPTURE(median(e1), median(e2));
  CHECK(median(e1) < 0.02);
  CHECK(median(e2) < 0.02);
  const Vec3 outward = (m.vertex(0) - Vec3(1, -2, 3)).normalized();
  CHECK(row(inward.normal, 0).dot(outward) < -0.999);
}

TEST_CASE("jittered sphere: median error below 5%") {
  // Max's normal weights are exact for vertices on a sphere, however irregular, so the
  // error here is tiny; the jittered torus below is the discriminating irregular case.
  const auto m = jittered_sphere(5, 0.3, 20240601u);
  for (int rings : {0, 2}) {
    const auto c = checked_curvatures(m, rings);
    std::vector<double> e1, e2;
    sphere_errors(c, 1.0, e1, e2);
    const double k1_median = median(e1), k1_p95 = percentile(e1, 0.95);
    const double k2_median = median(e2), k2_p95 = percentile(e2, 0.95);
    CAPTURE(rings, k1_median, k1_p95, k2_median, k2_p95);
    CHECK(k1_median < 0.05);
    CHECK(k2_median < 0.05);
    CHECK(k1_p95 < 0.05);
    CHECK(k2_p95 < 0.05);
    WARN("jittered sphere (" << rings << " rings): k1 median " << k1_median << " p95 " << k1_p95
                             << ", k2 median " << k2_median << " p95 " << k2_p95);
  }
}

TEST_CASE("cylinder: k1 = 1/r around, k2 = 0 along, t2 along the axis") {
  const auto m = shapes::cylinder(1.0, 10.0, 128, 200);
  const Vec3 axis(0, 0, 1);
  for (int rings : {0, 2}) {
    const auto c = checked_curvatures(m, rings);
    std::vector<double> e1, k2, align;
    for (Index v = 0; v < m.num_vertices(); ++v) {
      const Vec3 p = m.vertex(v);
      if (p.z() < 1 || p.z() > 9) continue;
      e1.push_back(std::abs(c.k1[v] - 1));
      k2.push_back(std::abs(c.k2[v]));
      align.push_back(1 - std::abs(row(c.t2, v).dot(axis)));
    }
    REQUIRE(e1.size() == 128 * 161);
    const double k1_median = median(e1), k1_p95 = percentile(e1, 0.95),
                 k1_max = percentile(e1, 1.0);
    const double k2_median = median(k2), k2_p95 = percentile(k2, 0.95),
                 k2_max = percentile(k2, 1.0);
    const double aligned = fraction_below(align, 0.01), align_max = percentile(align, 1.0);
    CAPTURE(rings, k1_median, k1_p95, k1_max, k2_median, k2_p95, k2_max, aligned, align_max);
    CHECK(k1_max < 0.03);
    CHECK(k2_max < 0.03);
    CHECK(aligned >= 0.95);
    WARN("cylinder (" << rings << " rings): |k1 - 1| median " << k1_median << " p95 " << k1_p95
                      << " max " << k1_max << ", |k2| median " << k2_median << " p95 " << k2_p95
                      << " max " << k2_max << ", fraction |t2.axis| > 0.99: " << aligned);
  }
}

TEST_CASE("torus: 1/r across the tube, cos(phi) / (R + r cos(phi)) along it") {
  const double R = 3, r = 1;
  const auto m = shapes::torus(R, r, 400, 130);
  for (int rings : {0, 2}) {
    const auto c = checked_curvatures(m, rings);
    std::vector<double> across_error, along_error, misaligned;
    for (Index v = 0; v < m.num_vertices(); ++v) {
      const auto t = on_tube(m, c, v, R);
      const double along_true = std::cos(t.phi) / (R + r * std::cos(t.phi));
      misaligned.push_back(1 - std::abs(t.t_across.dot(t.around_tube)));
      across_error.push_back(std::abs(t.across * r - 1));
      if (std::abs(along_true) > 0.05) along_error.push_back(std::abs(t.along / along_true - 1));
    }
    const double across_median = median(across_error), across_p95 = percentile(across_error, 0.95),
                 across_max = percentile(across_error, 1.0);
    const double along_median = median(along_error), along_p95 = percentile(along_error, 0.95),
                 along_max = percentile(along_error, 1.0);
    const double misaligned_max = percentile(misaligned, 1.0);
    CAPTURE(rings, across_median, across_p95, across_max, along_median, along_p95, along_max,
            misaligned_max, along_error.size());
    CHECK(across_max < 0.05);
    CHECK(along_max < 0.10);
    CHECK(misaligned_max < 0.01);
    WARN("torus (" << rings << " rings): across median " << across_median << " p95 " << across_p95
                   << " max " << across_max << "; along median " << along_median << " p95 "
                   << along_p95 << " max " << along_max);
  }
}

TEST_CASE("jittered torus: irregular mesh, smoothing reduces the error") {
  const double R = 3, r = 1;
  auto m = shapes::torus(R, r, 400, 130);
  const auto h = local_edge_length(m);
  std::mt19937 rng(12345u);
  auto on_torus = [&](const Vec3& p) {
    const Vec3 centre = R * Vec3(p.x(), p.y(), 0).normalized();
    return Vec3(centre + r * (p - centre).normalized());
  };
  for (Index v = 0; v < m.num_vertices(); ++v) {
    const Vec3 p = m.vertex(v);
    const Vec3 n = (p - R * Vec3(p.x(), p.y(), 0).normalized()).normalized();
    const Vec3 a = n.unitOrthogonal(), b = n.cross(a);
    const double angle = 2 * std::numbers::pi * uniform01(rng);
    const double radius = 0.3 * h[std::size_t(v)] * std::sqrt(uniform01(rng));
    m.V.row(v) = on_torus(p + radius * (std::cos(angle) * a + std::sin(angle) * b)).transpose();
  }
  double previous_median = 1e9, previous_p95 = 1e9;
  for (int rings : {0, 1, 2}) {
    const auto c = checked_curvatures(m, rings);
    std::vector<double> error;  // |κ - truth| · r, both directions
    for (Index v = 0; v < m.num_vertices(); ++v) {
      const auto t = on_tube(m, c, v, R);
      error.push_back(std::max(std::abs(t.across - 1 / r),
                               std::abs(t.along - std::cos(t.phi) / (R + r * std::cos(t.phi)))) *
                      r);
    }
    const double error_median = median(error), error_p95 = percentile(error, 0.95);
    CAPTURE(rings, error_median, error_p95);
    CHECK(error_median < 0.05);
    CHECK(error_p95 < 0.15);
    CHECK(error_median < previous_median);
    CHECK(error_p95 < previous_p95);
    previous_median = error_median;
    previous_p95 = error_p95;
    WARN("jittered torus (" << rings << " rings): |dk| r median " << error_median << " p95 "
                            << error_p95);
  }
}

TEST_CASE("box split into 6 flat patches: zero curvature everywhere, boundaries included") {
  const auto m = split_box(Vec3(-1, 0, 2), Vec3(2, 1, 3.5), 12);
  REQUIRE(m.num_vertices() == 6 * 13 * 13);
  for (int rings : {0, 3}) {
    const auto c = checked_curvatures(m, rings);
    double k_max = 0, normal_error = 0;
    for (Index f = 0; f < m.num_triangles(); ++f) {
      const Vec3 nf =
          (m.corner(f, 1) - m.corner(f, 0)).cross(m.corner(f, 2) - m.corner(f, 0)).normalized();
      for (int k = 0; k < 3; ++k)
        normal_error = std::max(normal_error, (row(c.normal, m.F(f, k)) - nf).norm());
    }
    for (Index v = 0; v < m.num_vertices(); ++v)
      k_max = std::max({k_max, std::abs(c.k1[v]), std::abs(c.k2[v])});
    CAPTURE(rings, k_max, normal_error);
    CHECK(k_max < 1e-6);
    CHECK(normal_error < 1e-12);
  }
}

TEST_CASE("open patch: spherical cap, boundary vertices as accurate as interior ones") {
  const auto cap = sphere_cap(5, 0.3);
  const auto c = estimate_curvatures(cap);
  check_invariants(cap, c);
  const auto ring = rings_from_boundary(cap);
  for (int r = 0; r <= 2; ++r) {
    std::vector<double> error, normal_error;
    for (Index v = 0; v < cap.num_vertices(); ++v)
      if (ring[std::size_t(v)] == r) {
        error.push_back(std::max(std::abs(c.k1[v] - 1), std::abs(c.k2[v] - 1)));
        normal_error.push_back((row(c.normal, v) - cap.vertex(v)).norm());
      }
    REQUIRE(error.size() > 50);
    const double error_median = median(error), error_p95 = percentile(error, 0.95);
    const double normal_max = percentile(normal_error, 1.0);
    CAPTURE(r, error.size(), error_median, error_p95, normal_max);
    CHECK(error_median < 0.01);
    CHECK(error_p95 < 0.02);
    CHECK(normal_max < 1e-3);
    WARN("spherical cap, ring " << r << " from the boundary: median " << error_median << " p95 "
                                << error_p95);
  }
  // Vertices of the sphere outside the cap are referenced by no triangle: all zero.
  Index unused_nonzero = 0;
  for (Index v = 0; v < cap.num_vertices(); ++v)
    if (ring[std::size_t(v)] < 0 && (c.k1[v] != 0 || c.k2[v] != 0 || row(c.normal, v).norm() != 0 ||
                                     row(c.t1, v).norm() != 0 || row(c.t2, v).norm() != 0))
      ++unused_nonzero;
  CHECK(unused_nonzero == 0);
}

TEST_CASE("open patch: saddle z = f(x, y), boundary error converges with the mesh size") {
  double previous = 1e9;
  for (int n : {20, 40, 80}) {
    const auto m = graph_patch(n, 0.0, 1u);
    const auto c = estimate_curvatures(m);
    check_invariants(m, c);
    const auto ring = rings_from_boundary(m);
    std::vector<double> boundary_error, interior_error;
    for (Index v = 0; v < m.num_vertices(); ++v) {
      double k_max, k_min;
      saddle_curvatures(m.V(v, 0), m.V(v, 1), k_max, k_min);
      const double e = std::max(std::abs(std::max(c.k1[v], c.k2[v]) - k_max),
                                std::abs(std::min(c.k1[v], c.k2[v]) - k_min));
      (ring[std::size_t(v)] == 0 ? boundary_error : interior_error).push_back(e);
    }
    const double boundary_median = median(boundary_error),
                 boundary_p95 = percentile(boundary_error, 0.95);
    const double interior_median = median(interior_error),
                 interior_p95 = percentile(interior_error, 0.95);
    CAPTURE(n, boundary_median, boundary_p95, interior_median, interior_p95);
    CHECK(boundary_median < 1.0 / n);
    CHECK(boundary_p95 < 2.0 / n);
    CHECK(interior_p95 < 0.4 / n);
    CHECK(boundary_p95 < previous);
    previous = boundary_p95;
    WARN("saddle " << n << "x" << n << ": boundary |dk| median " << boundary_median << " p95 "
                   << boundary_p95 << ", interior median " << interior_median << " p95 "
                   << interior_p95);
  }
  // Irregular version: no convergence claim, only sensible one-sided values.
  const auto m = graph_patch(40, 0.3, 2u);
  const auto c = estimate_curvatures(m);
  check_invariants(m, c);
  const auto ring = rings_from_boundary(m);
  std::vector<double> boundary_error;
  for (Index v = 0; v < m.num_vertices(); ++v) {
    if (ring[std::size_t(v)] != 0) continue;
    double k_max, k_min;
    saddle_curvatures(m.V(v, 0), m.V(v, 1), k_max, k_min);
    boundary_error.push_back(std::max(std::abs(std::max(c.k1[v], c.k2[v]) - k_max),
                                      std::abs(std::min(c.k1[v], c.k2[v]) - k_min)));
  }
  const double jittered_median = median(boundary_error),
               jittered_p95 = percentile(boundary_error, 0.95);
  CAPTURE(jittered_median, jittered_p95);
  CHECK(jittered_median < 0.06);
  CHECK(jittered_p95 < 0.15);
}

TEST_CASE("open patch: cylinder wall without its caps, rims exact") {
  const auto full = shapes::cylinder(1.0, 10.0, 128, 200);
  surface::TriangleMesh wall;
  wall.V = full.V;
  std::vector<Index> kept;
  for (Index f = 0; f < full.num_triangles(); ++f) {
    const Vec3 n =
        (full.corner(f, 1) - full.corner(f, 0)).cross(full.corner(f, 2) - full.corner(f, 0));
    if (std::abs(n.normalized().z()) < 1e-9) kept.push_back(f);
  }
  wall.F.resize(Index(kept.size()), 3);
  for (std::size_t i = 0; i < kept.size(); ++i) wall.F.row(Index(i)) = full.F.row(kept[i]);
  const auto c = estimate_curvatures(wall);
  const auto ring = rings_from_boundary(wall);
  double k1_error = 0, k2_max = 0, t2_axis_min = 1;
  Index rim = 0;
  for (Index v = 0; v < wall.num_vertices(); ++v)
    if (ring[std::size_t(v)] == 0) {
      ++rim;
      k1_error = std::max(k1_error, std::abs(c.k1[v] - 1));
      k2_max = std::max(k2_max, std::abs(c.k2[v]));
      t2_axis_min = std::min(t2_axis_min, std::abs(c.t2(v, 2)));
    }
  CAPTURE(rim, k1_error, k2_max, t2_axis_min);
  CHECK(rim == 256);
  CHECK(k1_error < 1e-6);
  CHECK(k2_max < 1e-6);
  CHECK(t2_axis_min > 0.999);
}

TEST_CASE("results are bit-identical for 1 and 2 threads") {
  // Closed irregular mesh and open irregular patch (boundary refinement), with smoothing.
  const auto m = shapes::concatenate(jittered_sphere(4, 0.3, 7u), graph_patch(40, 0.3, 3u));
  for (int rings : {0, 2}) {
    curvature::Options options;
    options.smoothing_rings = rings;
    const int saved = omp_get_max_threads();
    omp_set_num_threads(1);
    const auto a = estimate_curvatures(m, options);
    omp_set_num_threads(2);
    const auto b = estimate_curvatures(m, options);
    omp_set_num_threads(saved);
    CAPTURE(rings);
    CHECK(bit_identical(a.normal, b.normal));
    CHECK(bit_identical(a.k1, b.k1));
    CHECK(bit_identical(a.k2, b.k2));
    CHECK(bit_identical(a.t1, b.t1));
    CHECK(bit_identical(a.t2, b.t2));
  }
}

TEST_CASE("degenerate input: empty mesh, isolated vertices, zero-area faces, bad options") {
  surface::TriangleMesh empty;
  const auto e = estimate_curvatures(empty);
  CHECK(e.normal.rows() == 0);
  CHECK(e.k1.size() == 0);

  surface::TriangleMesh m;
  m.V.resize(5, 3);
  m.V << 0, 0, 0, 1, 0, 0, 0, 1, 0, 7, 7, 7, 2, 0, 0;
  m.F.resize(2, 3);
  m.F << 0, 1, 2, 0, 1, 4;  // the second face has zero area
  const auto c = estimate_curvatures(m);
  for (Index v : {0, 1, 2}) {
    CHECK(row(c.normal, v).isApprox(Vec3(0, 0, 1)));
    CHECK(c.k1[v] == 0);
    CHECK(c.k2[v] == 0);
  }
  CHECK(row(c.normal, 3).norm() == 0);  // isolated: everything zero
  CHECK(c.k1[3] == 0);
  CHECK(row(c.t1, 3).norm() == 0);
  CHECK(row(c.normal, 4).norm() == 0);  // only in a zero-area face
  CHECK(std::isfinite(c.k1[4]));

  curvature::Options bad;
  bad.smoothing_rings = -1;
  CHECK_THROWS_AS(estimate_curvatures(m, bad), BadOption);
}

TEST_CASE("timing on a 1M-triangle torus and a 1M-triangle split box", "[.][bench]") {
  const auto torus = shapes::torus(3, 1, 1000, 500);
  const auto box = split_box(Vec3(0, 0, 0), Vec3(1, 1, 1), 289);
  for (const auto* mesh : {&torus, &box})
    for (int rings : {0, 1}) {
      const auto& m = *mesh;
      curvature::Options options;
      options.smoothing_rings = rings;
      Stopwatch clock;
      const auto c = estimate_curvatures(m, options);
      WARN(m.num_triangles() << " triangles, " << rings << " smoothing rings, "
                             << omp_get_max_threads() << " threads: " << clock.seconds() << " s");
      CHECK(c.k1.size() == m.num_vertices());
    }
}
