// A surface with a hole larger than the cells still gets an inside: classification
// falls back to per-leaf winding numbers when the surface is not watertight.
#include <catch2/catch.hpp>

#include "curvature/estimate_curvatures.hpp"
#include "octree/build_octree.hpp"
#include "shapes/shapes.hpp"

using namespace octometric;

TEST_CASE("a sphere with a large hole keeps interior cells and an exterior outside") {
  // Unit sphere without its cap z > 0.8 (a hole of radius 0.6).
  const auto sphere = shapes::icosphere(1.0, 4);
  surface::TriangleMesh open = sphere;
  Index kept = 0;
  for (Index f = 0; f < sphere.num_triangles(); ++f) {
    const double z = (sphere.corner(f, 0).z() + sphere.corner(f, 1).z() + sphere.corner(f, 2).z());
    if (z / 3 <= 0.8) open.F.row(kept++) = sphere.F.row(f);
  }
  open.F.conservativeResize(kept, 3);
  REQUIRE(kept < sphere.num_triangles());

  const spatial::TriangleBVH bvh(open);
  const auto k = curvature::estimate_curvatures(open);
  octree::Options options;
  options.h_min = 0.05;
  const auto targets = octree::triangle_target_sizes(open, k, options.curvature_angle, 0, 4.0);
  octree::OctreeReport report;
  const auto t = octree::build_octree(bvh, targets, options, report);
  REQUIRE(t.tree.is_valid());

  auto class_at = [&](const Vec3& p) {
    std::uint32_t x, y, z;
    REQUIRE(t.frame.to_index(p, x, y, z));
    return t.cell_class[size_t(t.tree.find_leaf(x, y, z))];
  };
  // Deep inside, and below the hole: interior. Far outside: exterior.
  CHECK(class_at(Vec3(0, 0, 0)) == octree::CellClass::interior);
  CHECK(class_at(Vec3(0.3, -0.2, -0.5)) == octree::CellClass::interior);
  CHECK(class_at(Vec3(1.04, 1.04, -1.04)) == octree::CellClass::exterior);
  Index interior = 0, wrong = 0;
  for (Index i = 0; i < t.tree.size(); ++i) {
    if (t.cell_class[size_t(i)] != octree::CellClass::interior) continue;
    ++interior;
    wrong += t.frame.cell_centre(t.tree.leaf(i)).norm() > 1.0;
  }
  CAPTURE(interior, wrong);
  CHECK(interior > 100);
  CHECK(wrong == 0);
}
