#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <vector>

#include "random_points.hpp"
#include "shapes/shapes.hpp"
#include "spatial/closest_point.hpp"
#include "spatial/triangle_bvh.hpp"

using namespace octometric;
using spatial::closest_point_on_triangle;
using testing::point_on_triangles;
using testing::Random;

namespace {

double segment_squared_distance(const Vec3& p, const Vec3& a, const Vec3& b) {
  const Vec3 d = b - a;
  const double len2 = d.squaredNorm();
  const double t = len2 > 0 ? std::clamp((p - a).dot(d) / len2, 0.0, 1.0) : 0.0;
  return (p - (a + t * d)).squaredNorm();
}

// Independent reference for well-shaped triangles: project on the plane by the normal
// equations of the barycentric least-squares problem; inside → that, else nearest edge.
double reference_squared_distance(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 e0 = b - a, e1 = c - a, r = p - a;
  const double g00 = e0.dot(e0), g01 = e0.dot(e1), g11 = e1.dot(e1);
  const double det = g00 * g11 - g01 * g01;
  if (det > 1e-12 * g00 * g11) {
    const double r0 = e0.dot(r), r1 = e1.dot(r);
    const double v = (g11 * r0 - g01 * r1) / det, w = (g00 * r1 - g01 * r0) / det;
    if (v >= 0 && w >= 0 && v + w <= 1) return (p - (a + v * e0 + w * e1)).squaredNorm();
  }
  return std::min({segment_squared_distance(p, a, b), segment_squared_distance(p, b, c),
                   segment_squared_distance(p, c, a)});
}

// Triangle soup in [-1, 1]^3 with sizes over two decades and some degenerate triangles
// (repeated vertices, exactly collinear points, near-collinear slivers), plus a few exact
// duplicates so that distance ties occur.
surface::TriangleMesh random_soup(Random& rng, Index n) {
  surface::TriangleMesh m;
  m.V.resize(3 * Eigen::Index(n), 3);
  m.F.resize(n, 3);
  for (Index f = 0; f < n; ++f) {
    Vec3 a, b, c;
    if (f > 10 && f % 50 == 0) {  // duplicate of an earlier triangle
      const Index g = rng.below(f);
      a = m.V.row(3 * g);
      b = m.V.row(3 * g + 1);
      c = m.V.row(3 * g + 2);
    } else {
      const Vec3 centre = rng.point(-1, 1);
      const double size = std::pow(10.0, rng.uniform(-2, 0));
      a = centre + size * rng.point(-1, 1);
      b = centre + size * rng.point(-1, 1);
      switch (f % 23) {
        case 0:
          c = b;
          break;
        case 1:
          c = a;
          b = a;
          break;
        case 2:
          c = 0.5 * (a + b);
          break;
        case 3:
          c = a + 0.3 * (b - a) + 1e-10 * rng.point(-1, 1);
          break;
        default:
          c = centre + size * rng.point(-1, 1);
          break;
      }
    }
    m.V.row(3 * f) = a;
    m.V.row(3 * f + 1) = b;
    m.V.row(3 * f + 2) = c;
    m.F.row(f) << 3 * f, 3 * f + 1, 3 * f + 2;
  }
  return m;
}

struct BruteForce {
  Index triangle = -1;
  double squared_distance = std::numeric_limits<double>::infinity();
  Vec3 point = Vec3::Zero();
};

// The contract: lexicographic minimum of (squared distance, point x, y, z, triangle id).
BruteForce brute_force_closest(const surface::TriangleMesh& m, const Vec3& p) {
  BruteForce best;
  for (Index f = 0; f < m.num_triangles(); ++f) {
    const auto cp = closest_point_on_triangle(p, m.corner(f, 0), m.corner(f, 1), m.corner(f, 2));
    const double d2 = cp.squared_distance;
    bool better = d2 < best.squared_distance;
    if (d2 == best.squared_distance) {
      for (int k = 0; k < 3 && !better; ++k) {
        if (cp.point[k] != best.point[k]) {
          better = cp.point[k] < best.point[k];
          break;
        }
      }
    }  // equal points: ascending f keeps the lowest id
    if (better) best = {f, d2, cp.point};
  }
  return best;
}

// Queries: uniform in the padded bounds, near the surface (points on random triangles
// pushed off by small amounts), exactly at vertices, and far away.
std::vector<Vec3> queries(Random& rng, const surface::TriangleMesh& m, int n) {
  const Box3 b = bounding_box(m.V);
  const Vec3 lo = b.min - 0.25 * b.extent(), size = 1.5 * b.extent();
  const double diag = b.diagonal();
  std::vector<Vec3> q;
  for (int i = 0; i < n; ++i) {
    switch (i % 4) {
      case 0:
        q.push_back(rng.point(lo, lo + size));
        break;
      case 1: {
        const Vec3 on = point_on_triangles(rng, m);
        const double offset = std::pow(10.0, rng.uniform(-6, -1)) * diag;
        q.push_back(on + offset * rng.point(-1, 1));
        break;
      }
      case 2:
        q.push_back(m.vertex(rng.below(m.num_vertices())));
        break;
      default:
        q.push_back(b.center() + 3 * diag * rng.point(-1, 1));
        break;
    }
  }
  return q;
}

}  // namespace

TEST_CASE("closest_point_on_triangle: each Voronoi region") {
  const Vec3 a(0, 0, 0), b(1, 0, 0), c(0, 1, 0);
  struct Case {
    Vec3 p, point, bary;
  };
  const Case cases[] = {
      {Vec3(-1, -1, 1), a, Vec3(1, 0, 0)},                                 // vertex a
      {Vec3(2, -1, 0), b, Vec3(0, 1, 0)},                                  // vertex b
      {Vec3(-1, 2, 5), c, Vec3(0, 0, 1)},                                  // vertex c
      {Vec3(0.5, -1, 0), Vec3(0.5, 0, 0), Vec3(0.5, 0.5, 0)},              // edge ab
      {Vec3(-1, 0.25, -1), Vec3(0, 0.25, 0), Vec3(0.75, 0, 0.25)},         // edge ca
      {Vec3(1, 1, 3), Vec3(0.5, 0.5, 0), Vec3(0, 0.5, 0.5)},               // edge bc
      {Vec3(0.25, 0.25, -2), Vec3(0.25, 0.25, 0), Vec3(0.5, 0.25, 0.25)},  // face
  };
  for (const Case& k : cases) {
    const auto r = closest_point_on_triangle(k.p, a, b, c);
    INFO("p = " << k.p.transpose());
    CHECK((r.point - k.point).norm() < 1e-15);
    CHECK((r.barycentric - k.bary).norm() < 1e-15);
    CHECK(r.squared_distance == Approx((k.p - k.point).squaredNorm()).epsilon(1e-15));
  }
}

TEST_CASE("closest_point_on_triangle: random well-shaped triangles against a reference") {
  Random rng(21);
  for (int t = 0; t < 20000; ++t) {
    const Vec3 a = rng.point(-1, 1), b = rng.point(-1, 1), c = rng.point(-1, 1);
    const Vec3 n = (b - a).cross(c - a);
    const double longest =
        std::max({(b - a).squaredNorm(), (c - a).squaredNorm(), (c - b).squaredNorm()});
    if (n.squaredNorm() < 1e-4 * longest * longest) continue;  // slivers: tested below
    const Vec3 p = (t % 3 == 0) ? Vec3(rng.point(-20, 20)) : Vec3(rng.point(-2, 2));
    const auto r = closest_point_on_triangle(p, a, b, c);
    const double ref = reference_squared_distance(p, a, b, c);
    INFO("case " << t);
    REQUIRE(r.squared_distance == Approx(ref).epsilon(1e-12).margin(1e-24));
    REQUIRE(r.barycentric.minCoeff() >= -1e-12);
    REQUIRE(r.barycentric.sum() == Approx(1.0).epsilon(1e-12));
    REQUIRE(
        (r.point - (r.barycentric[0] * a + r.barycentric[1] * b + r.barycentric[2] * c)).norm() <
        1e-12);
    REQUIRE(r.squared_distance == Approx((p - r.point).squaredNorm()).epsilon(1e-15));
  }
}

TEST_CASE("closest_point_on_triangle: degenerate triangles and slivers") {
  Random rng(22);
  SECTION("a point and exact segments") {
    const Vec3 a(0.5, 0.25, 1), b(1.5, 0.25, 1);
    for (int t = 0; t < 2000; ++t) {
      const Vec3 p = rng.point(-2, 3);
      CHECK(closest_point_on_triangle(p, a, a, a).squared_distance ==
            Approx((p - a).squaredNorm()));
      const double seg = segment_squared_distance(p, a, b);
      for (const auto& r :
           {closest_point_on_triangle(p, a, b, b), closest_point_on_triangle(p, a, a, b),
            closest_point_on_triangle(p, a, b, 0.5 * (a + b)),
            closest_point_on_triangle(p, 0.5 * (a + b), a, b)}) {
        CHECK(r.squared_distance == Approx(seg).epsilon(1e-12).margin(1e-28));
        CHECK(r.barycentric.minCoeff() >= 0.0);
      }
    }
  }
  SECTION("regression: a sliver whose face branch named the wrong point") {
    // Width ~2e-13: the Voronoi tests fell through to the face branch with rounding-
    // dominated barycentrics and returned a point 0.39 away; the nearest edge is 5.5e-4.
    const Vec3 a(-0x1.93ee4bbd8102ep-1, -0x1.8d8db1beb06b6p-1, -0x1.aa0f3db50d598p-2);
    const Vec3 b(-0x1.ece48bb33391cp-1, 0x1.ccea143c038dp-1, 0x1.9847d0a74287ep-1);
    const Vec3 c(-0x1.0a187d7fba0bbp+0, 0x1.a411cfca78a0ap+0, 0x1.555ef6522ccc3p+0);
    const Vec3 p(-0x1.a7604dbcc6769p-1, -0x1.a27f9c6790436p-2, -0x1.345a4da8df8d6p-3);
    const double edges =
        std::sqrt(std::min({segment_squared_distance(p, a, b), segment_squared_distance(p, b, c),
                            segment_squared_distance(p, c, a)}));
    CHECK(edges == Approx(5.50872e-4).epsilon(1e-5));
    CHECK(std::sqrt(closest_point_on_triangle(p, a, b, c).squared_distance) ==
          Approx(edges).epsilon(1e-9));
  }
  SECTION("near-collinear slivers: distance within the width of the nearest edge's") {
    // Every point of a sliver lies within ~its width of an edge, so the true distance is
    // the nearest edge's distance up to that width; the returned point must lie on the
    // triangle (a point off it could under-estimate the distance without bound).
    for (int t = 0; t < 20000; ++t) {
      const Vec3 a = rng.point(-1, 1), b = rng.point(-1, 1);
      const double width = std::pow(10.0, rng.uniform(-14, -6));
      const double along = rng.uniform(-0.5, 1.5);
      const Vec3 c = a + along * (b - a) + width * rng.point(-1, 1);
      Vec3 p;
      if (t % 2) {
        p = rng.point(-2, 2);
      } else {
        const double s = rng.uniform();
        p = a + s * (b - a) + 1e-3 * rng.point(-1, 1);
      }
      const auto r = closest_point_on_triangle(p, a, b, c);
      const double edges =
          std::min({segment_squared_distance(p, a, b), segment_squared_distance(p, b, c),
                    segment_squared_distance(p, c, a)});
      INFO("case " << t << " width " << width);
      REQUIRE(r.barycentric.minCoeff() >= -1e-12);
      REQUIRE(r.barycentric.maxCoeff() <= 1 + 1e-12);
      REQUIRE(
          (r.point - (r.barycentric[0] * a + r.barycentric[1] * b + r.barycentric[2] * c)).norm() <
          1e-12);
      // Within the sliver's width of its nearest edge, from above and below.
      REQUIRE(std::sqrt(r.squared_distance) <= std::sqrt(edges) + 4 * width + 1e-15);
      REQUIRE(std::sqrt(r.squared_distance) >= std::sqrt(edges) - 4 * width - 1e-15);
    }
  }
}

TEST_CASE("TriangleBVH::closest_point equals brute force, smallest point then lowest id on ties") {
  Random rng(31);
  const auto torus = shapes::torus(3, 1, 48, 24);
  const auto sphere = shapes::icosphere(1.0, 3, Vec3(0.1, -0.2, 0.3));
  const auto box = shapes::box(Vec3(-1, -0.5, 0), Vec3(1, 0.5, 2), 3);  // flat faces: many ties
  const auto doubled = shapes::concatenate(sphere, sphere);             // every triangle twice
  const auto soup = random_soup(rng, 3000);
  const auto wedge = shapes::wedge(20, 2, 1, 5);
  struct Named {
    const char* name;
    const surface::TriangleMesh* mesh;
  };
  for (const Named& m :
       {Named{"torus", &torus}, Named{"icosphere", &sphere}, Named{"box", &box},
        Named{"doubled sphere", &doubled}, Named{"soup", &soup}, Named{"wedge", &wedge}}) {
    const spatial::TriangleBVH bvh(*m.mesh);
    int ties = 0;
    for (const Vec3& p : queries(rng, *m.mesh, 2000)) {
      const BruteForce expected = brute_force_closest(*m.mesh, p);
      const spatial::MeshPoint got = bvh.closest_point(p);
      INFO(m.name << ": p = " << p.transpose());
      REQUIRE(got.triangle == expected.triangle);
      REQUIRE(got.distance == std::sqrt(expected.squared_distance));
      const Index f = got.triangle;
      const Vec3 recombined = got.barycentric[0] * m.mesh->corner(f, 0) +
                              got.barycentric[1] * m.mesh->corner(f, 1) +
                              got.barycentric[2] * m.mesh->corner(f, 2);
      REQUIRE((recombined - got.point).norm() <= 1e-12 * (1 + p.norm()));
      REQUIRE((got.point - p).norm() == Approx(got.distance).epsilon(1e-12).margin(1e-300));
      // count queries whose minimum is attained by several triangles
      int attained = 0;
      for (Index g = 0; g < m.mesh->num_triangles(); ++g)
        attained += closest_point_on_triangle(p, m.mesh->corner(g, 0), m.mesh->corner(g, 1),
                                              m.mesh->corner(g, 2))
                        .squared_distance == expected.squared_distance;
      ties += attained > 1;
    }
    INFO(m.name);
    CHECK(ties > 0);  // the tie-break rule was exercised on every mesh
  }
}

TEST_CASE("TriangleBVH::closest_point_facing equals brute force over the facing triangles") {
  Random rng(32);
  const auto torus = shapes::torus(3, 1, 48, 24);
  const auto slab = shapes::box(Vec3(-1, -1, 0), Vec3(1, 1, 0.05), 3);  // a thin wall
  for (const auto* m : {&torus, &slab}) {
    const spatial::TriangleBVH bvh(*m);
    const double reach = 0.5;
    int found = 0, none = 0, other_side = 0;
    for (const Vec3& p : queries(rng, *m, 1500)) {
      const Vec3 n = rng.direction();
      Index best = -1;
      double best_d2 = reach * reach;
      for (Index f = 0; f < m->num_triangles(); ++f) {
        const Vec3 a = m->corner(f, 0), b = m->corner(f, 1), c = m->corner(f, 2);
        if (!((b - a).cross(c - a).dot(n) > 0)) continue;
        const double d2 = closest_point_on_triangle(p, a, b, c).squared_distance;
        if (d2 < best_d2) best_d2 = d2, best = f;
      }
      const spatial::MeshPoint got = bvh.closest_point_facing(p, n, reach);
      if (best < 0) {
        REQUIRE(got.triangle == -1);
        REQUIRE(std::isinf(got.distance));
        ++none;
        continue;
      }
      REQUIRE(got.triangle >= 0);
      REQUIRE(got.distance * got.distance == Approx(best_d2).epsilon(1e-12).margin(1e-300));
      const Vec3 a = m->corner(got.triangle, 0), b = m->corner(got.triangle, 1),
                 c = m->corner(got.triangle, 2);
      REQUIRE((b - a).cross(c - a).dot(n) > 0);
      ++found;
      other_side += got.triangle != bvh.closest_point(p).triangle;
    }
    CHECK(found > 100);
    CHECK(none > 0);
    CHECK(other_side > 100);  // the filter changed the answer
  }
}

TEST_CASE("TriangleBVH::closest_point on an empty mesh") {
  const surface::TriangleMesh empty;
  const spatial::TriangleBVH bvh(empty);
  const auto r = bvh.closest_point(Vec3(1, 2, 3));
  CHECK(r.triangle == -1);
  CHECK(std::isinf(r.distance));
}
