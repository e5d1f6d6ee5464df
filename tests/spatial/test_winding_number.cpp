#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <functional>
#include <numbers>
#include <vector>

#include "random_points.hpp"
#include "shapes/shapes.hpp"
#include "spatial/triangle_bvh.hpp"
#include "spatial/winding_number.hpp"

using namespace octometric;
using octometric::triangle_solid_angle;
using spatial::TriangleBVH;
using spatial::winding_number_exact;
using testing::point_on_triangles;
using testing::Random;

namespace {

constexpr double pi = std::numbers::pi;

surface::TriangleMesh reversed(surface::TriangleMesh m) {
  m.F.col(1).swap(m.F.col(2));
  return m;
}

// Uniform points in the bounds padded by 20%.
std::vector<Vec3> uniform_points(Random& rng, const Box3& b, int n) {
  std::vector<Vec3> pts;
  const Vec3 lo = b.min - 0.2 * b.extent(), size = 1.4 * b.extent();
  for (int i = 0; i < n; ++i) pts.push_back(rng.point(lo, lo + size));
  return pts;
}

// Points close to the mesh: on a random triangle, pushed off by 10^-3 .. 10^-1 of the size.
std::vector<Vec3> near_points(Random& rng, const surface::TriangleMesh& m, int n) {
  const double size = bounding_box(m.V).diagonal();
  std::vector<Vec3> pts;
  for (int i = 0; i < n; ++i) {
    const Vec3 on = point_on_triangles(rng, m);
    const double offset = std::pow(10.0, rng.uniform(-3, -1)) * size;
    pts.push_back(on + offset * rng.direction());
  }
  return pts;
}

struct Solid {
  const char* name;
  surface::TriangleMesh mesh;
  // Analytic signed distance-like function: < 0 inside; |value| a distance (or a lower
  // bound of it) to the smooth surface the mesh approximates.
  std::function<double(const Vec3&)> level;
  double band;  // points with |level| < band are excluded (mesh vs smooth surface)
};

std::vector<Solid> solids() {
  std::vector<Solid> s;
  s.push_back({"icosphere", shapes::icosphere(1.0, 4, Vec3(0.2, 0.1, -0.3)),
               [](const Vec3& p) { return (p - Vec3(0.2, 0.1, -0.3)).norm() - 1.0; }, 0.01});
  s.push_back({"torus", shapes::torus(3, 1, 96, 48),
               [](const Vec3& p) {
                 const double q = std::hypot(p.x(), p.y()) - 3;
                 return std::hypot(q, p.z()) - 1;
               },
               0.02});
  s.push_back({"box", shapes::box(Vec3(-1, 0, 0.5), Vec3(1, 0.5, 2), 5),
               [](const Vec3& p) {
                 const Vec3 lo(-1, 0, 0.5), hi(1, 0.5, 2);
                 const Vec3 d = (lo - p).cwiseMax(p - hi);
                 return d.maxCoeff() > 0 ? d.cwiseMax(0.0).norm() : d.maxCoeff();
               },
               1e-3 * 2.5});
  s.push_back({"cylinder", shapes::cylinder(1, 3, 48, 6),
               [](const Vec3& p) {
                 const double radial = std::hypot(p.x(), p.y()) - 1;
                 const double axial = std::max(-p.z(), p.z() - 3);
                 return std::max(radial, axial);  // exact sign, |.| ≤ distance
               },
               0.01});
  // Hollow shell: an outer sphere and a reversed inner one; w = 1 only between them.
  s.push_back({"hollow shell",
               shapes::concatenate(shapes::icosphere(1.0, 4), reversed(shapes::icosphere(0.5, 3))),
               [](const Vec3& p) {
                 const double r = p.norm();
                 return std::max(r - 1.0, 0.5 - r);
               },
               0.01});
  return s;
}

}  // namespace

TEST_CASE("triangle_solid_angle: sign convention and known values") {
  const Vec3 a(1, 0, 0), b(0, 1, 0), c(0, 0, 1);  // normal (1, 1, 1): away from the origin
  CHECK(triangle_solid_angle(Vec3::Zero(), a, b, c) == Approx(pi / 2).epsilon(1e-14));  // an octant
  CHECK(triangle_solid_angle(Vec3::Zero(), a, c, b) == Approx(-pi / 2).epsilon(1e-14));
  CHECK(triangle_solid_angle(Vec3(-5, -5, -5), a, b, c) > 0);  // behind the triangle
  CHECK(triangle_solid_angle(Vec3(5, 5, 5), a, b, c) < 0);     // in front of it
  CHECK(triangle_solid_angle(Vec3(0, 0, 5), Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(2, 0, 0)) == 0.0);
  CHECK(std::abs(triangle_solid_angle(Vec3(3, 3, 0), Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0))) <
        1e-15);  // in the plane, outside the triangle

  // Seen from very close behind its centroid, a triangle fills half the sphere: → 2π.
  const Vec3 centroid = (a + b + c) / 3.0, n = Vec3(1, 1, 1).normalized();
  CHECK(triangle_solid_angle(centroid - 1e-9 * n, a, b, c) == Approx(2 * pi).epsilon(1e-6));
  CHECK(triangle_solid_angle(centroid + 1e-9 * n, a, b, c) == Approx(-2 * pi).epsilon(1e-6));

  // Far away: Ω → A n · r / |r|³ with r from p to the triangle.
  Random rng(51);
  for (int t = 0; t < 100; ++t) {
    const Vec3 p = 1e3 * rng.direction();
    const Vec3 area_normal = 0.5 * (b - a).cross(c - a);
    const Vec3 r = centroid - p;
    const double dipole = area_normal.dot(r) / std::pow(r.norm(), 3);
    CHECK(triangle_solid_angle(p, a, b, c) == Approx(dipole).epsilon(1e-2).margin(1e-12));
  }
}

TEST_CASE("winding_number_exact: integers on closed meshes") {
  Random rng(52);
  for (const Solid& s : solids()) {
    INFO(s.name);
    for (const Vec3& p : uniform_points(rng, bounding_box(s.mesh.V), 300)) {
      const double level = s.level(p);
      if (std::abs(level) < s.band) continue;
      const double w = winding_number_exact(s.mesh, p);
      REQUIRE(std::abs(w - (level < 0 ? 1.0 : 0.0)) < 1e-10);
    }
  }
  // Reversed orientation: -1 inside.
  const auto inside_out = reversed(shapes::icosphere(1.0, 2));
  CHECK(winding_number_exact(inside_out, Vec3(0.1, 0.2, 0.3)) == Approx(-1.0).epsilon(1e-12));
}

TEST_CASE("TriangleBVH::is_inside is exact on closed meshes away from the surface") {
  Random rng(53);
  for (const Solid& s : solids()) {
    const TriangleBVH bvh(s.mesh);
    const Box3 bounds = bvh.bounds();
    const double size = bounds.diagonal();
    int inside = 0, outside = 0, near = 0;
    INFO(s.name);
    // Against the smooth solid, outside the band where mesh and smooth surface differ.
    for (const Vec3& p : uniform_points(rng, bounds, 4000)) {
      const double level = s.level(p);
      if (std::abs(level) < s.band) continue;
      INFO("p = " << p.transpose() << ", level " << level);
      REQUIRE(bvh.is_inside(p) == (level < 0));
      REQUIRE(std::abs(bvh.winding_number(p) - (level < 0 ? 1.0 : 0.0)) < 1e-2);
      (level < 0 ? inside : outside) += 1;
    }
    // Close to the mesh itself (down to 1e-3 of its size): against the exact sum.
    for (const Vec3& p : near_points(rng, s.mesh, 1500)) {
      if (bvh.closest_point(p).distance < 1e-3 * size) continue;
      const double exact = winding_number_exact(s.mesh, p);
      INFO("p = " << p.transpose() << ", exact " << exact);
      REQUIRE(std::abs(exact - std::round(exact)) < 1e-8);
      REQUIRE(bvh.is_inside(p) == (exact > 0.5));
      ++near;
    }
    CHECK(inside > 300);
    CHECK(outside > 300);
    CHECK(near > 500);
  }
}

TEST_CASE("TriangleBVH::winding_number approaches the exact sum as β grows") {
  Random rng(54);
  auto solid_list = solids();
  // An open, unoriented soup as well: the expansion must not assume closedness.
  surface::TriangleMesh soup;
  {
    const Index n = 3000;
    soup.V.resize(3 * n, 3);
    soup.F.resize(n, 3);
    for (Index f = 0; f < n; ++f) {
      const Vec3 c = rng.point(-1, 1);
      for (int k = 0; k < 3; ++k) soup.V.row(3 * f + k) = c + 0.05 * rng.point(-1, 1);
      soup.F.row(f) << 3 * f, 3 * f + 1, 3 * f + 2;
    }
  }
  solid_list.push_back({"soup", soup, nullptr, 0});
  for (const Solid& s : solid_list) {
    const TriangleBVH bvh(s.mesh);
    auto points = uniform_points(rng, bvh.bounds(), 600);
    const auto near = near_points(rng, s.mesh, 300);
    points.insert(points.end(), near.begin(), near.end());
    std::vector<double> exact;
    for (const Vec3& p : points) exact.push_back(winding_number_exact(s.mesh, p));
    auto errors = [&](double beta, double& max_error, double& mean_error) {
      max_error = mean_error = 0;
      for (size_t i = 0; i < points.size(); ++i) {
        const double e = std::abs(bvh.winding_number(points[i], beta) - exact[i]);
        max_error = std::max(max_error, e);
        mean_error += e / double(points.size());
      }
    };
    INFO(s.name);
    double max2, mean2, max3, mean3, max4, mean4, max8, mean8, max_all, mean_all;
    errors(2, max2, mean2);
    errors(3, max3, mean3);
    errors(4, max4, mean4);
    errors(8, max8, mean8);
    errors(1e12, max_all, mean_all);  // nothing is far: every leaf exact
    INFO("β=2 max " << max2 << " mean " << mean2 << "; β=3 max " << max3 << " mean " << mean3
                    << "; β=4 max " << max4 << "; β=8 max " << max8);
    // Measured (order-2 expansion, Barill et al.), uniform and near-surface points:
    // β=2 max ~5e-3, mean ~5e-4..1e-3; β=3 max ~8e-4; β=4 max ~2e-4; β=8 max ~1e-5.
    // Bounds with a ~2x margin.
    CHECK(mean2 < 2e-3);
    CHECK(max2 < 1e-2);
    CHECK(max3 < 2e-3);
    CHECK(max4 < 4e-4);
    CHECK(max8 < 3e-5);
    CHECK(max_all < 1e-12);
  }
}

TEST_CASE("TriangleBVH::winding_number: far-field error decays like (r/d)^5 (expansion order 2)") {
  // A small curved, irregular patch seen from afar is evaluated by the root's expansion
  // alone. Truncating after order k leaves an error ~ (r/d)^(k+3): doubling the distance
  // must divide it by ~32 (a wrong order-2 term would give 16, a wrong order-1 term 8).
  Random rng(55);
  surface::TriangleMesh patch;
  const Index n = 6;
  patch.V.resize(3 * n, 3);
  patch.F.resize(n, 3);
  for (Index f = 0; f < n; ++f) {
    for (int k = 0; k < 3; ++k) {
      const Vec3 q = rng.point(-0.5, 0.5);
      patch.V.row(3 * f + k) = Vec3(q.x(), q.y(), 0.3 * q.squaredNorm() + 0.2 * q.x() * q.y());
    }
    patch.F.row(f) << 3 * f, 3 * f + 1, 3 * f + 2;
  }
  const TriangleBVH bvh(patch);
  REQUIRE(bvh.nodes().size() == 1);
  const double radius = bvh.nodes()[0].radius;
  const Vec3 centre = bvh.nodes()[0].centre;
  std::vector<double> ratios;
  for (int t = 0; t < 41; ++t) {
    const Vec3 dir = rng.direction();
    const Vec3 p1 = centre + 10 * radius * dir, p2 = centre + 20 * radius * dir;
    const double e1 = std::abs(bvh.winding_number(p1, 2) - winding_number_exact(patch, p1));
    const double e2 = std::abs(bvh.winding_number(p2, 2) - winding_number_exact(patch, p2));
    REQUIRE(e1 > 1e-14);  // well above rounding: the ratio is meaningful
    ratios.push_back(e1 / e2);
  }
  // Median over directions (the leading error term can nearly vanish along some).
  std::nth_element(ratios.begin(), ratios.begin() + 20, ratios.end());
  INFO("median e(d) / e(2d) = " << ratios[20]);
  CHECK(ratios[20] > 24);
  CHECK(ratios[20] < 48);
}

TEST_CASE("TriangleBVH::is_inside on a sphere with a small hole") {
  const auto sphere = shapes::icosphere(1.0, 4);
  surface::TriangleMesh holed;
  holed.V = sphere.V;
  std::vector<Index> kept;
  const Vec3 hole_centre(0, 0, 1);
  for (Index f = 0; f < sphere.num_triangles(); ++f) {
    const Vec3 c = (sphere.corner(f, 0) + sphere.corner(f, 1) + sphere.corner(f, 2)) / 3.0;
    if ((c - hole_centre).norm() > 0.06) kept.push_back(f);
  }
  INFO("removed " << sphere.num_triangles() - Index(kept.size()) << " triangles");
  REQUIRE(sphere.num_triangles() - Index(kept.size()) >= 3);  // a few triangles removed
  REQUIRE(sphere.num_triangles() - Index(kept.size()) <= 12);
  holed.F.resize(Index(kept.size()), 3);
  for (size_t i = 0; i < kept.size(); ++i) holed.F.row(Index(i)) = sphere.F.row(kept[i]);

  const TriangleBVH bvh(holed);
  Random rng(56);
  int checked = 0;
  for (const Vec3& p : uniform_points(rng, bvh.bounds(), 5000)) {
    const double r = p.norm();
    if (std::abs(r - 1) < 0.02 || (p - hole_centre).norm() < 0.3) continue;
    INFO("p = " << p.transpose() << " w = " << bvh.winding_number(p));
    REQUIRE(bvh.is_inside(p) == (r < 1));
    ++checked;
  }
  CHECK(checked > 3000);
  // At the centre the hole's solid angle is tiny: w stays close to 1.
  CHECK(bvh.winding_number(Vec3::Zero()) == Approx(1.0).margin(0.01));
}
