#include <array>
#include <catch2/catch.hpp>
#include <cmath>
#include <vector>

#include "random_points.hpp"
#include "spatial/triangle_box_overlap.hpp"

using namespace octometric;
using octometric::spatial::triangle_box_overlap;
using testing::Random;

namespace {

Box3 make_box(const Vec3& lo, const Vec3& hi) {
  Box3 b;
  b.min = lo;
  b.max = hi;
  return b;
}

// Independent reference: clip the triangle (as a polygon, degenerate ones included) by
// the six half-spaces of the box (Sutherland–Hodgman); they overlap iff something is left.
// Exact on touching configurations only up to rounding, so used on random inputs only.
bool clipping_overlap(const Vec3& a, const Vec3& b, const Vec3& c, const Box3& box) {
  std::vector<Vec3> poly = {a, b, c};
  for (int k = 0; k < 3 && !poly.empty(); ++k) {
    for (int side = 0; side < 2 && !poly.empty(); ++side) {
      // inside: x_k >= min_k (side 0) or x_k <= max_k (side 1)
      auto dist = [&](const Vec3& p) { return side == 0 ? p[k] - box.min[k] : box.max[k] - p[k]; };
      std::vector<Vec3> out;
      for (size_t i = 0; i < poly.size(); ++i) {
        const Vec3& p = poly[i];
        const Vec3& q = poly[(i + 1) % poly.size()];
        const double dp = dist(p), dq = dist(q);
        if (dp >= 0) out.push_back(p);
        if ((dp >= 0) != (dq >= 0)) out.push_back(p + (q - p) * (dp / (dp - dq)));
      }
      poly.swap(out);
    }
  }
  return !poly.empty();
}

}  // namespace

TEST_CASE("triangle_box_overlap: triangle in a face plane touches, 1e-12 outside does not") {
  // Non-dyadic box so that centre/half-size rounding would show.
  const Box3 box = make_box(Vec3(0.1, -0.3, 0.7), Vec3(0.7, 0.9, 1.3));
  const Vec3 c = box.center(), e = box.extent();
  for (int k = 0; k < 3; ++k) {
    const int i = (k + 1) % 3, j = (k + 2) % 3;
    for (int side = 0; side < 2; ++side) {
      const double plane = side ? box.max[k] : box.min[k];
      const double outward = side ? 1.0 : -1.0;
      // A triangle in the face plane covering part of the face, and one wider than it.
      for (double spread : {0.3, 2.0}) {
        Vec3 a = c, b = c, d = c;
        a[k] = b[k] = d[k] = plane;
        a[i] -= spread * e[i];
        b[i] += spread * e[i];
        d[j] += spread * e[j];
        CHECK(triangle_box_overlap(a, b, d, box));
        const double gap = 1e-12 * e.maxCoeff();
        Vec3 a2 = a, b2 = b, d2 = d;
        a2[k] += outward * gap;
        b2[k] += outward * gap;
        d2[k] += outward * gap;
        CHECK_FALSE(triangle_box_overlap(a2, b2, d2, box));
        // and 1e-12 inside it overlaps
        a2[k] = b2[k] = d2[k] = plane - outward * gap;
        CHECK(triangle_box_overlap(a2, b2, d2, box));
      }
      // A tilted triangle touching the face plane with one vertex only.
      Vec3 a = c, b = c, d = c;
      a[k] = plane;
      b[k] = d[k] = plane + outward * 0.5 * e[k];
      b[i] += e[i];
      d[j] += e[j];
      CHECK(triangle_box_overlap(a, b, d, box));
      a[k] += outward * 1e-12 * e.maxCoeff();
      CHECK_FALSE(triangle_box_overlap(a, b, d, box));
    }
  }
}

TEST_CASE("triangle_box_overlap: touching decided by the plane and edge-cross axes") {
  const Box3 unit = make_box(Vec3(0, 0, 0), Vec3(1, 1, 1));
  const double eps = 1e-12;

  SECTION("plane through a box corner (only the normal axis separates when shifted)") {
    // x + y + z = 3 touches the corner (1, 1, 1).
    const Vec3 a(3, 0, 0), b(0, 3, 0), c(0, 0, 3);
    CHECK(triangle_box_overlap(a, b, c, unit));
    const double s = 1 + eps;
    CHECK_FALSE(triangle_box_overlap(s * a, s * b, s * c, unit));
    // x + y + z = 0 through the corner (0, 0, 0), the triangle's centroid.
    const Vec3 p(-1, -1, 2), q(2, -1, -1), r(-1, 2, -1);
    CHECK(triangle_box_overlap(p, q, r, unit));
    const Vec3 shift = Vec3::Constant(-eps);
    CHECK_FALSE(triangle_box_overlap(p + shift, q + shift, r + shift, unit));
    CHECK(triangle_box_overlap(p - shift, q - shift, r - shift, unit));
  }

  SECTION("edge touching a box edge (only an edge × axis cross separates when shifted)") {
    // In the plane z = 0.5: the edge on x + y = 2 touches the box edge at (1, 1, z).
    const Vec3 a(2, 0, 0.5), b(0, 2, 0.5), c(3, 3, 0.5);
    CHECK(triangle_box_overlap(a, b, c, unit));
    const Vec3 shift(eps, eps, 0);
    CHECK_FALSE(triangle_box_overlap(a + shift, b + shift, c + shift, unit));
    CHECK(triangle_box_overlap(a - shift, b - shift, c - shift, unit));
    // Skew version: the triangle's edge runs along (1, -1, 1) through (1, 1, 0.5).
    const Vec3 p(1, 1, 0.5), d(1, -1, 1);
    const Vec3 u = p - d, v = p + d, w(3, 3, 0.5);
    CHECK(triangle_box_overlap(u, v, w, unit));
    CHECK_FALSE(triangle_box_overlap(u + shift, v + shift, w + shift, unit));
  }

  SECTION("box inside a large triangle, triangle inside the box") {
    CHECK(triangle_box_overlap(Vec3(-10, -10, 0.5), Vec3(10, -10, 0.5), Vec3(0, 10, 0.5), unit));
    CHECK(
        triangle_box_overlap(Vec3(0.2, 0.2, 0.2), Vec3(0.8, 0.3, 0.4), Vec3(0.5, 0.7, 0.6), unit));
    // Large triangle whose bounding box covers the box but which passes beside it.
    CHECK_FALSE(triangle_box_overlap(Vec3(-10, -10, 0.5), Vec3(10, -10, 0.5),
                                     Vec3(-10, 10, 0.5) + Vec3(0, -10.5, 0), unit));
  }

  SECTION("flat and empty boxes") {
    const Box3 face = make_box(Vec3(0, 0, 1), Vec3(1, 1, 1));
    CHECK(triangle_box_overlap(Vec3(0.5, 0.5, 0), Vec3(0.6, 0.5, 2), Vec3(0.5, 0.6, 2), face));
    CHECK_FALSE(
        triangle_box_overlap(Vec3(0.5, 0.5, 0), Vec3(0.6, 0.5, 0.9), Vec3(0.5, 0.6, 0.9), face));
    const Box3 point = make_box(Vec3(0.5, 0.5, 0.5), Vec3(0.5, 0.5, 0.5));
    CHECK(triangle_box_overlap(Vec3(0, 0, 0.5), Vec3(1, 0, 0.5), Vec3(0, 1, 0.5), point));
    CHECK_FALSE(triangle_box_overlap(Vec3(0, 0, 0.6), Vec3(1, 0, 0.6), Vec3(0, 1, 0.6), point));
    CHECK_FALSE(triangle_box_overlap(Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Box3()));
  }
}

TEST_CASE("triangle_box_overlap: degenerate triangles (points, segments, slivers)") {
  const Box3 unit = make_box(Vec3(0, 0, 0), Vec3(1, 1, 1));
  SECTION("points") {
    const Vec3 in(0.3, 0.6, 0.9), on(1, 0.5, 0.5), out(1 + 1e-12, 0.5, 0.5);
    CHECK(triangle_box_overlap(in, in, in, unit));
    CHECK(triangle_box_overlap(on, on, on, unit));
    CHECK_FALSE(triangle_box_overlap(out, out, out, unit));
  }
  SECTION("segments passing a box edge diagonally: decided by the edge-cross axes") {
    // The segment from (2, 0, 0.5) to (0, 2, 0.5) touches the edge x = y = 1; its bounding
    // box and the (zero) normal cannot separate it when shifted, only e × z can.
    const Vec3 a(2, 0, 0.5), b(0, 2, 0.5), shift(1e-12, 1e-12, 0);
    for (const auto& tri : {std::array<Vec3, 3>{a, b, b}, std::array<Vec3, 3>{a, a, b},
                            std::array<Vec3, 3>{a, b, 0.5 * (a + b)}}) {
      CHECK(triangle_box_overlap(tri[0], tri[1], tri[2], unit));
      CHECK_FALSE(triangle_box_overlap(tri[0] + shift, tri[1] + shift, tri[2] + shift, unit));
      CHECK(triangle_box_overlap(tri[0] - shift, tri[1] - shift, tri[2] - shift, unit));
    }
    // Skew segment passing the edge x = y = 1 above the box corner region.
    const Vec3 p(2, 0, -0.5), q(0, 2, 1.5);
    CHECK(triangle_box_overlap(p, q, q, unit));
    CHECK_FALSE(triangle_box_overlap(p + shift, q + shift, q + shift, unit));
  }
  SECTION("random segments and slivers against clipping") {
    Random rng(11);
    int overlaps = 0, misses = 0;
    for (int t = 0; t < 20000; ++t) {
      const Vec3 lo = rng.point(-1, 1);
      const Box3 box = make_box(lo, lo + rng.point(0.05, 1));
      const Vec3 a = box.center() + rng.point(-1.5, 1.5), b = box.center() + rng.point(-1.5, 1.5);
      Vec3 c;
      switch (t % 4) {
        case 0:
          c = b;
          break;  // exact segment
        case 1:
          c = a + rng.uniform() * (b - a);
          break;  // collinear up to rounding
        case 2:
          c = a + 0.5 * (b - a) + 1e-9 * rng.point(-1, 1);
          break;  // sliver
        default:
          c = a;
          break;  // a == c
      }
      const bool expected = clipping_overlap(a, b, c, box);
      REQUIRE(triangle_box_overlap(a, b, c, box) == expected);
      REQUIRE(triangle_box_overlap(c, a, b, box) == expected);
      (expected ? overlaps : misses) += 1;
    }
    CHECK(overlaps > 1000);  // both outcomes well represented (measured ~2000 / 18000)
    CHECK(misses > 3000);
  }
}

TEST_CASE("triangle_box_overlap: random triangles agree with polygon clipping") {
  Random rng(5);
  int overlaps = 0, misses = 0;
  for (int t = 0; t < 50000; ++t) {
    // Boxes of sizes over three decades; triangles of comparable and very different sizes.
    const double size = std::pow(10.0, rng.uniform(-2, 1));
    const Vec3 lo = rng.point(-5, 5);
    const Box3 box = make_box(lo, lo + size * rng.point(0.2, 1));
    const double tsize = size * std::pow(10.0, rng.uniform(-1.5, 1.5));
    const Vec3 anchor = box.center() + size * rng.point(-1.2, 1.2);
    const Vec3 a = anchor + tsize * rng.point(-1, 1), b = anchor + tsize * rng.point(-1, 1),
               c = anchor + tsize * rng.point(-1, 1);
    const bool expected = clipping_overlap(a, b, c, box);
    INFO("case " << t);
    REQUIRE(triangle_box_overlap(a, b, c, box) == expected);
    REQUIRE(triangle_box_overlap(b, c, a, box) == expected);  // vertex order irrelevant
    REQUIRE(triangle_box_overlap(a, c, b, box) == expected);
    (expected ? overlaps : misses) += 1;
  }
  CHECK(overlaps > 1500);  // measured ~3200 / 46800
  CHECK(misses > 10000);
}

TEST_CASE("triangle_box_overlap: far from the origin, 1e-12 relative gaps still separate") {
  // Same configurations translated to 1e3: rounding of the centred coordinates grows, the
  // touching tolerance with it, and a gap of 1e-12 of the magnitude stays resolved.
  const Vec3 o(1000.25, -999.5, 1000.75);
  const Box3 box = make_box(o, o + Vec3(1, 1, 1));
  const double gap = 1e-12 * 1000;
  const Vec3 a(3, 0, 0), b(0, 3, 0), c(0, 0, 3);
  CHECK(triangle_box_overlap(o + a, o + b, o + c, box));
  const Vec3 away = Vec3::Constant(gap);
  CHECK_FALSE(triangle_box_overlap(o + a + away, o + b + away, o + c + away, box));
  const Vec3 p(2, 0, 0.5), q(0, 2, 0.5), r(3, 3, 0.5), shift(gap, gap, 0);
  CHECK(triangle_box_overlap(o + p, o + q, o + r, box));
  CHECK_FALSE(triangle_box_overlap(o + p + shift, o + q + shift, o + r + shift, box));
}
