#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <map>
#include <numbers>

#include "shapes/shapes.hpp"

using namespace octometric;

namespace {
// Every directed edge appears once and its reverse once: closed, consistently oriented.
bool closed_and_oriented(const surface::TriangleMesh& m) {
  std::map<std::pair<Index, Index>, int> directed;
  for (Index f = 0; f < m.num_triangles(); ++f)
    for (int c = 0; c < 3; ++c) ++directed[{m.F(f, c), m.F(f, (c + 1) % 3)}];
  for (const auto& [e, n] : directed) {
    if (n != 1) return false;
    auto it = directed.find({e.second, e.first});
    if (it == directed.end() || it->second != 1) return false;
  }
  return true;
}
double volume(const surface::TriangleMesh& m) {
  double v = 0;
  for (Index f = 0; f < m.num_triangles(); ++f)
    v += m.corner(f, 0).dot(m.corner(f, 1).cross(m.corner(f, 2))) / 6.0;
  return v;
}
int euler(const surface::TriangleMesh& m) {
  return int(m.num_vertices()) - int(m.num_triangles()) * 3 / 2 + int(m.num_triangles());
}
}  // namespace

TEST_CASE("shapes are closed, outward and of the right volume and genus") {
  const double pi = std::numbers::pi;
  auto s = shapes::icosphere(2.0, 4);
  CHECK(s.num_triangles() == 20 * 256);
  CHECK(closed_and_oriented(s));
  CHECK(euler(s) == 2);
  CHECK(volume(s) == Approx(4.0 / 3.0 * pi * 8).epsilon(0.01));

  auto b = shapes::box(Vec3(0, 0, 0), Vec3(1, 2, 4), 3);
  CHECK(closed_and_oriented(b));
  CHECK(euler(b) == 2);
  CHECK(volume(b) == Approx(8.0).epsilon(1e-12));

  auto t = shapes::torus(3, 1, 64, 32);
  CHECK(closed_and_oriented(t));
  CHECK(euler(t) == 0);
  CHECK(volume(t) == Approx(2 * pi * pi * 3).epsilon(0.01));

  auto c = shapes::cylinder(1, 10, 64, 20);
  CHECK(closed_and_oriented(c));
  CHECK(euler(c) == 2);
  CHECK(volume(c) == Approx(pi * 10).epsilon(0.01));

  auto w = shapes::wedge(30, 2, 1, 4);
  CHECK(closed_and_oriented(w));
  CHECK(euler(w) == 2);
  const double h = 30.0 * pi / 360.0;
  CHECK(volume(w) == Approx(4 * std::sin(h) * std::cos(h)).epsilon(1e-9));

  // Zhu's Figure 1 plate, extruded: genus 1, volume (side² − the hole polygon's area) t.
  auto p = shapes::plate_with_hole(10, 1, 0.5, 64, 12, 2);
  CHECK(closed_and_oriented(p));
  CHECK(euler(p) == 0);
  const double hole = 64 * 0.5 * 0.25 * std::sin(2 * pi / 64);  // the inscribed polygon
  CHECK(volume(p) == Approx(100 - hole).epsilon(1e-9));
  CHECK(p.V.col(0).maxCoeff() == Approx(5));
  double nearest = 1e9;  // no vertex inside the hole
  for (Index v = 0; v < p.num_vertices(); ++v)
    nearest = std::min(nearest, std::hypot(p.V(v, 0), p.V(v, 1)));
  CHECK(nearest == Approx(0.5).epsilon(1e-12));
}
